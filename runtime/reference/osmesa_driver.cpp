// The OSMesa backend: a compatibility-profile context drawing into memory.
// OSMesa picks its Gallium driver (GALLIUM_DRIVER) and llvmpipe's threads
// (LP_NUM_THREADS) once per process, when it makes its first context.
//
// libOSMesa is opened on first use (runtime/reference/driver_library.h).
#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "runtime/reference/osmesa_library.h"
#include "runtime/reference/gl_draw.h"
#include "runtime/reference/gl_functions.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

const OsmesaLibrary& osmesa() {
  static const OsmesaLibrary library = [] {
    void* handle = open_driver_library({"libOSMesa.so.8", "libOSMesa.so"}, "cannot load OSMesa");
    OsmesaLibrary loaded;
    resolve_driver_symbol(handle, "libOSMesa", "OSMesaCreateContextAttribs", loaded.CreateContextAttribs);
    resolve_driver_symbol(handle, "libOSMesa", "OSMesaDestroyContext", loaded.DestroyContext);
    resolve_driver_symbol(handle, "libOSMesa", "OSMesaMakeCurrent", loaded.MakeCurrent);
    resolve_driver_symbol(handle, "libOSMesa", "OSMesaGetCurrentContext", loaded.GetCurrentContext);
    resolve_driver_symbol(handle, "libOSMesa", "OSMesaGetIntegerv", loaded.GetIntegerv);
    resolve_driver_symbol(handle, "libOSMesa", "OSMesaGetProcAddress", loaded.GetProcAddress);
    return loaded;
  }();
  return library;
}

void* osmesa_proc_address(const char* name) { return reinterpret_cast<void*>(osmesa().GetProcAddress(name)); }

namespace {

// What the process's first context asked Mesa for.
struct ProcessChoice {
  std::mutex mutex;
  bool made = false;
  std::string driver;
  int threads = 0;
};

ProcessChoice& process_choice() {
  static ProcessChoice choice;
  return choice;
}


// Fixes the driver and threads for the process before Mesa reads them, or
// checks that a later request matches what Mesa already read.
void choose_process_driver(const std::string& name, int threads) {
  ProcessChoice& choice = process_choice();
  std::lock_guard<std::mutex> lock(choice.mutex);
  if (choice.made) {
    if (choice.driver != name)
      throw std::runtime_error("reference driver " + name + " is unavailable: OSMesa already runs " + choice.driver +
                               " in this process and reads GALLIUM_DRIVER only once; use a separate process");
    if (choice.threads != threads)
      throw std::runtime_error("llvmpipe already runs with LP_NUM_THREADS=" + std::to_string(choice.threads) +
                               " in this process; " + std::to_string(threads) + " needs a separate process");
    return;
  }
  setenv("GALLIUM_DRIVER", name.c_str(), 1);
  if (threads > 0) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  choice.made = true;
  choice.driver = name;
  choice.threads = threads;
}

class OsmesaDriver : public ReferenceDriver {
 public:
  explicit OsmesaDriver(const std::string& name) : name_(name) {
    const int attributes[] = {OSMESA_FORMAT,       OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                              OSMESA_PROFILE,      OSMESA_COMPAT_PROFILE,           0};
    context_ = osmesa().CreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr)
      throw std::runtime_error("reference driver " + name +
                               " is unavailable: OSMesa made no compatibility context with depth and stencil");
    try {
      make_current(1, 1);
      gl_ = load_gl_functions(osmesa_proc_address);
      const GLubyte* renderer = gl_.GetString(GL_RENDERER);
      renderer_ = renderer != nullptr ? reinterpret_cast<const char*>(renderer) : "";
      const GLubyte* version = gl_.GetString(GL_VERSION);
      version_ = version != nullptr ? reinterpret_cast<const char*>(version) : "";
      // Mesa falls back to softpipe silently when llvmpipe is not built in.
      if (renderer_.rfind(name_, 0) != 0)
        throw std::runtime_error("reference driver " + name + " is unavailable: Mesa runs '" + renderer_ + "'");
      GLint max_size[2] = {0, 0};
      osmesa().GetIntegerv(OSMESA_MAX_WIDTH, &max_size[0]);
      osmesa().GetIntegerv(OSMESA_MAX_HEIGHT, &max_size[1]);
      max_width_ = max_size[0];
      max_height_ = max_size[1];
    } catch (...) {
      osmesa().DestroyContext(context_);
      throw;
    }
  }

  ~OsmesaDriver() override {
    if (osmesa().GetCurrentContext() == context_) osmesa().MakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    osmesa().DestroyContext(context_);
  }

  std::string name() const override { return name_; }
  std::string renderer() const override { return renderer_; }
  std::string version() const override { return version_; }

  ReferenceFrame draw(const ReferenceScene& scene) override {
    check_size(scene);
    make_current(scene.width, scene.height);
    return draw_reference_scene(gl_, scene);
  }

  ApplicationFrames time_application_frames(const ReferenceScene& scene, int frames) override {
    check_size(scene);
    make_current(scene.width, scene.height);
    return glint::time_application_frames(gl_, scene, frames);
  }

 private:
  void check_size(const ReferenceScene& scene) const {
    validate_reference_scene(scene);
    if ((max_width_ > 0 && scene.width > max_width_) || (max_height_ > 0 && scene.height > max_height_))
      throw ReferenceError("frame size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                           " exceeds OSMesa's " + std::to_string(max_width_) + "x" + std::to_string(max_height_));
  }

  // OSMesa draws into memory we own; making it current again resizes it.
  void make_current(int width, int height) {
    pixels_.assign(static_cast<size_t>(width) * height * 4, 0);
    if (!osmesa().MakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, width, height))
      throw ReferenceError("OSMesa could not make a " + std::to_string(width) + "x" + std::to_string(height) +
                           " buffer current");
  }

  std::string name_;
  std::string renderer_, version_;
  OSMesaContext context_ = nullptr;
  std::vector<uint8_t> pixels_;
  GlFunctions gl_;
  GLint max_width_ = 0, max_height_ = 0;
};

}  // namespace

std::vector<std::string> reference_driver_names() { return {"llvmpipe", "softpipe", "egl"}; }

std::unique_ptr<ReferenceDriver> make_reference_driver(const std::string& name, const ReferenceDriverOptions& options) {
  if (name == "egl") return make_egl_reference_driver(options);
  std::vector<std::string> names = reference_driver_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::runtime_error("unknown reference driver '" + name + "'; expected llvmpipe, softpipe or egl");
  if (options.threads < 0) throw std::runtime_error("reference driver threads must be 0 (Mesa's default) or more");
  try {
    osmesa();
  } catch (const std::runtime_error& error) {
    throw std::runtime_error("reference driver " + name + " is unavailable: " + error.what());
  }
  choose_process_driver(name, options.threads);
  return std::make_unique<OsmesaDriver>(name);
}

}  // namespace glint
