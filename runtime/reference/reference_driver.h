// runtime/reference/: its own library, which may include all of runtime/
// and interp/, and which nothing in runtime/ includes.
//
// Reference drivers: the same scene, shaders and uniforms drawn by a real GL
// implementation (Mesa's llvmpipe or softpipe through OSMesa), read back as a
// Framebuffer, with each vertex's outputs captured by transform feedback.
// The GL drawing itself is backend-neutral (gl_draw.h); a backend only makes
// a context current, so an EGL surfaceless one can replace OSMesa, which
// Mesa 25.1 removed.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "interp/program.h"
#include "runtime/compare.h"
#include "runtime/framebuffer.h"
#include "runtime/scene.h"

namespace glint {

// One mesh to draw, with the full shader text the driver compiles.
struct ReferenceMesh {
  const Mesh* mesh = nullptr;  // geometry and material: the same arrays the interpreter draws
  // The whole GLSL text (prelude + student text). "#version 100\n" is put in
  // front unless the text already starts with #version, so GL's info log
  // counts one more line than the caller's text.
  std::string vertex_source, fragment_source;
  // The interpreter's programs for the same text: their uniforms (with
  // registers) say what to upload, their varyings what to capture.
  const Program* vertex = nullptr;
  const Program* fragment = nullptr;
};

struct ReferenceScene {
  const Scene* scene = nullptr;    // background colour
  const Camera* camera = nullptr;  // for the three.js matrices
  std::vector<ReferenceMesh> meshes;  // draw order; meshes with visible == false are skipped
  int width = 500, height = 500;
  bool capture_vertex_outputs = true;
  // Draws the frame once untimed first, so draw_ms leaves out llvmpipe's
  // shader compilation, which happens at the first draw call.
  bool warm_up = false;
};

struct ReferenceFrame {
  // Row 0 is the top row. color is the 8-bit readback / 255; depth the
  // depth buffer in [0,1]; covered is 1 where a fragment passed every test
  // (marked in the stencil buffer, so it holds even when color_write is off).
  Framebuffer frame;
  // One per ReferenceScene::meshes entry; empty for a mesh not drawn, or
  // when capture was off or GL refused to capture (then a warning says why).
  std::vector<VertexOutputTable> vertex_outputs;
  std::vector<std::string> warnings;
  std::string renderer;  // GL_RENDERER of the context that drew it
  double draw_ms = 0;    // clear, draw calls and glFinish; not compile, link or upload
};

// Frames timed as an application draws them (ReferenceDriver::time_application_frames).
struct ApplicationFrames {
  std::vector<double> frame_ms;  // each timed frame: clear, draw calls and glFinish
  // The last frame, read back after the timing. covered is all 0: an
  // application's frame has no stencil marking.
  Framebuffer frame;
  std::vector<std::string> warnings;
  std::string renderer;
};

// A shader GL will not compile or link, bad input (null pointers, indices past
// the vertex count, short attribute arrays), or a GL error while drawing.
// what() is one line; info_log() holds GL's whole log when there is one.
class ReferenceError : public std::runtime_error {
 public:
  explicit ReferenceError(const std::string& message, std::string info_log = {})
      : std::runtime_error(message), info_log_(std::move(info_log)) {}
  const std::string& info_log() const { return info_log_; }

 private:
  std::string info_log_;
};

class ReferenceDriver {
 public:
  virtual ~ReferenceDriver() = default;
  // "llvmpipe" or "softpipe": the driver asked for and confirmed by GL_RENDERER.
  virtual std::string name() const = 0;
  // GL_RENDERER in full, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  virtual std::string renderer() const = 0;
  // GL_VERSION in full, e.g. "4.5 (Compatibility Profile) Mesa 22.3.6"; "" when not asked.
  virtual std::string version() const { return ""; }
  // Draws the scene. Throws ReferenceError. Not thread-safe: one draw at a
  // time per driver, and the driver's context is made current on the
  // calling thread.
  virtual ReferenceFrame draw(const ReferenceScene& scene) = 0;
  // What an application's frame costs this driver: the shaders compiled,
  // linked and the buffers uploaded once, one untimed frame, then `frames`
  // timed frames of clear, draw calls and glFinish only. Throws ReferenceError.
  virtual ApplicationFrames time_application_frames(const ReferenceScene& scene, int frames) = 0;
};

struct ReferenceDriverOptions {
  // llvmpipe's rasterizer threads (LP_NUM_THREADS); 0 leaves Mesa's default.
  int threads = 0;
};

// The names make_reference_driver accepts.
std::vector<std::string> reference_driver_names();

// "egl": llvmpipe through EGL's surfaceless platform, drawing into a
// framebuffer object (egl_driver.cpp). Throws std::runtime_error when EGL
// or the platform is missing.
std::unique_ptr<ReferenceDriver> make_egl_reference_driver(const ReferenceDriverOptions& options = {});

// "llvmpipe" or "softpipe". Mesa reads GALLIUM_DRIVER and LP_NUM_THREADS once
// per process, when the first context is made, so every driver of a process
// must ask for the same name and threads; asking for another throws
// std::runtime_error, as does an unknown name or a driver Mesa cannot load.
std::unique_ptr<ReferenceDriver> make_reference_driver(const std::string& name,
                                                       const ReferenceDriverOptions& options = {});

}  // namespace glint
