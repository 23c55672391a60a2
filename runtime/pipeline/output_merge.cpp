// Per-fragment operations (GL ES 2.0 §4.1) into an RGBA8-like target.
#include "runtime/pipeline/output_merge.h"

#include <algorithm>
#include <cmath>

namespace glint {

namespace {

// The destination as the 8-bit colour buffer holds it, since llvmpipe
// blends against the stored UNORM8 value, not the unrounded one.
float stored_unorm8(float value) { return static_cast<float>(unorm8(value)) / 255.0f; }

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

void OutputMerge::blend(float destination[4], const float color[4]) const {
  float source[4];
  for (int c = 0; c < 4; ++c) source[c] = clamp_unit(color[c]);
  // three.js r92 NormalBlending, premultipliedAlpha false:
  // blendEquationSeparate(ADD, ADD),
  // blendFuncSeparate(SRC_ALPHA, ONE_MINUS_SRC_ALPHA, ONE, ONE_MINUS_SRC_ALPHA).
  const float alpha = source[3];
  for (int c = 0; c < 3; ++c) {
    destination[c] = clamp_unit(source[c] * alpha + stored_unorm8(destination[c]) * (1.0f - alpha));
  }
  destination[3] = clamp_unit(source[3] + stored_unorm8(destination[3]) * (1.0f - alpha));
}

}  // namespace glint
