// The vector code takes the steps of glibc's powf and expf (its table-driven
// versions, which compute in double) as glibc's FMA build of them runs them:
// the same reduction, the same coefficients, the same order of operations
// and the same fused multiply-adds, so every rounding is the same one. The
// few lanes outside that code's range take libm's own call. A check made
// once per process turns the vector code off should this machine's libm
// compute otherwise.
#include "interp/exponential_lanes.h"

#include <immintrin.h>

#include <bit>
#include <cmath>
#include <cstring>

namespace glint::exponential {
namespace {

// log2(x) for x = 2^k z: z's range is cut into 16 subintervals, and for each
// log2(z) = log2(c) + log2(1 + r), where 1/c is the subinterval's
// reciprocal below, near 1/its centre, and r = z/c - 1 is small. These
// reciprocals are the ones glibc's powf chose; log2(c) is derived from them.
constexpr double kReciprocals[16] = {
    0x1.661ec79f8f3bep+0, 0x1.571ed4aaf883dp+0, 0x1.49539f0f010b0p+0, 0x1.3c995b0b80385p+0,
    0x1.30d190c8864a5p+0, 0x1.25e227b0b8ea0p+0, 0x1.1bb4a4a1a343fp+0, 0x1.12358f08ae5bap+0,
    0x1.0953f419900a7p+0, 0x1.0000000000000p+0, 0x1.e608cfd9a47acp-1, 0x1.ca4b31f026aa0p-1,
    0x1.b2036576afce6p-1, 0x1.9c2d163a1aa2dp-1, 0x1.886e6037841edp-1, 0x1.767dcf5534862p-1};
// The bits of z's lowest subinterval's start: x's bits less these give k in
// the exponent field and the subinterval in the four bits below it.
constexpr uint32_t kFirstSubinterval = 0x3f330000;
// log2(1 + r) ~ L0 r^5 + L1 r^4 + L2 r^3 + L3 r^2 + L4 r.
constexpr double kLog2Polynomial[5] = {0x1.27616c9496e0bp-2, -0x1.71969a075c67ap-2, 0x1.ec70a6ca7baddp-2,
                                       -0x1.7154748bef6c8p-1, 0x1.71547652ab82bp+0};

// 2^t for t = j/32 + r, |r| <= 1/64: 2^(j/32) from a table, and
// 2^r ~ 1 + E2 r + E1 r^2 + E0 r^3.
constexpr int kExp2TableSize = 32;
constexpr double kExp2Polynomial[3] = {0x1.c6af84b912394p-5, 0x1.ebfce50fac4f3p-3, 0x1.62e42ff0c52d6p-1};
// Adding 1.5 * 2^52 / 32 rounds t to a multiple of 1/32 and leaves 32 t as
// the low bits of the sum.
constexpr double kExp2Shift = 0x1.8p+52 / kExp2TableSize;
// expf(x) = 2^(x / ln 2), reduced as 32 x / ln 2 = 32 j' + r', so the
// polynomial's coefficients are scaled by powers of 1/32 (exactly).
constexpr double kThirtyTwoOverLn2 = 0x1.71547652b82fep+0 * kExp2TableSize;
constexpr double kExpPolynomial[3] = {kExp2Polynomial[0] / (32.0 * 32.0 * 32.0), kExp2Polynomial[1] / (32.0 * 32.0),
                                      kExp2Polynomial[2] / 32.0};
constexpr double kExpShift = 0x1.8p+52;

struct Tables {
  double log2_of_centres[16];
  // 2^(j/32)'s bits less j << 47, so that adding a shifted 32 t puts t's
  // whole part into the exponent.
  uint64_t exp2_fractions[kExp2TableSize];
};

const Tables& tables() {
  static const Tables computed = [] {
    Tables t{};
    for (int i = 0; i < 16; ++i)
      t.log2_of_centres[i] = static_cast<double>(0.0L - std::log2(static_cast<long double>(kReciprocals[i])));
    for (int j = 0; j < kExp2TableSize; ++j) {
      const double power = static_cast<double>(std::exp2(static_cast<long double>(j) / kExp2TableSize));
      t.exp2_fractions[j] = std::bit_cast<uint64_t>(power) - (static_cast<uint64_t>(j) << 47);
    }
    return t;
  }();
  return computed;
}

// The range of the vector code, the same for both codes. powf's fast path
// takes x whose bits less the smallest normal's are at most
// kNormalBitsSpan (a positive normal float), and y whose bits doubled, less
// one, are at most kFiniteNonzeroDoubled (neither zero, infinite nor NaN).
constexpr uint32_t kSmallestNormalBits = 0x00800000, kNormalBitsSpan = 0x7effffff;
constexpr uint32_t kFiniteNonzeroDoubled = 0xfefffffe;
// y log2(x) may reach 126 where its top 16 bits (below the sign) pass
// those of 126.0: there powf checks for overflow and underflow. At or
// below -150 it gives +0; from -149 up it takes the usual path to a
// subnormal result. The rest (overflow, and the ulp below -149 that it
// rounds apart) is left to powf.
constexpr int64_t kLargeExponentTop = static_cast<int64_t>(std::bit_cast<uint64_t>(126.0) >> 47);
constexpr double kZeroAtOrBelow = -150.0, kSubnormalFrom = -149.0;
// expf's fast path: the top 12 bits of |x| at most these, |x| < 88.
constexpr int32_t kExpLargeTop = 0x42a;

namespace avx2 {
#pragma GCC push_options
#pragma GCC target("avx2,fma")
using Doubles = __m256d;
inline Doubles fused(Doubles a, Doubles b, Doubles c) { return _mm256_fmadd_pd(a, b, c); }
inline Doubles fused_subtract(Doubles a, Doubles b, Doubles c) { return _mm256_fmsub_pd(a, b, c); }
inline Doubles product(Doubles a, Doubles b) { return _mm256_mul_pd(a, b); }
inline Doubles sum(Doubles a, Doubles b) { return _mm256_add_pd(a, b); }
inline Doubles difference(Doubles a, Doubles b) { return _mm256_sub_pd(a, b); }
inline Doubles splat(double value) { return _mm256_set1_pd(value); }
#include "interp/exponential_steps.h"

// A table read for four lanes. The masked gather starts from zero where the
// plain one starts from an undefined register, which GCC 12 warns about.
inline __m256i gather(const uint64_t* table, __m256i index) {
  return _mm256_mask_i64gather_epi64(_mm256_setzero_si256(), reinterpret_cast<const long long*>(table), index,
                                     _mm256_set1_epi64x(-1), 8);
}

// A 16-entry table of doubles held in four registers, read at four indices
// (0 to 15, one per 64-bit lane) by permutes and blends: cheaper than a
// gather on CPUs that microcode it.
struct RegisterTable {
  __m256i quarters[4];
};

inline RegisterTable register_table(const double* table) {
  RegisterTable t;
  for (int quarter = 0; quarter < 4; ++quarter) {
    t.quarters[quarter] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(table + 4 * quarter));
  }
  return t;
}

// The permutes' dword indices and the blends' masks for indices `index`.
struct RegisterIndex {
  __m256i dwords;
  __m256d bit2, bit3;
};

inline RegisterIndex register_index(__m128i index) {
  const __m256i wide = _mm256_cvtepu32_epi64(index);
  const __m256i low = _mm256_slli_epi64(_mm256_and_si256(wide, _mm256_set1_epi64x(3)), 1);
  RegisterIndex r;
  r.dwords = _mm256_or_si256(low, _mm256_slli_epi64(_mm256_add_epi64(low, _mm256_set1_epi64x(1)), 32));
  r.bit2 = _mm256_castsi256_pd(_mm256_slli_epi64(wide, 61));
  r.bit3 = _mm256_castsi256_pd(_mm256_slli_epi64(wide, 60));
  return r;
}

inline __m256d look_up(const RegisterTable& t, const RegisterIndex& index) {
  const __m256d q0 = _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(t.quarters[0], index.dwords));
  const __m256d q1 = _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(t.quarters[1], index.dwords));
  const __m256d q2 = _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(t.quarters[2], index.dwords));
  const __m256d q3 = _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(t.quarters[3], index.dwords));
  return _mm256_blendv_pd(_mm256_blendv_pd(q0, q1, index.bit2), _mm256_blendv_pd(q2, q3, index.bit2), index.bit3);
}

