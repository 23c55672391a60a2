// Scalar definitions of the GLSL ES 1.00 §8 functions and of the integer and
// conversion ops, as IEEE float32 or float64 / two's-complement int32. The executor maps
// them over a batch of lanes, so each is branch-free where it matters for
// vectorization, and none can trap or invoke undefined behaviour.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace glint::kernels {

// The executor computes in float (Fp32, MediumpAsFp16) or double (Fp64), so
// every float kernel takes its real type as a template parameter; Bits is
// the unsigned integer of the same width.
template <class Real>
using BitsOf = std::conditional_t<sizeof(Real) == 4, uint32_t, uint64_t>;

// Reals at or above this magnitude have no fractional bits (2^23, 2^52).
template <class Real>
constexpr Real kFirstWholeOnly = sizeof(Real) == 4 ? Real(8388608.0) : Real(4503599627370496.0);

// Chooses between two already computed reals with integer masks. GCC 12
// under the default -ftrapping-math sinks float arithmetic into the branch
// of a plain "c ? a : b" and then refuses to vectorize the loop; a bitwise
// blend leaves nothing to sink.
template <class Real>
[[gnu::always_inline]] inline Real pick(bool condition, Real if_true, Real if_false) {
  using Bits = BitsOf<Real>;
  Bits mask = Bits{0} - static_cast<Bits>(condition);
  return std::bit_cast<Real>((std::bit_cast<Bits>(if_true) & mask) | (std::bit_cast<Bits>(if_false) & ~mask));
}

// floorf/ceilf are library calls on baseline x86-64 (no SSE4.1 roundps), so
// they are spelled with the 2^23 trick: adding and subtracting 2^23 rounds a
// smaller float to a whole number, which is then corrected by one. Larger
// values, infinities and NaN pass through unchanged; copysign keeps the sign
// of zero results (floor(-0.0) = -0.0, ceil(-0.5) = -0.0).
template <class Real>
[[gnu::always_inline]] inline Real floor_real(Real x) {
  Real shift = std::copysign(kFirstWholeOnly<Real>, x);
  Real rounded = (x + shift) - shift;
  Real floored = pick(rounded > x, rounded - Real(1), rounded);
  return pick(std::fabs(x) < kFirstWholeOnly<Real>, std::copysign(floored, x), x);
}

template <class Real>
[[gnu::always_inline]] inline Real ceil_real(Real x) {
  Real shift = std::copysign(kFirstWholeOnly<Real>, x);
  Real rounded = (x + shift) - shift;
  Real ceiled = pick(rounded < x, rounded + Real(1), rounded);
  return pick(std::fabs(x) < kFirstWholeOnly<Real>, std::copysign(ceiled, x), x);
}

[[gnu::always_inline]] inline float floor_float(float x) { return floor_real(x); }
[[gnu::always_inline]] inline float ceil_float(float x) { return ceil_real(x); }

// The float models compute as llvmpipe does, which runs shaders with the
// FPU's denormals-are-zero and flush-to-zero modes on: every arithmetic op
// and comparison reads a denormal as a zero of its sign and gives zero
// where its result would be denormal, while moves, negation and abs keep
// the bits. The executor turns those modes on for float runs
// (interp/float_environment.h); libm reads its argument's bits, so the
// arguments of libm calls that would see them are flushed here as well,
// and so is the value min and max choose. Double (the Fp64 reference)
// keeps IEEE denormals.
template <class Real>
[[gnu::always_inline]] inline Real denormal_as_zero(Real x) {
  if constexpr (sizeof(Real) == 4) {
    // Integer ops, so that a lane loop calling this still vectorizes.
    const uint32_t bits = std::bit_cast<uint32_t>(x);
    const uint32_t zero_exponent = (bits & 0x7f800000u) == 0 ? ~0u : 0u;
    return std::bit_cast<Real>(bits & ~(zero_exponent & 0x7fffffffu));
  } else {
    return x;
  }
}

// GLSL ES 1.00 §8.3: fract(x) = x - floor(x); can round to 1.0 for tiny negative x, as on GPUs.
template <class Real>
[[gnu::always_inline]] inline Real fract_real(Real x) { return x - floor_real(x); }

