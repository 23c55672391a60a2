// Per-fragment operations (GL ES 2.0 §4.1) into an RGBA8-like target.
#include "runtime/pipeline/output_merge.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <xmmintrin.h>
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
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

void OutputMerge::write_color8(uint8_t destination[4], const float color[4]) const {
  float value[4];
  if (state_.blend) {
    // The float frame blends against unorm8 of what it holds, which is these bytes.
    for (int c = 0; c < 4; ++c) value[c] = static_cast<float>(destination[c]) / 255.0f;
    blend(value, color);
  } else {
    for (int c = 0; c < 4; ++c) value[c] = clamp_unit(color[c]);
  }
  const uint8_t bytes[4] = {unorm8(value[0]), unorm8(value[1]), unorm8(value[2]), unorm8(value[3])};
  std::memcpy(destination, bytes, sizeof bytes);
}

// The batch's bytes first, four pixels at a time (their channels turned
// from one array per channel into RGBA order), then one 4-byte store per pixel.
void OutputMerge::write_clamped_colors8(int count, const int32_t* xs, const int32_t* ys,
                                        const float (*clamped)[kBatchLanes]) {
  alignas(64) uint8_t bytes[kBatchLanes][4];
#if defined(__SSE2__)
  for (int i = 0; i < count; i += 4) {
    __m128 red = _mm_load_ps(&clamped[0][i]), green = _mm_load_ps(&clamped[1][i]);
    __m128 blue = _mm_load_ps(&clamped[2][i]), alpha = _mm_load_ps(&clamped[3][i]);
    _MM_TRANSPOSE4_PS(red, green, blue, alpha);  // now pixel i, i + 1, i + 2, i + 3 as RGBA
    const __m128i first = _mm_packs_epi32(unorm8_of_four(red), unorm8_of_four(green));
    const __m128i second = _mm_packs_epi32(unorm8_of_four(blue), unorm8_of_four(alpha));
    _mm_store_si128(reinterpret_cast<__m128i*>(bytes[i]), _mm_packus_epi16(first, second));
  }
#else
  for (int i = 0; i < count; ++i) {
    for (int c = 0; c < 4; ++c) bytes[i][c] = unorm8(clamped[c][i]);
  }
#endif
  uint8_t* const covered = frame_.covered.data();
  uint8_t* const color = frame_.color8.data();
  const size_t width = static_cast<size_t>(frame_.width);
  const int top = frame_.height - 1;
  for (int i = 0; i < count; ++i) {
    const size_t pixel = pixel_at(width, top, xs[i], ys[i]);
    covered[pixel] = 1;
    std::memcpy(color + pixel * 4, bytes[i], 4);
  }
}

uint64_t OutputMerge::write_colors(int count, const Scalar* const channels[4], const int32_t* xs, const int32_t* ys) {
#if defined(__x86_64__)
  // Where the interpreter runs its AVX2 kernels, so that GLINT_KERNELS=baseline
  // gives this path's baseline too, as a CPU without AVX2 would.
  static const bool avx2 = std::strcmp(Executor::kernel_set(), "avx2") == 0 && __builtin_cpu_supports("popcnt");
  if (avx2 && !frame_.keeps_float_color()) return write_colors8_avx2(count, channels, xs, ys);
#endif
  alignas(64) float clamped[4][kBatchLanes];
  const uint64_t non_finite = clamp_colors(count, channels, clamped);
  write_clamped_colors(count, xs, ys, clamped);
  return non_finite;
}

#if defined(__x86_64__)
// clamp_colors' clamp and unorm8_of_four's rounding, eight lanes at a time
// and in the same operations, so the bytes are write_clamped_colors8's. A
// pixel's four bytes are its channels shifted into one word; eight pixels
// side by side in one row are stored at once, any others one by one in
// lane order, so that of two fragments at one pixel the later stays.
__attribute__((target("avx2,popcnt")))
uint64_t OutputMerge::write_colors8_avx2(int count, const Scalar* const channels[4], const int32_t* xs,
                                         const int32_t* ys) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f), scale = _mm256_set1_ps(255.0f);
  const __m256 shift = _mm256_set1_ps(8388608.0f);
  const __m256 infinity = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256 magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256i lane_offsets = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  uint8_t* const covered = frame_.covered.data();
  uint8_t* const color = frame_.color8.data();
  const size_t width = static_cast<size_t>(frame_.width);
  const int top = frame_.height - 1;
  uint64_t non_finite = 0;
  for (int slot = 0; slot < count; slot += 8) {
    __m256 not_finite = zero;
    __m256i words = _mm256_setzero_si256();
    for (int c = 0; c < 4; ++c) {
      const __m256 value = _mm256_loadu_ps(&channels[c][slot].f);
      not_finite = _mm256_or_ps(not_finite, _mm256_cmp_ps(_mm256_and_ps(value, magnitude), infinity, _CMP_NLT_UQ));
      const __m256 clamped = _mm256_and_ps(_mm256_min_ps(value, one), _mm256_cmp_ps(value, zero, _CMP_GE_OQ));
      const __m256 unit = _mm256_min_ps(_mm256_max_ps(clamped, zero), one);
      const __m256i byte = _mm256_cvttps_epi32(_mm256_sub_ps(_mm256_add_ps(_mm256_mul_ps(unit, scale), shift), shift));
      words = _mm256_or_si256(words, _mm256_slli_epi32(byte, 8 * c));
    }
    const int in_batch = std::min(8, count - slot);
    non_finite += static_cast<uint64_t>(
        __builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(not_finite)) & ((1u << in_batch) - 1u)));
    if (in_batch == 8) {
      const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(xs + slot));
      const __m256i y = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ys + slot));
      const __m256i in_row = _mm256_and_si256(
          _mm256_cmpeq_epi32(x, _mm256_add_epi32(_mm256_set1_epi32(xs[slot]), lane_offsets)),
          _mm256_cmpeq_epi32(y, _mm256_set1_epi32(ys[slot])));
      if (_mm256_movemask_epi8(in_row) == -1) {
        const size_t pixel = pixel_at(width, top, xs[slot], ys[slot]);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(color + pixel * 4), words);
        std::memset(covered + pixel, 1, 8);
        continue;
      }
    }
    alignas(32) uint32_t pixels[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(pixels), words);
    for (int i = 0; i < in_batch; ++i) {
      const size_t pixel = pixel_at(width, top, xs[slot + i], ys[slot + i]);
      covered[pixel] = 1;
      std::memcpy(color + pixel * 4, &pixels[i], 4);
    }
  }
  return non_finite;
}
#endif

}  // namespace glint
