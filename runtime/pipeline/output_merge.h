// Output merge: depth test and write, colour clamp, blending and colour
// write into the Framebuffer, with three.js r92's GL state.
#pragma once

#include <cstdint>
#include <cstring>

#include "interp/executor.h"
#include "runtime/framebuffer.h"
#include "runtime/scene.h"

namespace glint {

struct MergeState {
  bool depth_test = true;   // DEPTH_TEST with LEQUAL
  bool depth_write = true;  // depthMask
  bool blend = false;       // three.js NormalBlending
  bool color_write = true;  // colorMask
};

// r92's WebGLRenderer.setMaterial: depthTest, depthWrite, colorWrite, and
// NormalBlending when `transparent`.
MergeState merge_state(const Material& material);

class OutputMerge {
 public:
  OutputMerge(Framebuffer& frame, const MergeState& state);

  const MergeState& state() const { return state_; }
  // A later draw's state, into the same framebuffer.
  void set_state(const MergeState& state) { state_ = state; }

  // These run once per fragment, so they are inline.

  // GL ES 2.0 §4.1.5: the LEQUAL test; always passes when testing is off.
  bool depth_passes(int x, int y, float depth) const {
    return !state_.depth_test || depth <= frame_.depth[pixel_index(x, y)];
  }
  // Writes depth where GL would: only with the depth test enabled (§4.1.5:
  // a disabled test also disables depth writes) and depthMask set.
  void write_depth(int x, int y, float depth) {
    if (state_.depth_test && state_.depth_write) frame_.depth[pixel_index(x, y)] = depth;
  }
  // Clamps, blends and writes one fragment's colour at GL window (x, y).
  void write_color(int x, int y, const float color[4]) {
    const size_t pixel = pixel_index(x, y);
    frame_.covered[pixel] = 1;
    if (!state_.color_write) return;
    if (!frame_.keeps_float_color()) {
      write_color8(&frame_.color8[pixel * 4], color);
      return;
    }
    float* destination = &frame_.color[pixel * 4];
    if (state_.blend) {
      blend(destination, color);
      return;
    }
    // Clamped into a local first, so the pixel is one 16-byte store.
    float clamped[4];
    for (int c = 0; c < 4; ++c) clamped[c] = clamp_unit(color[c]);
    std::memcpy(destination, clamped, sizeof clamped);
  }

  // Whether write_color stores the clamped colour as it is (no blending, colour writes on).
  bool writes_plain_color() const { return state_.color_write && !state_.blend; }
  // write_color for the first `count` lanes of four channels, pixel i at
  // (xs[i], ys[i]), when writes_plain_color(); returns clamp_colors' count
  // of lanes holding NaN or ±Inf.
  uint64_t write_colors(int count, const Scalar* const channels[4], const int32_t* xs, const int32_t* ys);

  // The depth values of framebuffer row `row` (y-down, row 0 at the top).
  float* depth_row(int row) { return frame_.depth.data() + static_cast<size_t>(row) * static_cast<size_t>(frame_.width); }

  // NaN clamps to 0, as a UNORM conversion does (GL ES 2.0 §2.1.2).
  static float clamp_unit(float value) { return value >= 0.0f ? (value < 1.0f ? value : 1.0f) : 0.0f; }
  // clamp_unit of the first `count` lanes of four channels, into one array
  // per channel; returns how many of those lanes hold NaN or ±Inf in any
  // channel, for RenderStatistics.
  static uint64_t clamp_colors(int count, const Scalar* const channels[4], float (*clamped)[kBatchLanes]);

 private:
  // write_colors of colours already clamped, one component array per
  // channel. The buffers' addresses are held in locals: a store to the
  // coverage bytes could otherwise alias them and force a reload per pixel.
  void write_clamped_colors(int count, const int32_t* xs, const int32_t* ys, const float (*clamped)[kBatchLanes]) {
    if (!frame_.keeps_float_color()) {
      write_clamped_colors8(count, xs, ys, clamped);
      return;
    }
    uint8_t* const covered = frame_.covered.data();
    float* const color = frame_.color.data();
    const size_t width = static_cast<size_t>(frame_.width);
    const int top = frame_.height - 1;
    for (int i = 0; i < count; ++i) {
      const size_t pixel = pixel_at(width, top, xs[i], ys[i]);
      const float rgba[4] = {clamped[0][i], clamped[1][i], clamped[2][i], clamped[3][i]};
      covered[pixel] = 1;
      std::memcpy(color + pixel * 4, rgba, sizeof rgba);
    }
  }

  void blend(float destination[4], const float color[4]) const;
  // write_color into an 8-bit frame: the bytes rgba8() makes of the float
  // the float frame would hold, blended against the same stored value.
  void write_color8(uint8_t destination[4], const float color[4]) const;
  void write_clamped_colors8(int count, const int32_t* xs, const int32_t* ys, const float (*clamped)[kBatchLanes]);
  // write_colors into an 8-bit frame with AVX2, clamping and storing in one pass.
  uint64_t write_colors8_avx2(int count, const Scalar* const channels[4], const int32_t* xs, const int32_t* ys);

  // The index of GL pixel (x, y) in a frame `width` pixels wide whose top
  // row is GL row `top`. The batch writers pass the frame's size from
  // locals, which a store to the coverage bytes cannot make them reload.
  static size_t pixel_at(size_t width, int top, int x, int y) {
    return static_cast<size_t>(top - y) * width + static_cast<size_t>(x);
  }
  size_t pixel_index(int x, int y) const {
    return pixel_at(static_cast<size_t>(frame_.width), frame_.height - 1, x, y);
  }

  Framebuffer& frame_;
  MergeState state_;
};

}  // namespace glint