// GLSL ES 1.00 §8.3: mod(x, y) = x - y * floor(x / y); mod(x, 0) is NaN, as in llvmpipe.
template <class Real>
[[gnu::always_inline]] inline Real mod_real(Real x, Real y) { return x - y * floor_real(x / y); }

// GLSL ES 1.00 §8.3 defines min and max by comparison and leaves NaN open.
// llvmpipe (gallivm's lp_build_min/max with "return the other operand on
// NaN", as NIR's fmin/fmax ask) gives the operand that is not NaN, and for
// equal operands (+0 and -0) the second: min(NaN, 0) = 0 = min(0, NaN),
// max(-0, +0) = +0, max(+0, -0) = -0. So N.L = 0/0 clamped by max(..., 0)
// is 0, not NaN, as in the browser. The comparison is SSE's minps or
// maxps, which gives a denormal operand as the zero it reads it as (so the
// chosen value is flushed here); the NaN fix-up after it is a plain
// select, which keeps x's bits.
template <class Real>
[[gnu::always_inline]] inline Real min_real(Real x, Real y) { return pick(y != y, x, denormal_as_zero(pick(x < y, x, y))); }
template <class Real>
[[gnu::always_inline]] inline Real max_real(Real x, Real y) { return pick(y != y, x, denormal_as_zero(pick(x > y, x, y))); }
// §8.3: min(max(x, minVal), maxVal), which is how Mesa lowers it.
template <class Real>
[[gnu::always_inline]] inline Real clamp_real(Real x, Real low, Real high) {
  return min_real(max_real(x, low), high);
}

// §8.3: 1 for x > 0, -1 for x < 0, else 0. llvmpipe gives +0 for NaN and
// for -0 (neither compares greater or less than zero).
template <class Real>
[[gnu::always_inline]] inline Real sign_real(Real x) { return pick(x > Real(0), Real(1), pick(x < Real(0), Real(-1), Real(0))); }

// §8.3: 0 for x < edge, else 1. Mesa spells it x >= edge, so a NaN edge or x gives 0.
template <class Real>
[[gnu::always_inline]] inline Real step_real(Real edge, Real x) { return pick(x >= edge, Real(1), Real(0)); }

// §8.3: undefined for edge0 >= edge1; then this formula gives what llvmpipe
// gives. Mesa multiplies t * (t * (3 - 2t)), in that order; a NaN t (from
// 0/0 or NaN operands) is clamped to 0 by min and max as above.
template <class Real>
[[gnu::always_inline]] inline Real smoothstep_real(Real edge0, Real edge1, Real x) {
  Real t = clamp_real((x - edge0) / (edge1 - edge0), Real(0), Real(1));
  return t * (t * (Real(3) - Real(2) * t));
}

// §8.3: x * (1 - a) + y * a. Mesa lowers it as x + a * (y - x), which
// differs at infinities: mix(0, Inf, Inf) is Inf, mix(-Inf, Inf, Inf) NaN.
template <class Real>
[[gnu::always_inline]] inline Real mix_real(Real x, Real y, Real a) { return x + a * (y - x); }

template <class Real>
[[gnu::always_inline]] inline Real radians_real(Real degrees) { return degrees * Real(0.017453292519943295); }
template <class Real>
[[gnu::always_inline]] inline Real degrees_real(Real radians) { return radians * Real(57.29577951308232); }

template <class Real>
[[gnu::always_inline]] inline Real inverse_sqrt_real(Real x) { return Real(1) / std::sqrt(x); }

// §8.1: Mesa defines tan as sin / cos.
template <class Real>
[[gnu::always_inline]] inline Real tan_real(Real x) {
  x = denormal_as_zero(x);
  return std::sin(x) / std::cos(x);
}

