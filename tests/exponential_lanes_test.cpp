// The vector pow and exp (interp/exponential_lanes.h) against this machine's
// libm, bit for bit: wherever the vector code computes a lane, and through
// the batch functions that leave the rest to libm.
#include "interp/exponential_lanes.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "interp/float_environment.h"

namespace glint {
namespace {

using exponential::exp_batch;
using exponential::exp_batch_vector_only;
using exponential::pow_batch;
using exponential::pow_batch_vector_only;
using exponential::VectorCode;

bool cpu_runs_avx2_kernels() { return std::strcmp(Executor::kernel_set(), "avx2") == 0; }

// The vector codes this CPU runs, each of which the tests compare.
std::vector<VectorCode> codes_this_cpu_runs() {
  std::vector<VectorCode> codes;
  for (VectorCode code : {VectorCode::Avx2, VectorCode::Avx512}) {
    if (exponential::cpu_runs(code)) codes.push_back(code);
  }
  return codes;
}

// Fills batches from a list of bit patterns and counts the lanes that the
// vector code computed, each compared with libm's bits.
struct Comparison {
  uint64_t computed = 0;
  uint64_t differing = 0;
  uint32_t first_x = 0, first_y = 0, vector_bits = 0, libm_bits = 0;

  void note(uint32_t x, uint32_t y, uint32_t vector, uint32_t libm) {
    if (vector == libm) return;
    if (differing++ == 0) first_x = x, first_y = y, vector_bits = vector, libm_bits = libm;
  }
};

Comparison compare_pow(VectorCode code, const std::vector<uint32_t>& xs, const std::vector<uint32_t>& ys) {
  Comparison comparison;
  alignas(64) Scalar x[kBatchLanes], y[kBatchLanes], vector[kBatchLanes];
  for (size_t start = 0; start < xs.size(); start += kBatchLanes) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      x[lane].u = xs[(start + lane) % xs.size()];
      y[lane].u = ys[(start + lane) % ys.size()];
    }
    const uint64_t outside = pow_batch_vector_only(code, x, y, vector);
    for (int lane = 0; lane < kBatchLanes && start + lane < xs.size(); ++lane) {
      if ((outside >> lane & 1) != 0) continue;
      ++comparison.computed;
      comparison.note(x[lane].u, y[lane].u, vector[lane].u, std::bit_cast<uint32_t>(std::pow(x[lane].f, y[lane].f)));
    }
  }
  return comparison;
}

Comparison compare_exp(VectorCode code, const std::vector<uint32_t>& xs) {
  Comparison comparison;
  alignas(64) Scalar x[kBatchLanes], vector[kBatchLanes];
  for (size_t start = 0; start < xs.size(); start += kBatchLanes) {
    for (int lane = 0; lane < kBatchLanes; ++lane) x[lane].u = xs[(start + lane) % xs.size()];
    const uint64_t outside = exp_batch_vector_only(code, x, vector);
    for (int lane = 0; lane < kBatchLanes && start + lane < xs.size(); ++lane) {
      if ((outside >> lane & 1) != 0) continue;
      ++comparison.computed;
      comparison.note(x[lane].u, 0, vector[lane].u, std::bit_cast<uint32_t>(std::exp(x[lane].f)));
    }
  }
  return comparison;
}

#define EXPECT_SAME_BITS(comparison)                                                                         \
  EXPECT_EQ((comparison).differing, 0u) << std::hex << "first at x 0x" << (comparison).first_x << " y 0x"    \
                                        << (comparison).first_y << ": vector 0x" << (comparison).vector_bits \
                                        << ", libm 0x" << (comparison).libm_bits

// Every float from 1/8 to 2 (a lit surface's dot products) and a stride
// through all positive normal floats, each raised to exponents a shader
// writes: shininess, roughness terms, gamma, negative and fractional ones.
TEST(ExponentialLanes, PowHasLibmsBitsWhereverTheVectorCodeComputes) {
  if (!cpu_runs_avx2_kernels()) GTEST_SKIP() << "this CPU runs the baseline kernels, which call libm";
  ASSERT_TRUE(exponential::vector_code_runs()) << "the vector pow and exp disagreed with this machine's libm";
  for (VectorCode code : codes_this_cpu_runs()) {
    SCOPED_TRACE(code == VectorCode::Avx512 ? "AVX-512" : "AVX2");
    std::vector<uint32_t> near_one;
    for (uint32_t bits = 0x3e000000; bits < 0x40000000; bits += 7) near_one.push_back(bits);
    std::vector<uint32_t> everywhere;
    for (uint32_t bits = 0x00800000; bits < 0x7f800000; bits += 4099) everywhere.push_back(bits);
    std::vector<uint32_t> exponents;
    for (float y : {1.0f, 2.0f,  2.2f,  1.0f / 2.2f, 5.0f, 8.0f,  16.0f, 32.0f,  64.0f,   128.0f,
                    0.5f, 0.25f, -1.0f, -2.0f,       3.7f, -0.3f, 1e-3f, 100.0f, 1000.0f, 1e-30f}) {
      exponents.push_back(std::bit_cast<uint32_t>(y));
    }
    for (uint32_t exponent : exponents) {
      const std::vector<uint32_t> one_y = {exponent};
      const Comparison dots = compare_pow(code, near_one, one_y);
      EXPECT_SAME_BITS(dots);
      // |log2 x| <= 3 here, so below 42 no |y log2 x| reaches the cut-off.
      if (std::fabs(std::bit_cast<float>(exponent)) < 42.0f) {
        EXPECT_EQ(dots.computed, near_one.size()) << std::bit_cast<float>(exponent);
      }
      EXPECT_SAME_BITS(compare_pow(code, everywhere, one_y));
    }
    // A highlight's tiny bases under a high shininess underflow to 0 or a
    // subnormal; the vector code computes those too.
    std::vector<uint32_t> tiny;
    for (uint32_t bits = 0x30000000; bits < 0x3c000000; bits += 101) tiny.push_back(bits);
    for (float shininess : {4.0f, 10.0f, 32.0f, 100.0f}) {
      const Comparison highlight = compare_pow(code, tiny, {std::bit_cast<uint32_t>(shininess)});
      EXPECT_SAME_BITS(highlight);
      EXPECT_GT(highlight.computed, tiny.size() * 99 / 100) << shininess;
    }
    // Both arguments spread wide: exponents near the edge of the range test
    // its cut-off (|y log2 x| < 126).
    std::vector<uint32_t> wide_y;
    for (uint32_t bits = 0x00800000; bits < 0x7f800000; bits += 65521) wide_y.push_back(bits);
    for (uint32_t bits = 0x80800000; bits < 0xff800000; bits += 65521) wide_y.push_back(bits);
    const Comparison wide = compare_pow(code, everywhere, wide_y);
    EXPECT_SAME_BITS(wide);
    EXPECT_GT(wide.computed, 10000u);
  }
}

