// The EGL backend: a desktop compatibility context on Mesa's surfaceless
// platform (EGL_MESA_platform_surfaceless), which has no window and no
// default framebuffer, so the scene is drawn into a framebuffer object of
// the scene's size. It outlives OSMesa, which Mesa 25.1 removed. libEGL is
// opened on first use (driver_library.h), so a machine without EGL only
// loses `--driver egl`.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <mutex>

#include "runtime/reference/driver_library.h"
#include "runtime/reference/gl_draw.h"
#include "runtime/reference/gl_functions.h"
#include "runtime/reference/probe_draw.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

namespace {

struct EglLibrary {
  decltype(&::eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&::eglQueryString) QueryString = nullptr;
  decltype(&::eglInitialize) Initialize = nullptr;
  decltype(&::eglBindAPI) BindAPI = nullptr;
  decltype(&::eglCreateContext) CreateContext = nullptr;
  decltype(&::eglDestroyContext) DestroyContext = nullptr;
  decltype(&::eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&::eglGetCurrentContext) GetCurrentContext = nullptr;
  decltype(&::eglGetError) GetError = nullptr;
};

// Opened once per process and never closed.
const EglLibrary& egl() {
  static const EglLibrary library = [] {
    void* handle = open_driver_library({"libEGL.so.1", "libEGL.so"},
                                       "reference driver egl is unavailable: cannot load libEGL");
    EglLibrary loaded;
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglGetProcAddress", loaded.GetProcAddress);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglQueryString", loaded.QueryString);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglInitialize", loaded.Initialize);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglBindAPI", loaded.BindAPI);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglCreateContext", loaded.CreateContext);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglDestroyContext", loaded.DestroyContext);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglMakeCurrent", loaded.MakeCurrent);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglGetCurrentContext", loaded.GetCurrentContext);
    resolve_driver_symbol(handle, "reference driver egl: libEGL", "eglGetError", loaded.GetError);
    return loaded;
  }();
  return library;
}

void* egl_proc_address(const char* name) { return reinterpret_cast<void*>(egl().GetProcAddress(name)); }

// The framebuffer-object entry points gl_draw.cpp does not need.
struct FramebufferFunctions {
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers = nullptr;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer = nullptr;
  PFNGLGENRENDERBUFFERSPROC GenRenderbuffers = nullptr;
  PFNGLDELETERENDERBUFFERSPROC DeleteRenderbuffers = nullptr;
  PFNGLBINDRENDERBUFFERPROC BindRenderbuffer = nullptr;
  PFNGLRENDERBUFFERSTORAGEPROC RenderbufferStorage = nullptr;
  PFNGLFRAMEBUFFERRENDERBUFFERPROC FramebufferRenderbuffer = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus = nullptr;
  PFNGLCLAMPCOLORPROC ClampColor = nullptr;
};

template <typename Function>
void load(Function& function, const char* name) {
  function = reinterpret_cast<Function>(egl_proc_address(name));
  if (function == nullptr) throw std::runtime_error(std::string("reference driver egl lacks ") + name);
}

FramebufferFunctions load_framebuffer_functions() {
  FramebufferFunctions functions;
  load(functions.GenFramebuffers, "glGenFramebuffers");
  load(functions.DeleteFramebuffers, "glDeleteFramebuffers");
  load(functions.BindFramebuffer, "glBindFramebuffer");
  load(functions.GenRenderbuffers, "glGenRenderbuffers");
  load(functions.DeleteRenderbuffers, "glDeleteRenderbuffers");
  load(functions.BindRenderbuffer, "glBindRenderbuffer");
  load(functions.RenderbufferStorage, "glRenderbufferStorage");
  load(functions.FramebufferRenderbuffer, "glFramebufferRenderbuffer");
  load(functions.CheckFramebufferStatus, "glCheckFramebufferStatus");
  load(functions.ClampColor, "glClampColor");
  return functions;
}

std::string egl_error_text() {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04x", static_cast<unsigned>(egl().GetError()));
  return text;
}

// Mesa reads LIBGL_ALWAYS_SOFTWARE, GALLIUM_DRIVER and LP_NUM_THREADS when
// EGL first initializes its display, once per process.
std::mutex& process_mutex() {
  static std::mutex mutex;
  return mutex;
}
bool display_initialized = false;
int display_threads = 0;