// 2^(j/32) for a reduction's j, with j's whole part added to its exponent.
inline __m256d scale_of(const Exp2Reduction& reduced, const uint64_t* fractions) {
  const __m256i shifted_bits = _mm256_castpd_si256(reduced.shifted);
  const __m256i index = _mm256_and_si256(shifted_bits, _mm256_set1_epi64x(kExp2TableSize - 1));
  return _mm256_castsi256_pd(_mm256_add_epi64(gather(fractions, index), _mm256_slli_epi64(shifted_bits, 47)));
}

// Unsigned a > b for 32-bit lanes, which AVX2 compares only as signed.
inline __m256i above_unsigned(__m256i a, uint32_t b) {
  const __m256i flip = _mm256_set1_epi32(static_cast<int>(0x80000000u));
  return _mm256_cmpgt_epi32(_mm256_xor_si256(a, flip), _mm256_set1_epi32(static_cast<int>(b ^ 0x80000000u)));
}

// powf for eight lanes; returns the lanes it leaves to libm.
uint32_t pow8(const Scalar* x, const Scalar* y, Scalar* result, const Tables& t, const RegisterTable& reciprocals,
              const RegisterTable& log2_of_centres) {
  const __m256i x_bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x));
  const __m256i y_bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(y));
  const __m256i x_outside =
      above_unsigned(_mm256_sub_epi32(x_bits, _mm256_set1_epi32(kSmallestNormalBits)), kNormalBitsSpan);
  const __m256i y_outside =
      above_unsigned(_mm256_sub_epi32(_mm256_add_epi32(y_bits, y_bits), _mm256_set1_epi32(1)), kFiniteNonzeroDoubled);
  uint32_t outside =
      static_cast<uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_or_si256(x_outside, y_outside))));

  const __m256i offset = _mm256_sub_epi32(x_bits, _mm256_set1_epi32(static_cast<int>(kFirstSubinterval)));
  const __m256i subinterval = _mm256_and_si256(_mm256_srli_epi32(offset, 19), _mm256_set1_epi32(15));
  const __m256i exponent_bits = _mm256_and_si256(offset, _mm256_set1_epi32(static_cast<int>(0xff800000u)));
  const __m256i z_bits = _mm256_sub_epi32(x_bits, exponent_bits);
  const __m256i exponent = _mm256_srai_epi32(exponent_bits, 23);
  const __m256 y_floats = _mm256_castsi256_ps(y_bits);
  const __m256 z_floats = _mm256_castsi256_ps(z_bits);

  __m128 halves[2];
  for (int half = 0; half < 2; ++half) {
    const __m128i index = half == 0 ? _mm256_castsi256_si128(subinterval) : _mm256_extracti128_si256(subinterval, 1);
    const __m128i k = half == 0 ? _mm256_castsi256_si128(exponent) : _mm256_extracti128_si256(exponent, 1);
    const __m256d z =
        _mm256_cvtps_pd(half == 0 ? _mm256_castps256_ps128(z_floats) : _mm256_extractf128_ps(z_floats, 1));
    const __m256d y_wide =
        _mm256_cvtps_pd(half == 0 ? _mm256_castps256_ps128(y_floats) : _mm256_extractf128_ps(y_floats, 1));
    const RegisterIndex where = register_index(index);
    const __m256d exponent_of_result = exponent_of_power(z, look_up(reciprocals, where), _mm256_cvtepi32_pd(k),
                                                         look_up(log2_of_centres, where), y_wide);

    const __m256i top =
        _mm256_and_si256(_mm256_srli_epi64(_mm256_castpd_si256(exponent_of_result), 47), _mm256_set1_epi64x(0xffff));
    const __m256d large = _mm256_castsi256_pd(_mm256_cmpgt_epi64(top, _mm256_set1_epi64x(kLargeExponentTop)));
    const __m256d underflows = _mm256_cmp_pd(exponent_of_result, splat(kZeroAtOrBelow), _CMP_LE_OQ);
    const __m256d subnormal = _mm256_and_pd(_mm256_cmp_pd(exponent_of_result, splat(kSubnormalFrom), _CMP_GE_OQ),
                                            _mm256_cmp_pd(exponent_of_result, _mm256_setzero_pd(), _CMP_LT_OQ));
    const __m256d left = _mm256_andnot_pd(_mm256_or_pd(underflows, subnormal), large);
    outside |= static_cast<uint32_t>(_mm256_movemask_pd(left)) << (4 * half);
    const Exp2Reduction reduced = reduce_for_exp2(exponent_of_result);
    const __m256d power = scaled_exp2_polynomial(reduced.r, scale_of(reduced, t.exp2_fractions), kExp2Polynomial);
    halves[half] = _mm256_cvtpd_ps(_mm256_andnot_pd(underflows, power));
  }
  _mm256_storeu_ps(&result[0].f, _mm256_set_m128(halves[1], halves[0]));
  return outside;
}