// exp of a stride through every float, and of one float in 61 in [-1, 1].
TEST(ExponentialLanes, ExpHasLibmsBitsWhereverTheVectorCodeComputes) {
  if (!cpu_runs_avx2_kernels()) GTEST_SKIP() << "this CPU runs the baseline kernels, which call libm";
  for (VectorCode code : codes_this_cpu_runs()) {
    SCOPED_TRACE(code == VectorCode::Avx512 ? "AVX-512" : "AVX2");
    std::vector<uint32_t> all;
    for (uint64_t bits = 0; bits < 0x100000000ull; bits += 257) all.push_back(static_cast<uint32_t>(bits));
    const Comparison spread = compare_exp(code, all);
    EXPECT_SAME_BITS(spread);
    EXPECT_GT(spread.computed, all.size() / 3);
    std::vector<uint32_t> small;
    for (uint32_t bits = 0; bits <= 0x3f800000; bits += 61) {
      small.push_back(bits);
      small.push_back(bits | 0x80000000u);
    }
    const Comparison near_zero = compare_exp(code, small);
    EXPECT_SAME_BITS(near_zero);
    EXPECT_EQ(near_zero.computed, small.size());
  }
}

// The batch functions give libm's bits in every wanted lane, the vector
// code's range or not: zero, infinite, NaN and subnormal arguments, results
// that overflow or underflow.
TEST(ExponentialLanes, BatchesGiveLibmsBitsInEveryWantedLane) {
  const float infinity = INFINITY, nan = NAN;
  const std::vector<float> xs = {0.5f,   1.0f, 2.0f,  0.0f,   -0.0f, infinity, nan,    1e-40f,  3e38f, 1e-38f,
                                 0.999f, 7.0f, 88.0f, -88.0f, 89.0f, -104.0f,  200.0f, -200.0f, 1e-7f, 65504.0f};
  const std::vector<float> ys = {2.0f,   0.0f,   -0.0f,   infinity, -infinity, nan,
                                 1e-40f, 200.0f, -200.0f, 0.5f,     30.0f,     1.0f};
  alignas(64) Scalar x[kBatchLanes], y[kBatchLanes], result[kBatchLanes];
  int compared = 0;
  for (size_t offset = 0; offset < xs.size() * ys.size(); offset += kBatchLanes) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const size_t pair = (offset + lane) % (xs.size() * ys.size());
      x[lane].f = xs[pair % xs.size()];
      y[lane].f = ys[pair / xs.size()];
    }
    const uint64_t wanted = 0xffffffffffffffffull ^ (1ull << 5);
    pow_batch(x, y, result, wanted);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if ((wanted >> lane & 1) == 0) continue;
      EXPECT_EQ(result[lane].u, std::bit_cast<uint32_t>(std::pow(x[lane].f, y[lane].f)))
          << "pow(" << x[lane].f << ", " << y[lane].f << ")";
      ++compared;
    }
    exp_batch(x, result, wanted);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if ((wanted >> lane & 1) == 0) continue;
      EXPECT_EQ(result[lane].u, std::bit_cast<uint32_t>(std::exp(x[lane].f))) << "exp(" << x[lane].f << ")";
    }
  }
  EXPECT_GT(compared, 200);
}

// A shader run flushes denormals (interp/float_environment.h); the vector
// code then still matches libm, which runs in the same mode.
TEST(ExponentialLanes, BatchesMatchLibmWithDenormalsFlushed) {
  const FloatModes flushed(true);
  alignas(64) Scalar x[kBatchLanes], y[kBatchLanes], result[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    x[lane].u = lane % 4 == 0 ? 0x00000100u + lane : 0x3f000000u + 40503u * lane;
    y[lane].u = lane % 3 == 0 ? 0x00000200u + lane : 0x40a00000u + 999u * lane;
  }
  pow_batch(x, y, result, ~0ull);
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_EQ(result[lane].u, std::bit_cast<uint32_t>(std::pow(x[lane].f, y[lane].f))) << lane;
  }
  exp_batch(y, result, ~0ull);
  for (int lane = 0; lane < kBatchLanes; ++lane)
    EXPECT_EQ(result[lane].u, std::bit_cast<uint32_t>(std::exp(y[lane].f))) << lane;
}

}  // namespace
}  // namespace glint