// A surfaceless context with a colour, depth and stencil framebuffer object.
class EglContext {
 public:
  EglContext(GLenum color_format, const ReferenceDriverOptions& options) : color_format_(color_format) {
    {
      std::lock_guard<std::mutex> lock(process_mutex());
      if (display_initialized && options.threads != display_threads)
        throw std::runtime_error("llvmpipe through EGL already runs with LP_NUM_THREADS=" +
                                 std::to_string(display_threads) + " in this process");
      if (!display_initialized) {
        // Software only: on a machine with a GPU the surfaceless platform would pick its driver.
        setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
        setenv("GALLIUM_DRIVER", "llvmpipe", 1);
        if (options.threads > 0) setenv("LP_NUM_THREADS", std::to_string(options.threads).c_str(), 1);
        display_threads = options.threads;
      }
      const char* extensions = egl().QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
      if (extensions == nullptr || std::strstr(extensions, "EGL_MESA_platform_surfaceless") == nullptr)
        throw std::runtime_error("reference driver egl is unavailable: EGL has no EGL_MESA_platform_surfaceless");
      auto get_platform_display =
          reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl().GetProcAddress("eglGetPlatformDisplayEXT"));
      if (get_platform_display == nullptr)
        throw std::runtime_error("reference driver egl is unavailable: no eglGetPlatformDisplayEXT");
      display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      EGLint major = 0, minor = 0;
      if (display_ == EGL_NO_DISPLAY || !egl().Initialize(display_, &major, &minor))
        throw std::runtime_error("reference driver egl is unavailable: the surfaceless display does not initialize (" +
                                 egl_error_text() + ")");
      display_initialized = true;
    }
    if (!egl().BindAPI(EGL_OPENGL_API)) throw std::runtime_error("reference driver egl: EGL offers no desktop GL");
    // GL 3.0 compatibility: transform feedback and ES 1.00 shaders (ARB_ES2_compatibility).
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                 EGL_NONE};
    context_ = egl().CreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT)
      throw std::runtime_error("reference driver egl is unavailable: no compatibility context (" + egl_error_text() +
                               ")");
    try {
      make_current();
      gl_ = load_gl_functions(egl_proc_address);
      framebuffer_functions_ = load_framebuffer_functions();
      const GLubyte* renderer = gl_.GetString(GL_RENDERER);
      renderer_ = renderer != nullptr ? reinterpret_cast<const char*>(renderer) : "";
      if (renderer_.rfind("llvmpipe", 0) != 0)
        throw std::runtime_error("reference driver egl is unavailable: EGL runs '" + renderer_ + "', not llvmpipe");
    } catch (...) {
      egl().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl().DestroyContext(display_, context_);
      throw;
    }
  }

  ~EglContext() {
    if (egl().GetCurrentContext() == context_) {
      release_framebuffer();
      egl().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    egl().DestroyContext(display_, context_);
  }

  const GlFunctions& gl() const { return gl_; }
  const FramebufferFunctions& framebuffer_functions() const { return framebuffer_functions_; }
  const std::string& renderer() const { return renderer_; }

  // Makes the context current with a width × height framebuffer bound.
  void bind(int width, int height) {
    make_current();
    GLint max_size = 0;
    gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (max_size > 0 && (width > max_size || height > max_size))
      throw ReferenceError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                           " exceeds the driver's renderbuffers of " + std::to_string(max_size));
    const FramebufferFunctions& fb = framebuffer_functions_;
    if (framebuffer_ == 0 || width != width_ || height != height_) {
      release_framebuffer();
      fb.GenFramebuffers(1, &framebuffer_);
      fb.GenRenderbuffers(2, renderbuffers_);
      fb.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
      fb.BindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[0]);
      fb.RenderbufferStorage(GL_RENDERBUFFER, color_format_, width, height);
      fb.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers_[0]);
      fb.BindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[1]);
      fb.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
      fb.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, renderbuffers_[1]);
      fb.BindRenderbuffer(GL_RENDERBUFFER, 0);
      width_ = width;
      height_ = height;
      const GLenum status = fb.CheckFramebufferStatus(GL_FRAMEBUFFER);
      if (status != GL_FRAMEBUFFER_COMPLETE) {
        release_framebuffer();
        throw ReferenceError("the driver's " + std::to_string(width) + "x" + std::to_string(height) +
                             " framebuffer is incomplete (" + gl_error_name(status) + ")");
      }
    }
    fb.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    // Values as the shader wrote them, for a float target (GL 3.0 §4.3.2).
    fb.ClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
  }

 private:
  void make_current() {
    if (!egl().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw ReferenceError("EGL could not make its context current (" + egl_error_text() + ")");
  }
  void release_framebuffer() {
    if (framebuffer_ == 0) return;
    framebuffer_functions_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    framebuffer_functions_.DeleteFramebuffers(1, &framebuffer_);
    framebuffer_functions_.DeleteRenderbuffers(2, renderbuffers_);
    framebuffer_ = 0;
  }

  GLenum color_format_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  GlFunctions gl_;
  FramebufferFunctions framebuffer_functions_;
  std::string renderer_;
  GLuint framebuffer_ = 0, renderbuffers_[2] = {0, 0};
  int width_ = 0, height_ = 0;
};

