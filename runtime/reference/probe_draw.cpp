// The float-target reference draw through OSMesa: a context made current on
// a GL_FLOAT buffer gets a 32-bit float RGBA colour buffer (Mesa's gallium
// OSMesa picks PIPE_FORMAT_R32G32B32A32_FLOAT for OSMESA_RGBA + GL_FLOAT).
// glReadPixels clamps such a buffer in a compatibility context, so the
// values are read from OSMesa's memory directly.
#include "runtime/reference/probe_draw.h"

#include <cstring>
#include <stdexcept>

#include "runtime/reference/osmesa_library.h"
#include "runtime/reference/gl_draw.h"
#include "runtime/reference/gl_functions.h"

namespace glint {

namespace {


class OsmesaFloatDriver : public FloatReferenceDriver {
 public:
  explicit OsmesaFloatDriver(std::string renderer) : renderer_(std::move(renderer)) {
    const int attributes[] = {OSMESA_FORMAT,  OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                              OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    context_ = osmesa().CreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw ReferenceError("OSMesa made no compatibility context for a float colour buffer");
    try {
      make_current(1, 1);
      gl_ = load_gl_functions(osmesa_proc_address);
    } catch (...) {
      osmesa().DestroyContext(context_);
      throw;
    }
  }
  ~OsmesaFloatDriver() override {
    if (osmesa().GetCurrentContext() == context_) osmesa().MakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    osmesa().DestroyContext(context_);
  }

  std::string renderer() const override { return renderer_; }

  ReferenceFloatFrame draw(const ReferenceScene& scene) override {
    validate_reference_scene(scene);
    ReferenceScene drawn = scene;
    drawn.capture_vertex_outputs = false;
    drawn.warm_up = false;
    make_current(drawn.width, drawn.height);
    ReferenceFrame frame = draw_reference_scene(gl_, drawn);
    ReferenceFloatFrame result;
    result.width = drawn.width;
    result.height = drawn.height;
    result.covered = std::move(frame.frame.covered);
    result.renderer = frame.renderer;
    result.warnings = std::move(frame.warnings);
    // OSMesa's rows run bottom-up (OSMESA_Y_UP); ours top-down.
    result.color = float_rows_top_down(pixels_.data(), drawn.width, drawn.height);
    return result;
  }

 private:
  void make_current(int width, int height) {
    pixels_.assign(static_cast<size_t>(width) * height * 4, 0.0f);
    if (!osmesa().MakeCurrent(context_, pixels_.data(), GL_FLOAT, width, height))
      throw ReferenceError("OSMesa could not make a " + std::to_string(width) + "x" + std::to_string(height) +
                           " float colour buffer current");
  }

  std::string renderer_;
  OSMesaContext context_ = nullptr;
  std::vector<float> pixels_;
  GlFunctions gl_;
};

}  // namespace

std::unique_ptr<FloatReferenceDriver> make_float_reference_driver(const std::string& name,
                                                                  const ReferenceDriverOptions& options) {
  if (name == "egl") return make_egl_float_reference_driver(options);
  // The 8-bit driver fixes Mesa's process-wide choice and checks that the
  // renderer really is the one asked for.
  std::unique_ptr<ReferenceDriver> checked = make_reference_driver(name, options);
  return std::make_unique<OsmesaFloatDriver>(checked->renderer());
}

}  // namespace glint