// expf for eight lanes; returns the lanes it leaves to libm.
uint32_t exp8(const Scalar* x, Scalar* result, const Tables& t) {
  const __m256i x_bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x));
  const __m256i top = _mm256_and_si256(_mm256_srli_epi32(x_bits, 20), _mm256_set1_epi32(0x7ff));
  const uint32_t outside = static_cast<uint32_t>(
      _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(top, _mm256_set1_epi32(kExpLargeTop)))));
  const __m256 x_floats = _mm256_castsi256_ps(x_bits);
  __m128 halves[2];
  for (int half = 0; half < 2; ++half) {
    const Exp2Reduction reduced = reduce_for_exp(
        _mm256_cvtps_pd(half == 0 ? _mm256_castps256_ps128(x_floats) : _mm256_extractf128_ps(x_floats, 1)));
    halves[half] =
        _mm256_cvtpd_ps(scaled_exp2_polynomial(reduced.r, scale_of(reduced, t.exp2_fractions), kExpPolynomial));
  }
  _mm256_storeu_ps(&result[0].f, _mm256_set_m128(halves[1], halves[0]));
  return outside;
}

uint64_t pow_vector(const Scalar* x, const Scalar* y, Scalar* result, uint64_t wanted) {
  const Tables& t = tables();
  const RegisterTable reciprocals = register_table(kReciprocals), log2_of_centres = register_table(t.log2_of_centres);
  return each_wanted_eight(
      wanted, [&](int lane) { return pow8(x + lane, y + lane, result + lane, t, reciprocals, log2_of_centres); });
}