class EglDriver : public ReferenceDriver {
 public:
  explicit EglDriver(const ReferenceDriverOptions& options) : context_(GL_RGBA8, options) {}
  std::string name() const override { return "egl"; }
  std::string renderer() const override { return context_.renderer(); }
  ReferenceFrame draw(const ReferenceScene& scene) override {
    validate_reference_scene(scene);
    context_.bind(scene.width, scene.height);
    return draw_reference_scene(context_.gl(), scene);
  }
  ApplicationFrames time_application_frames(const ReferenceScene& scene, int frames) override {
    validate_reference_scene(scene);
    context_.bind(scene.width, scene.height);
    return glint::time_application_frames(context_.gl(), scene, frames);
  }

 private:
  EglContext context_;
};

class EglFloatDriver : public FloatReferenceDriver {
 public:
  explicit EglFloatDriver(const ReferenceDriverOptions& options) : context_(GL_RGBA32F, options) {}
  std::string renderer() const override { return context_.renderer(); }
  ReferenceFloatFrame draw(const ReferenceScene& scene) override {
    validate_reference_scene(scene);
    ReferenceScene drawn = scene;
    drawn.capture_vertex_outputs = false;
    drawn.warm_up = false;
    context_.bind(drawn.width, drawn.height);
    ReferenceFrame frame = draw_reference_scene(context_.gl(), drawn);
    ReferenceFloatFrame result;
    result.width = drawn.width;
    result.height = drawn.height;
    result.covered = std::move(frame.frame.covered);
    result.renderer = frame.renderer;
    result.warnings = std::move(frame.warnings);
    std::vector<float> rows(static_cast<size_t>(drawn.width) * drawn.height * 4);
    context_.gl().PixelStorei(GL_PACK_ALIGNMENT, 1);
    context_.gl().ReadPixels(0, 0, drawn.width, drawn.height, GL_RGBA, GL_FLOAT, rows.data());
    const GLenum error = context_.gl().GetError();
    if (error != GL_NO_ERROR) throw ReferenceError("GL error " + gl_error_name(error) + " reading the float target");
    // GL's rows run bottom-up; ours top-down.
    result.color = float_rows_top_down(rows.data(), drawn.width, drawn.height);
    return result;
  }

 private:
  EglContext context_;
};

}  // namespace

std::unique_ptr<ReferenceDriver> make_egl_reference_driver(const ReferenceDriverOptions& options) {
  if (options.threads < 0) throw std::runtime_error("reference driver threads must be 0 (Mesa's default) or more");
  return std::make_unique<EglDriver>(options);
}

std::unique_ptr<FloatReferenceDriver> make_egl_float_reference_driver(const ReferenceDriverOptions& options) {
  if (options.threads < 0) throw std::runtime_error("reference driver threads must be 0 (Mesa's default) or more");
  return std::make_unique<EglFloatDriver>(options);
}

}  // namespace glint