// GLSL ES 1.00 §8.2: pow(x, y) is undefined for x < 0, and for x = 0 with
// y <= 0. llvmpipe (lp_build_pow) computes exp2(y * log2(x)), then gives 0
// wherever x compares unordered-or-equal to 0: for x = ±0 and x = NaN,
// whatever y is (a denormal x compares equal to 0 in the run's
// denormals-are-zero mode). glint takes powf's value elsewhere (llvmpipe's
// exp2 and log2 are a few ulp from it) except where y * log2(x) is NaN and
// so is the driver's result: x < 0, y NaN, x = 1 with y = ±Inf, x = +Inf
// with y = 0. Split from the libm call so that the executor can apply it to
// a whole batch of powf results in one vectorized pass.
template <class Real>
[[gnu::always_inline]] inline Real pow_special_cases(Real x, Real y, Real power) {
  constexpr Real kInfinity = std::numeric_limits<Real>::infinity();
  const bool exponent_is_nan = (x < Real(0)) | (y != y) | ((x == Real(1)) & (std::fabs(y) == kInfinity)) |
                               ((x == kInfinity) & (y == Real(0)));
  return pick((x == Real(0)) | (x != x), Real(0), pick(exponent_is_nan, std::numeric_limits<Real>::quiet_NaN(), power));
}
template <class Real>
[[gnu::always_inline]] inline Real pow_real(Real x, Real y) { return pow_special_cases(x, y, std::pow(x, y)); }

// §8.1 asin and acos as Mesa defines them (a polynomial about 1e-4 from the
// true value): sign(x) * (pi/2 - sqrt(1 - |x|) * (pi/2 + |x| * (pi/4 - 1 +
// |x| * (p0 + |x| * p1)))). sign() is the one above, so asin(-0) = +0 and
// asin(NaN) = NaN.
template <class Real>
[[gnu::always_inline]] inline Real arc_sine_polynomial(Real x, Real p0, Real p1) {
  constexpr Real kHalfPi = Real(1.57079632679489661923);
  constexpr Real kQuarterPiMinusOne = Real(0.785398163397448309616) - Real(1);
  const Real magnitude = std::fabs(x);
  const Real series = kHalfPi + magnitude * (kQuarterPiMinusOne + magnitude * (p0 + magnitude * p1));
  return sign_real(x) * (kHalfPi - std::sqrt(Real(1) - magnitude) * series);
}
template <class Real>
[[gnu::always_inline]] inline Real asin_real(Real x) { return arc_sine_polynomial(x, Real(0.086566724), Real(-0.03102955)); }
template <class Real>
[[gnu::always_inline]] inline Real acos_real(Real x) {
  return Real(1.57079632679489661923) - arc_sine_polynomial(x, Real(0.08132463), Real(-0.02363318));
}

// §8.1 atan(y_over_x) as Mesa's NIR defines it: reduced to [0, 1] by
// min(|x|, 1) / max(|x|, 1), an odd polynomial of degree 11, the reduction
// undone, and the sign of sign(x) applied. With min and max returning the
// operand that is not NaN, atan(NaN) = 0; atan(-0) = +0.
template <class Real>
[[gnu::always_inline]] inline Real atan_real(Real y_over_x) {
  const Real magnitude = std::fabs(y_over_x);
  const Real x = min_real(magnitude, Real(1)) / max_real(magnitude, Real(1));
  const Real x2 = x * x;
  const Real x3 = x2 * x, x5 = x3 * x2, x7 = x5 * x2, x9 = x7 * x2, x11 = x9 * x2;
  Real sum = x * Real(0.9999793128310355);
  sum = sum + x3 * Real(-0.3326756418091246);
  sum = sum + x5 * Real(0.1938924977115610);
  sum = sum + x7 * Real(-0.1173503194786851);
  sum = sum + x9 * Real(0.0536813784310406);
  sum = sum + x11 * Real(-0.0121323213173444);
  const Real reduced = pick(Real(1) < magnitude, Real(1), Real(0));
  sum = reduced * (sum * Real(-2) + Real(1.57079632679489661923)) + sum;
  return sum * sign_real(y_over_x);
}