uint64_t exp_vector(const Scalar* x, Scalar* result, uint64_t wanted) {
  const Tables& t = tables();
  return each_wanted_eight(wanted, [&](int lane) { return exp8(x + lane, result + lane, t); });
}

#pragma GCC pop_options
}  // namespace avx2

// GCC 12's AVX-512 shifts and conversions start from an undefined register,
// which they overwrite in full, and then warn that it may be used
// uninitialized; the warning is off for the AVX-512 code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// The same steps with AVX-512: eight lanes in one register of doubles, and
// each 16-entry table in two registers that one permute reads.
namespace avx512 {
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,avx2,fma")
using Doubles = __m512d;
inline Doubles fused(Doubles a, Doubles b, Doubles c) { return _mm512_fmadd_pd(a, b, c); }
inline Doubles fused_subtract(Doubles a, Doubles b, Doubles c) { return _mm512_fmsub_pd(a, b, c); }
inline Doubles product(Doubles a, Doubles b) { return _mm512_mul_pd(a, b); }
inline Doubles sum(Doubles a, Doubles b) { return _mm512_add_pd(a, b); }
inline Doubles difference(Doubles a, Doubles b) { return _mm512_sub_pd(a, b); }
inline Doubles splat(double value) { return _mm512_set1_pd(value); }
#include "interp/exponential_steps.h"

struct WideTables {
  __m512d reciprocals[2], log2_of_centres[2];
  __m512i exp2_fractions[4];
};

inline WideTables wide_tables(const Tables& t) {
  WideTables wide;
  for (int half = 0; half < 2; ++half) {
    wide.reciprocals[half] = _mm512_loadu_pd(kReciprocals + 8 * half);
    wide.log2_of_centres[half] = _mm512_loadu_pd(t.log2_of_centres + 8 * half);
  }
  for (int quarter = 0; quarter < 4; ++quarter) {
    wide.exp2_fractions[quarter] = _mm512_loadu_si512(t.exp2_fractions + 8 * quarter);
  }
  return wide;
}

// 2^(j/32) for a reduction's j, with j's whole part added to its exponent:
// entries 0-15 or 16-31 by bit 4 of the index.
inline __m512d scale_of(const Exp2Reduction& reduced, const WideTables& tables) {
  const __m512i shifted_bits = _mm512_castpd_si512(reduced.shifted);
  const __m512i low = _mm512_permutex2var_epi64(tables.exp2_fractions[0], shifted_bits, tables.exp2_fractions[1]);
  const __m512i high = _mm512_permutex2var_epi64(tables.exp2_fractions[2], shifted_bits, tables.exp2_fractions[3]);
  const __mmask8 upper = _mm512_test_epi64_mask(shifted_bits, _mm512_set1_epi64(16));
  return _mm512_castsi512_pd(
      _mm512_add_epi64(_mm512_mask_blend_epi64(upper, low, high), _mm512_slli_epi64(shifted_bits, 47)));
}

uint32_t pow8(const Scalar* x, const Scalar* y, Scalar* result, const WideTables& tables) {
  const __m256i x_bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x));
  const __m256i y_bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(y));
  const __mmask8 x_outside = _mm256_cmpgt_epu32_mask(_mm256_sub_epi32(x_bits, _mm256_set1_epi32(kSmallestNormalBits)),
                                                     _mm256_set1_epi32(kNormalBitsSpan));
  const __mmask8 y_outside =
      _mm256_cmpgt_epu32_mask(_mm256_sub_epi32(_mm256_add_epi32(y_bits, y_bits), _mm256_set1_epi32(1)),
                              _mm256_set1_epi32(static_cast<int>(kFiniteNonzeroDoubled)));
  const __m256i offset = _mm256_sub_epi32(x_bits, _mm256_set1_epi32(static_cast<int>(kFirstSubinterval)));
  const __m512i subinterval =
      _mm512_cvtepu32_epi64(_mm256_and_si256(_mm256_srli_epi32(offset, 19), _mm256_set1_epi32(15)));
  const __m256i exponent_bits = _mm256_and_si256(offset, _mm256_set1_epi32(static_cast<int>(0xff800000u)));
  const __m512d z = _mm512_cvtps_pd(_mm256_castsi256_ps(_mm256_sub_epi32(x_bits, exponent_bits)));
  const __m512d k = _mm512_cvtepi32_pd(_mm256_srai_epi32(exponent_bits, 23));
  const __m512d y_wide = _mm512_cvtps_pd(_mm256_castsi256_ps(y_bits));
  const __m512d exponent_of_result = exponent_of_power(
      z, _mm512_permutex2var_pd(tables.reciprocals[0], subinterval, tables.reciprocals[1]), k,
      _mm512_permutex2var_pd(tables.log2_of_centres[0], subinterval, tables.log2_of_centres[1]), y_wide);

  const __m512i top =
      _mm512_and_si512(_mm512_srli_epi64(_mm512_castpd_si512(exponent_of_result), 47), _mm512_set1_epi64(0xffff));
  const __mmask8 large = _mm512_cmpgt_epi64_mask(top, _mm512_set1_epi64(kLargeExponentTop));
  const __mmask8 underflows = _mm512_cmp_pd_mask(exponent_of_result, splat(kZeroAtOrBelow), _CMP_LE_OQ);
  const __mmask8 subnormal = _mm512_cmp_pd_mask(exponent_of_result, splat(kSubnormalFrom), _CMP_GE_OQ) &
                             _mm512_cmp_pd_mask(exponent_of_result, _mm512_setzero_pd(), _CMP_LT_OQ);
  const __mmask8 left = large & static_cast<__mmask8>(~(underflows | subnormal));
  const Exp2Reduction reduced = reduce_for_exp2(exponent_of_result);
  const __m512d power = scaled_exp2_polynomial(reduced.r, scale_of(reduced, tables), kExp2Polynomial);
  _mm256_storeu_ps(&result[0].f, _mm512_cvtpd_ps(_mm512_maskz_mov_pd(static_cast<__mmask8>(~underflows), power)));
  return static_cast<uint32_t>(x_outside | y_outside | left);
}

