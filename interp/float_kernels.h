// Scalar definitions of the GLSL ES 1.00 §8 functions and of the integer and
// conversion ops, as IEEE float32 / two's-complement int32. The executor maps
// them over a batch of lanes, so each is branch-free where it matters for
// vectorization, and none can trap or invoke undefined behaviour.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace glint::kernels {

// Floats at or above 2^23 in magnitude have no fractional bits.
constexpr float kFirstWholeOnlyFloat = 8388608.0f;

// Chooses between two already computed floats with integer masks. GCC 12
// under the default -ftrapping-math sinks float arithmetic into the branch
// of a plain "c ? a : b" and then refuses to vectorize the loop; a bitwise
// blend leaves nothing to sink.
inline float pick(bool condition, float if_true, float if_false) {
  uint32_t mask = 0u - static_cast<uint32_t>(condition);
  return std::bit_cast<float>((std::bit_cast<uint32_t>(if_true) & mask) |
                              (std::bit_cast<uint32_t>(if_false) & ~mask));
}

// floorf/ceilf are library calls on baseline x86-64 (no SSE4.1 roundps), so
// they are spelled with the 2^23 trick: adding and subtracting 2^23 rounds a
// smaller float to a whole number, which is then corrected by one. Larger
// values, infinities and NaN pass through unchanged; copysign keeps the sign
// of zero results (floor(-0.0) = -0.0, ceil(-0.5) = -0.0).
inline float floor_float(float x) {
  float shift = std::copysign(kFirstWholeOnlyFloat, x);
  float rounded = (x + shift) - shift;
  float floored = pick(rounded > x, rounded - 1.0f, rounded);
  return pick(std::fabs(x) < kFirstWholeOnlyFloat, std::copysign(floored, x), x);
}

inline float ceil_float(float x) {
  float shift = std::copysign(kFirstWholeOnlyFloat, x);
  float rounded = (x + shift) - shift;
  float ceiled = pick(rounded < x, rounded + 1.0f, rounded);
  return pick(std::fabs(x) < kFirstWholeOnlyFloat, std::copysign(ceiled, x), x);
}

// GLSL ES 1.00 §8.3: fract(x) = x - floor(x); can round to 1.0 for tiny negative x, as on GPUs.
inline float fract_float(float x) { return x - floor_float(x); }

// GLSL ES 1.00 §8.3: mod(x, y) = x - y * floor(x / y); mod(x, 0) is NaN here.
inline float mod_float(float x, float y) { return x - y * floor_float(x / y); }

// GLSL ES 1.00 §8.3: min returns y if y < x, otherwise x; max returns y if x < y.
// Spelled that way so a NaN operand behaves as the spec's comparison says.
inline float min_float(float x, float y) { return pick(y < x, y, x); }
inline float max_float(float x, float y) { return pick(x < y, y, x); }
inline float clamp_float(float x, float low, float high) { return min_float(max_float(x, low), high); }

// sign(NaN) stays NaN and sign(-0.0) stays -0.0.
inline float sign_float(float x) { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : x); }

inline float step_float(float edge, float x) { return x < edge ? 0.0f : 1.0f; }

// GLSL ES 1.00 §8.3: undefined for edge0 >= edge1; this formula then gives
// whatever IEEE says (NaN for edge0 == edge1 at x == edge0), as drivers do.
inline float smoothstep_float(float edge0, float edge1, float x) {
  float t = clamp_float((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

inline float mix_float(float x, float y, float a) { return x * (1.0f - a) + y * a; }

inline float radians_float(float degrees) { return degrees * 0.017453292519943295f; }
inline float degrees_float(float radians) { return radians * 57.29577951308232f; }

inline float inverse_sqrt_float(float x) { return 1.0f / std::sqrt(x); }

// GLSL ES 1.00 §8.2: pow(x, y) is undefined for x < 0, and for x == 0 with y <= 0.
// Desktop drivers and llvmpipe compute exp2(y * log2(x)), which is NaN for
// every x < 0. glint uses powf, the correctly rounded reference, so results
// match drivers within a few ulp, but forces NaN for x < 0 because powf would
// give a finite value for whole y (powf(-2, 2) = 4) where no driver does.
// pow(0, 0) stays powf's 1 (drivers give NaN); the checker reports that case.
inline float pow_float(float x, float y) {
  return x < 0.0f ? std::numeric_limits<float>::quiet_NaN() : std::pow(x, y);
}

// GLSL ES 1.00 §5.4.1: float to int truncates toward zero. NaN and values
// outside int32 are undefined there and UB in C++, so they are clamped: NaN
// gives 0, too large gives INT32_MAX, too small INT32_MIN.
inline int32_t float_to_int(float x) {
  constexpr float kTwoTo31 = 2147483648.0f;
  constexpr float kLargestBelowTwoTo31 = 2147483520.0f;
  float in_range = x < -kTwoTo31 ? -kTwoTo31 : (x > kLargestBelowTwoTo31 ? kLargestBelowTwoTo31 : x);
  in_range = x == x ? in_range : 0.0f;
  int32_t truncated = static_cast<int32_t>(in_range);
  return x >= kTwoTo31 ? std::numeric_limits<int32_t>::max() : truncated;
}

// Integer arithmetic wraps, as it does on every GPU; done in uint32_t because
// signed overflow is undefined in C++.
inline int32_t int_add(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) + static_cast<uint32_t>(b));
}
inline int32_t int_subtract(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) - static_cast<uint32_t>(b));
}
inline int32_t int_multiply(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) * static_cast<uint32_t>(b));
}
inline int32_t int_negate(int32_t a) { return static_cast<int32_t>(0u - static_cast<uint32_t>(a)); }

// x / 0 gives 0 and INT32_MIN / -1 gives INT32_MIN instead of trapping: the
// divisor is replaced by 1 in both cases, then the zero case is masked.
inline int32_t int_divide(int32_t a, int32_t b) {
  bool overflows = a == std::numeric_limits<int32_t>::min() && b == -1;
  int32_t safe_divisor = (b == 0 || overflows) ? 1 : b;
  int32_t quotient = a / safe_divisor;
  return b == 0 ? 0 : quotient;
}

}  // namespace glint::kernels
