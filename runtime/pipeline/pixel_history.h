// Pixel history for `glint trace`: while a frame is drawn, records every
// fragment that touched one pixel (like RenderDoc's pixel history), with the
// register state its 2×2 quad started from, so one invocation can be re-run
// alone under a tracing observer and give the very value the draw computed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "interp/executor.h"
#include "runtime/pipeline/rasterizer.h"

namespace glint {

// One fragment (a covered sample of a triangle) at the probed pixel.
struct ProbedFragment {
  size_t mesh = 0;          // index into Scene::meshes
  uint32_t triangle = 0;    // the geometry's triangle (index / 3), as submitted
  Quad quad;                // the quad it was shaded in, coverage after an early depth test
  int lane = 0;             // which of the quad's four lanes is this pixel
  float depth = 0;          // window depth the test saw
  bool early_depth = false; // tested before shading
  bool depth_passed = false;
  bool shaded = false;      // false when an early depth test hid the whole quad
  bool discarded = false;
  bool written = false;     // reached the colour buffer
  float color[4] = {0, 0, 0, 0};  // the shader's output, before clamping and blending
  // gl_FragCoord of each of the quad's lanes and gl_FrontFacing, as the
  // stage loads them, kept even when the shader reads neither.
  float frag_coord[4][4] = {};
  bool front_facing = false;
  // Every register of the four lanes as the run started: register r, lane l
  // is start_registers[r * 4 + l]. Uniforms, constants and inputs included.
  std::vector<Scalar> start_registers;
  ExecutionOptions execution;  // what the draw ran it with (budget, derivatives, textures)
};

// Handed to render() through RenderOptions::probe. Draw calls run one after
// another and only the band owning the pixel sees it, so no locking is needed.
class PixelProbe {
 public:
  // `x`, `y`: GL window coordinates (y = 0 is the bottom row).
  PixelProbe(int x, int y) : x_(x), y_(y) {}
  int x() const { return x_; }
  int y() const { return y_; }

  // render() names the mesh whose draw follows.
  void begin_mesh(size_t mesh) { mesh_ = mesh; }

  // The fragment stage's hooks. begin_fragment returns the record's index,
  // or -1 when the quad does not cover the probed pixel.
  int begin_fragment(const Quad& quad, uint32_t triangle, const float depth[4], bool early_depth);
  // The fragment's built-in inputs, for every lane of its quad.
  void built_in_inputs(int record, const float frag_coord[4][4], bool front_facing);
  void depth_tested(int record, bool passed);
  void capture_start(int record, const Executor& executor, int first_slot, uint8_t coverage,
                     const ExecutionOptions& execution);
  void shaded(int record, const Executor& executor, int first_slot, uint32_t color_register);
  void written(int record) { fragments_[static_cast<size_t>(record)].written = true; }

  // In draw order.
  const std::vector<ProbedFragment>& fragments() const { return fragments_; }
  // The last fragment written to the colour buffer (what the image shows), or -1.
  int visible() const;

 private:
  int x_, y_;
  size_t mesh_ = 0;
  std::vector<ProbedFragment> fragments_;
};

// Loads a probed quad's start state into lanes 0..3 of `executor`, which
// must run the same Program; the lanes keep their order, so derivatives
// pair the same neighbours as in the draw.
void load_probed_quad(const ProbedFragment& fragment, Executor& executor);

}  // namespace glint