uint32_t exp8(const Scalar* x, Scalar* result, const WideTables& tables) {
  const __m256i x_bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x));
  const __mmask8 outside = _mm256_cmpgt_epi32_mask(
      _mm256_and_si256(_mm256_srli_epi32(x_bits, 20), _mm256_set1_epi32(0x7ff)), _mm256_set1_epi32(kExpLargeTop));
  const Exp2Reduction reduced = reduce_for_exp(_mm512_cvtps_pd(_mm256_castsi256_ps(x_bits)));
  _mm256_storeu_ps(&result[0].f,
                   _mm512_cvtpd_ps(scaled_exp2_polynomial(reduced.r, scale_of(reduced, tables), kExpPolynomial)));
  return static_cast<uint32_t>(outside);
}

uint64_t pow_vector(const Scalar* x, const Scalar* y, Scalar* result, uint64_t wanted) {
  const WideTables wide = wide_tables(tables());
  return each_wanted_eight(wanted, [&](int lane) { return pow8(x + lane, y + lane, result + lane, wide); });
}

uint64_t exp_vector(const Scalar* x, Scalar* result, uint64_t wanted) {
  const WideTables wide = wide_tables(tables());
  return each_wanted_eight(wanted, [&](int lane) { return exp8(x + lane, result + lane, wide); });
}

#pragma GCC pop_options
}  // namespace avx512

#pragma GCC diagnostic pop

