// The frame a draw leaves: colour, depth and coverage per pixel, in image
// rows (top first). Shared by the pipeline, the reference drivers and the
// comparisons; it includes nothing of glint's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace glint {

// GL ES 2.0 §2.1.2: a float colour becomes UNORM8 as round(clamp(c, 0, 1) *
// 255), ties to even; NaN clamps to 0. Adding and taking away 2^23 rounds a
// float in [0, 2^23) to the nearest whole number as nearbyint does, without
// a call per channel (-ffp-contract=off keeps the product rounded first).
inline uint8_t unorm8(float value) {
  const float clamped = value >= 0.0f ? (value <= 1.0f ? value : 1.0f) : 0.0f;
  const float scaled = clamped * 255.0f;
  return static_cast<uint8_t>((scaled + 8388608.0f) - 8388608.0f);
}

#if defined(__SSE2__)
// unorm8 of four floats, as four 32-bit integers. The order of max's
// operands matters: maxps gives its second operand when either is NaN, so
// NaN clamps to 0 as in the scalar clamp. The sum and difference with 2^23
// round ties to even as there.
inline __m128i unorm8_of_four(__m128 value) {
  const __m128 clamped = _mm_min_ps(_mm_max_ps(value, _mm_setzero_ps()), _mm_set1_ps(1.0f));
  const __m128 scaled = _mm_mul_ps(clamped, _mm_set1_ps(255.0f));
  const __m128 shift = _mm_set1_ps(8388608.0f);
  return _mm_cvttps_epi32(_mm_sub_ps(_mm_add_ps(scaled, shift), shift));
}
#endif

// What a frame holds after drawing. Row 0 is the image's TOP row (as in a
// PNG); gl_FragCoord's y = 0 is the bottom row, as in GL.
// A frame keeps either `color` or `color8`: the tools that compare or fit
// colours read the float values; a frame drawn only to become an image
// (glint render, glint bench) keeps the 8-bit ones, as a driver's RGBA8
// target does, with the same bytes rgba8() would make of the floats.
struct Framebuffer {
  int width = 0, height = 0;
  std::vector<float> color;     // RGBA per pixel, the fragment's value clamped to [0,1], before 8-bit quantization
  std::vector<uint8_t> color8;  // or RGBA8 per pixel, unorm8 of those values; empty when `color` is kept
  std::vector<float> depth;     // window-space depth in [0,1], 1 = cleared
  std::vector<uint8_t> covered; // 1 where any fragment was written
  std::vector<uint8_t> rgba8() const;  // the image as 8-bit RGBA, top row first
  bool keeps_float_color() const { return color8.empty(); }
};

// Largest width or height accepted; bigger sizes are refused before allocating.
constexpr int kMaxFramebufferSide = 16384;

}  // namespace glint
