// The frame a draw leaves: colour, depth and coverage per pixel, in image
// rows (top first). Shared by the pipeline, the reference drivers and the
// comparisons; it includes nothing of glint's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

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

// What a frame holds after drawing. Row 0 is the image's TOP row (as in a
// PNG); gl_FragCoord's y = 0 is the bottom row, as in GL.
struct Framebuffer {
  int width = 0, height = 0;
  std::vector<float> color;     // RGBA per pixel, the fragment's value clamped to [0,1], before 8-bit quantization
  std::vector<float> depth;     // window-space depth in [0,1], 1 = cleared
  std::vector<uint8_t> covered; // 1 where any fragment was written
  std::vector<uint8_t> rgba8() const;  // the image as 8-bit RGBA, top row first
};

// Largest width or height accepted; bigger sizes are refused before allocating.
constexpr int kMaxFramebufferSide = 16384;

}  // namespace glint