uint64_t pow_vector_of(VectorCode code, const Scalar* x, const Scalar* y, Scalar* result, uint64_t wanted) {
  return code == VectorCode::Avx512 ? avx512::pow_vector(x, y, result, wanted) : avx2::pow_vector(x, y, result, wanted);
}
uint64_t exp_vector_of(VectorCode code, const Scalar* x, Scalar* result, uint64_t wanted) {
  return code == VectorCode::Avx512 ? avx512::exp_vector(x, result, wanted) : avx2::exp_vector(x, result, wanted);
}

// A few thousand lanes over the vector code's whole range, each compared
// with libm's bits: every subinterval and table entry, exponents from
// subnormal results to near overflow, shininess-like and fractional y.
bool agrees_with_libm(VectorCode code) {
  uint32_t state = 0x9e3779b9u;
  const auto next = [&state] {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  };
  alignas(64) Scalar x[kBatchLanes], y[kBatchLanes], vector[kBatchLanes];
  for (int round = 0; round < 64; ++round) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      // A third over every positive normal float, the rest in [1/8, 2).
      x[lane].u = round % 3 == 0 ? 0x00800000u + next() % 0x7f000000u : 0x3e000000u + next() % 0x01800000u;
      y[lane].f =
          round % 2 == 0 ? static_cast<float>(next() % 4096) / 16.0f - 128.0f : static_cast<float>(next() % 200) + 0.5f;
    }
    uint64_t outside = pow_vector_of(code, x, y, vector, ~0ull);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if ((outside >> lane & 1) == 0 && std::bit_cast<uint32_t>(std::pow(x[lane].f, y[lane].f)) != vector[lane].u)
        return false;
    }
    for (int lane = 0; lane < kBatchLanes; ++lane)
      x[lane].f = static_cast<float>(static_cast<int32_t>(next())) * 0x1p-25f;
    outside = exp_vector_of(code, x, vector, ~0ull);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if ((outside >> lane & 1) == 0 && std::bit_cast<uint32_t>(std::exp(x[lane].f)) != vector[lane].u) return false;
    }
  }
  return true;
}

// The vector code a batch runs: AVX-512's where the CPU has it, else
// AVX2's, each only where it agreed with libm; none runs for libm alone.
struct Choice {
  bool runs = false;
  VectorCode code = VectorCode::Avx2;
};

const Choice& choice() {
  static const Choice chosen = [] {
    Choice c;
    if (std::strcmp(Executor::kernel_set(), "avx2") != 0) return c;
    if (cpu_runs(VectorCode::Avx512) && agrees_with_libm(VectorCode::Avx512)) return Choice{true, VectorCode::Avx512};
    if (agrees_with_libm(VectorCode::Avx2)) return Choice{true, VectorCode::Avx2};
    return c;
  }();
  return chosen;
}

}  // namespace

bool cpu_runs(VectorCode code) {
  if (code == VectorCode::Avx2) {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }
  return cpu_runs(VectorCode::Avx2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
}

bool vector_code_runs() { return choice().runs; }

const char* vector_code_name() {
  if (!choice().runs) return "none (libm)";
  return choice().code == VectorCode::Avx512 ? "avx512" : "avx2";
}

void pow_batch(const Scalar* x, const Scalar* y, Scalar* result, uint64_t wanted) {
  uint64_t by_libm = wanted;
  const Choice& chosen = choice();
  if (chosen.runs) by_libm &= pow_vector_of(chosen.code, x, y, result, wanted);
  for (; by_libm != 0; by_libm &= by_libm - 1) {
    const int lane = std::countr_zero(by_libm);
    result[lane].f = std::pow(x[lane].f, y[lane].f);
  }
}

void exp_batch(const Scalar* x, Scalar* result, uint64_t wanted) {
  uint64_t by_libm = wanted;
  const Choice& chosen = choice();
  if (chosen.runs) by_libm &= exp_vector_of(chosen.code, x, result, wanted);
  for (; by_libm != 0; by_libm &= by_libm - 1) {
    const int lane = std::countr_zero(by_libm);
    result[lane].f = std::exp(x[lane].f);
  }
}

uint64_t pow_batch_vector_only(VectorCode code, const Scalar* x, const Scalar* y, Scalar* result) {
  return pow_vector_of(code, x, y, result, ~0ull);
}
uint64_t exp_batch_vector_only(VectorCode code, const Scalar* x, Scalar* result) {
  return exp_vector_of(code, x, result, ~0ull);
}

}  // namespace glint::exponential
