// Per-fragment operations (GL ES 2.0 §4.1) into an RGBA8-like target.
#include "runtime/output_merge.h"

#include <algorithm>
#include <cmath>

namespace glint {

namespace {

float clamp_unit(float value) {
  // NaN clamps to 0, as a UNORM conversion does (GL ES 2.0 §2.1.2).
  if (!(value >= 0.0f)) return 0.0f;
  return std::min(value, 1.0f);
}

// The destination as the 8-bit colour buffer holds it, since llvmpipe
// blends against the stored UNORM8 value, not the unrounded one.
float stored_unorm8(float value) { return std::nearbyint(clamp_unit(value) * 255.0f) / 255.0f; }

}  // namespace

MergeState merge_state(const Material& material) {
  MergeState state;
  state.depth_test = material.depth_test;
  state.depth_write = material.depth_write;
  state.blend = material.transparent;
  state.color_write = material.color_write;
  return state;
}

OutputMerge::OutputMerge(Framebuffer& frame, const MergeState& state) : frame_(frame), state_(state) {}

bool OutputMerge::depth_passes(int x, int y, float depth) const {
  if (!state_.depth_test) return true;
  return depth <= frame_.depth[pixel_index(x, y)];
}

void OutputMerge::write_depth(int x, int y, float depth) {
  if (!state_.depth_test || !state_.depth_write) return;
  frame_.depth[pixel_index(x, y)] = depth;
}

void OutputMerge::write_color(int x, int y, const float color[4]) {
  const size_t pixel = pixel_index(x, y);
  frame_.covered[pixel] = 1;
  if (!state_.color_write) return;
  float* destination = &frame_.color[pixel * 4];
  float source[4];
  for (int c = 0; c < 4; ++c) source[c] = clamp_unit(color[c]);
  if (state_.blend) {
    // three.js r92 NormalBlending, premultipliedAlpha false:
    // blendEquationSeparate(ADD, ADD),
    // blendFuncSeparate(SRC_ALPHA, ONE_MINUS_SRC_ALPHA, ONE, ONE_MINUS_SRC_ALPHA).
    const float alpha = source[3];
    for (int c = 0; c < 3; ++c) {
      destination[c] = clamp_unit(source[c] * alpha + stored_unorm8(destination[c]) * (1.0f - alpha));
    }
    destination[3] = clamp_unit(source[3] + stored_unorm8(destination[3]) * (1.0f - alpha));
    return;
  }
  for (int c = 0; c < 4; ++c) destination[c] = source[c];
}

}  // namespace glint
