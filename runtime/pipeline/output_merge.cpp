// Per-fragment operations (GL ES 2.0 §4.1) into an RGBA8-like target.
#include "runtime/pipeline/output_merge.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace glint {

namespace {

// The destination as the 8-bit colour buffer holds it, since llvmpipe
// blends against the stored UNORM8 value, not the unrounded one.
float stored_unorm8(float value) { return static_cast<float>(unorm8(value)) / 255.0f; }

}  // namespace

// Four lanes at a time with SSE2, which every x86-64 has: min(value, 1)
// gives `value < 1 ? value : 1` (MINPS returns its second operand unless the
// first is less), and the mask of `value >= 0`, false for NaN, makes
// negatives and NaN +0 while -0 stays, as clamp_unit does.
uint64_t OutputMerge::clamp_colors(int count, const Scalar* const channels[4], float (*clamped)[kBatchLanes]) {
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  const __m128 infinity = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128 magnitude = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  uint64_t non_finite = 0;
  for (int slot = 0; slot < count; slot += 4) {
    __m128 not_finite = _mm_setzero_ps();
    for (int c = 0; c < 4; ++c) {
      const __m128 value = _mm_loadu_ps(&channels[c][slot].f);
      // !(|value| < inf): NaN and ±Inf.
      not_finite = _mm_or_ps(not_finite, _mm_cmpnlt_ps(_mm_and_ps(value, magnitude), infinity));
      _mm_storeu_ps(&clamped[c][slot], _mm_and_ps(_mm_min_ps(value, one), _mm_cmpge_ps(value, zero)));
    }
    const int in_batch = std::min(4, count - slot);
    const unsigned lanes = static_cast<unsigned>(_mm_movemask_ps(not_finite)) & ((1u << in_batch) - 1u);
    // Four bits added by hand: baseline x86-64 has no POPCNT, and std::popcount would be a libgcc call.
    non_finite += (lanes & 1u) + ((lanes >> 1) & 1u) + ((lanes >> 2) & 1u) + (lanes >> 3);
  }
  return non_finite;
#else
  uint64_t non_finite = 0;
  for (int slot = 0; slot < count; ++slot) {
    bool finite = true;
    for (int c = 0; c < 4; ++c) {
      finite = finite && std::isfinite(channels[c][slot].f);
      clamped[c][slot] = clamp_unit(channels[c][slot].f);
    }
    non_finite += finite ? 0 : 1;
  }
  return non_finite;
#endif
}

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