// §8.1 atan(y, x) as Mesa's NIR defines it: on the left half-plane the
// coordinates are turned a quarter turn, |x| = |y| counts as tan = 1 (so
// atan(0, 0) is 3pi/4 and atan(Inf, Inf) pi/4), and the sign comes from
// min(y, 1 / t) < 0. Huge denominators are scaled by 1/4 so that 1/t keeps
// its precision.
template <class Real>
[[gnu::always_inline]] inline Real atan2_real(Real y, Real x) {
  constexpr Real kHalfPi = Real(1.57079632679489661923);
  const bool flip = Real(0) >= x;
  const Real s = pick(flip, std::fabs(x), y);
  const Real t = pick(flip, y, std::fabs(x));
  const Real scale = pick(std::fabs(t) >= Real(1e18), Real(0.25), Real(1));
  const Real reciprocal = Real(1) / (t * scale);
  const Real ratio = (s * scale) * reciprocal;
  const Real tangent = pick(std::fabs(x) == std::fabs(y), Real(1), std::fabs(ratio));
  const Real arc = pick(flip, Real(1), Real(0)) * kHalfPi + atan_real(tangent);
  return pick(min_real(y, reciprocal) < Real(0), -arc, arc);
}

// GLSL ES 1.00 §5.4.1: float to int truncates toward zero; NaN and values
// outside int32 are undefined there (and in C++). llvmpipe converts with
// x86's cvttps2dq, which gives INT32_MIN (the "integer indefinite") for
// all of them; so does glint.
template <class Real>
[[gnu::always_inline]] inline int32_t real_to_int(Real x) {
  const bool in_range = x >= Real(-2147483648.0) && x < Real(2147483648.0);
  const int32_t truncated = static_cast<int32_t>(pick(in_range, x, Real(0)));
  return in_range ? truncated : std::numeric_limits<int32_t>::min();
}
[[gnu::always_inline]] inline int32_t float_to_int(float x) { return real_to_int(x); }

// Rounds a float to the nearest IEEE binary16 value (ties to even) and back:
// what a GPU storing a mediump result in a half register keeps. Magnitudes
// from 65520 up overflow to infinity; results below 2^-14 become half
// subnormals (multiples of 2^-24), not zero; infinities and NaN pass through.
[[gnu::always_inline]] inline float round_to_half(float x) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  const uint32_t sign = bits & 0x80000000u;
  const uint32_t magnitude = bits & 0x7fffffffu;
  // Normal halves keep 10 of float's 23 fraction bits; the carry of a
  // round-up moves into the exponent, which is the right next value.
  const uint32_t kept = (magnitude + 0xfffu + ((magnitude >> 13) & 1u)) & ~0x1fffu;
  const float normal = std::bit_cast<float>(kept);
  // Below 2^-14, adding 0.5 makes float's own rounding step 2^-24, the half
  // subnormal step, so the sum rounds (ties to even) to the right multiple.
  const float absolute = std::bit_cast<float>(magnitude);
  const float subnormal = (absolute + 0.5f) - 0.5f;
  float rounded = pick(magnitude < 0x38800000u, subnormal, normal);
  rounded = pick(rounded > 65504.0f, std::numeric_limits<float>::infinity(), rounded);
  rounded = pick(magnitude >= 0x7f800000u, absolute, rounded);
  return std::bit_cast<float>(std::bit_cast<uint32_t>(rounded) | sign);
}

// Integer arithmetic wraps, as it does on every GPU; done in uint32_t because
// signed overflow is undefined in C++.
[[gnu::always_inline]] inline int32_t int_add(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) + static_cast<uint32_t>(b));
}
[[gnu::always_inline]] inline int32_t int_subtract(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) - static_cast<uint32_t>(b));
}
[[gnu::always_inline]] inline int32_t int_multiply(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) * static_cast<uint32_t>(b));
}
[[gnu::always_inline]] inline int32_t int_negate(int32_t a) { return static_cast<int32_t>(0u - static_cast<uint32_t>(a)); }

// x / 0 gives 0 and INT32_MIN / -1 gives INT32_MIN instead of trapping: the
// divisor is replaced by 1 in both cases, then the zero case is masked.
[[gnu::always_inline]] inline int32_t int_divide(int32_t a, int32_t b) {
  bool overflows = a == std::numeric_limits<int32_t>::min() && b == -1;
  int32_t safe_divisor = (b == 0 || overflows) ? 1 : b;
  int32_t quotient = a / safe_divisor;
  return b == 0 ? 0 : quotient;
}

}  // namespace glint::kernels
