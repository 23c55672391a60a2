// Tests of interp/: hand-built Programs run over a batch of lanes, checked
// lane by lane against plain C++ written the way the shader would read.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/float_environment.h"
#include "interp/float_kernels.h"
#include "interp/op_writes.h"
#include "interp/program.h"
#include "tests/program_builder.h"

namespace glint {
namespace {

using testing_support::ProgramBuilder;

constexpr LaneMask kAllLanes = ~LaneMask{0};

// Lane l of `reg` set to l (as float or int).
void set_lane_index_float(Executor& executor, uint32_t reg) {
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(reg)[lane].f = static_cast<float>(lane);
}
void set_lane_index_int(Executor& executor, uint32_t reg) {
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(reg)[lane].i = lane;
}
void fill_float(Executor& executor, uint32_t reg, float value) {
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(reg)[lane].f = value;
}
void fill_int(Executor& executor, uint32_t reg, int32_t value) {
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(reg)[lane].i = value;
}

ExecutionError run_all(Executor& executor, LaneMask present = kAllLanes) {
  ExecutionOptions options;
  options.step_budget = 1'000'000;
  return executor.run(present, options);
}

TEST(InterpArithmetic, FloatAndIntOpsOnAllLanes) {
  ProgramBuilder builder;
  uint32_t x = builder.float_reg(), n = builder.int_reg();
  uint32_t two = builder.float_constant(2.0f), one = builder.float_constant(1.0f), three = builder.int_constant(3);
  uint32_t doubled = builder.float_reg(), y = builder.float_reg(), m = builder.int_reg(), q = builder.int_reg();
  uint32_t as_float = builder.float_reg(), less = builder.bool_reg(), mixed = builder.float_reg();
  builder.emit(Op::FloatMultiply, doubled, x, two);
  builder.emit(Op::FloatAdd, y, doubled, one);
  builder.emit(Op::IntMultiply, m, n, three);
  builder.emit(Op::IntDivide, q, m, three);
  builder.emit(Op::IntToFloat, as_float, m);
  builder.emit(Op::FloatLess, less, y, as_float);
  builder.emit(Op::Mix, mixed, x, y, one);  // mix(x, y, 1) = y
  Executor executor(builder.program);
  set_lane_index_float(executor, x);
  set_lane_index_int(executor, n);
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_FLOAT_EQ(executor.lanes(y)[lane].f, 2.0f * lane + 1.0f) << lane;
    EXPECT_EQ(executor.lanes(m)[lane].i, 3 * lane) << lane;
    EXPECT_EQ(executor.lanes(q)[lane].i, lane) << lane;
    EXPECT_EQ(executor.lanes(less)[lane].i, (2 * lane + 1 < 3 * lane) ? 1 : 0) << lane;
    EXPECT_FLOAT_EQ(executor.lanes(mixed)[lane].f, 2.0f * lane + 1.0f) << lane;
  }
  EXPECT_EQ(executor.steps(), 7u);
}

TEST(InterpArithmetic, ConstantsReachEveryLaneAndBroadcastPersists) {
  ProgramBuilder builder;
  uint32_t constant = builder.float_constant(1.5f), uniform = builder.float_reg(), sum = builder.float_reg();
  builder.emit(Op::FloatAdd, sum, constant, uniform);
  Executor executor(builder.program);
  executor.broadcast(uniform, Scalar{.f = 10.0f});
  for (int run = 0; run < 2; ++run) {
    ASSERT_FALSE(run_all(executor).failed());
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      EXPECT_EQ(executor.lanes(constant)[lane].f, 1.5f);
      EXPECT_EQ(executor.lanes(sum)[lane].f, 11.5f);
    }
  }
}

TEST(InterpArithmetic, GlslFunctionDefinitions) {
  ProgramBuilder builder;
  uint32_t x = builder.float_reg();
  uint32_t zero = builder.float_constant(0.0f), one = builder.float_constant(1.0f);
  uint32_t half = builder.float_constant(0.5f), three = builder.float_constant(3.0f);
  uint32_t smooth = builder.float_reg(), stepped = builder.float_reg(), modded = builder.float_reg();
  uint32_t fraction = builder.float_reg(), clamped = builder.float_reg(), signed_value = builder.float_reg();
  uint32_t mixed = builder.float_reg(), inverse = builder.float_reg(), floored = builder.float_reg();
  builder.emit(Op::Smoothstep, smooth, zero, three, x);
  builder.emit(Op::Step, stepped, half, x);
  builder.emit(Op::Mod, modded, x, three);
  builder.emit(Op::Fract, fraction, x);
  builder.emit(Op::Clamp, clamped, x, zero, one);
  builder.emit(Op::Sign, signed_value, x);
  builder.emit(Op::Mix, mixed, zero, three, x);
  builder.emit(Op::InverseSqrt, inverse, x);
  builder.emit(Op::Floor, floored, x);
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(x)[lane].f = (lane - 32) * 0.375f;
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    float v = (lane - 32) * 0.375f;
    float t = std::fmin(std::fmax(v / 3.0f, 0.0f), 1.0f);
    EXPECT_FLOAT_EQ(executor.lanes(smooth)[lane].f, t * t * (3.0f - 2.0f * t)) << v;
    EXPECT_EQ(executor.lanes(stepped)[lane].f, v < 0.5f ? 0.0f : 1.0f) << v;
    EXPECT_FLOAT_EQ(executor.lanes(modded)[lane].f, v - 3.0f * std::floor(v / 3.0f)) << v;
    EXPECT_FLOAT_EQ(executor.lanes(fraction)[lane].f, v - std::floor(v)) << v;
    EXPECT_EQ(executor.lanes(clamped)[lane].f, std::fmin(std::fmax(v, 0.0f), 1.0f)) << v;
    EXPECT_EQ(executor.lanes(signed_value)[lane].f, v > 0 ? 1.0f : (v < 0 ? -1.0f : 0.0f)) << v;
    EXPECT_FLOAT_EQ(executor.lanes(mixed)[lane].f, 3.0f * v) << v;
    EXPECT_EQ(executor.lanes(floored)[lane].f, std::floor(v)) << v;
    if (v > 0) {
      EXPECT_FLOAT_EQ(executor.lanes(inverse)[lane].f, 1.0f / std::sqrt(v)) << v;
    }
  }
}

TEST(InterpArithmetic, NaNAndInfinityPropagateWithoutTrapping) {
  ProgramBuilder builder;
  uint32_t minus_one = builder.float_constant(-1.0f), zero = builder.float_constant(0.0f);
  uint32_t two = builder.float_constant(2.0f), minus_two = builder.float_constant(-2.0f);
  uint32_t root = builder.float_reg(), logarithm = builder.float_reg(), power = builder.float_reg();
  uint32_t zero_over_zero = builder.float_reg(), one_over_zero = builder.float_reg(), mod_zero = builder.float_reg();
  uint32_t nan_sum = builder.float_reg(), nan_floor = builder.float_reg(), nan_as_int = builder.int_reg();
  uint32_t infinite_as_int = builder.int_reg(), power_positive = builder.float_reg();
  builder.emit(Op::Sqrt, root, minus_one);
  builder.emit(Op::Log, logarithm, minus_one);
  builder.emit(Op::Pow, power, minus_two, two);
  builder.emit(Op::Pow, power_positive, two, two);
  builder.emit(Op::FloatDivide, zero_over_zero, zero, zero);
  builder.emit(Op::FloatDivide, one_over_zero, two, zero);
  builder.emit(Op::Mod, mod_zero, two, zero);
  builder.emit(Op::FloatAdd, nan_sum, root, two);
  builder.emit(Op::Floor, nan_floor, root);
  builder.emit(Op::FloatToInt, nan_as_int, root);
  builder.emit(Op::FloatToInt, infinite_as_int, one_over_zero);
  Executor executor(builder.program);
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_TRUE(std::isnan(executor.lanes(root)[lane].f));
    EXPECT_TRUE(std::isnan(executor.lanes(logarithm)[lane].f));
    EXPECT_TRUE(std::isnan(executor.lanes(power)[lane].f));
    EXPECT_EQ(executor.lanes(power_positive)[lane].f, 4.0f);
    EXPECT_TRUE(std::isnan(executor.lanes(zero_over_zero)[lane].f));
    EXPECT_TRUE(std::isinf(executor.lanes(one_over_zero)[lane].f));
    EXPECT_TRUE(std::isnan(executor.lanes(mod_zero)[lane].f));
    EXPECT_TRUE(std::isnan(executor.lanes(nan_sum)[lane].f));
    EXPECT_TRUE(std::isnan(executor.lanes(nan_floor)[lane].f));
    // x86's cvttps2dq, which llvmpipe converts with, gives INT32_MIN for NaN and for infinities.
    EXPECT_EQ(executor.lanes(nan_as_int)[lane].i, INT32_MIN);
    EXPECT_EQ(executor.lanes(infinite_as_int)[lane].i, INT32_MIN);
  }
}

// An observer that notes whether the run computes with denormals flushed.
class ModeObserver : public ExecutionObserver {
 public:
  void after_instruction(uint32_t, LaneMask) override {
#if GLINT_HAS_SSE_CONTROL
    flushed = (_mm_getcsr() & 0x8040u) == 0x8040u;
#endif
  }
  bool flushed = false;
};

// llvmpipe computes with denormals flushed, so the float models do too:
// a product with a denormal operand is zero, a move keeps the bits. The
// Fp64 reference keeps IEEE's, and the caller's modes come back after.
TEST(InterpArithmetic, FloatRunsFlushDenormalsAsLlvmpipeDoes) {
  ProgramBuilder builder;
  uint32_t tiny = builder.float_reg(), one = builder.float_constant(1.0f);
  uint32_t product = builder.float_reg(), moved = builder.float_reg();
  builder.emit(Op::FloatMultiply, product, tiny, one);
  builder.emit(Op::Move, moved, tiny);
  Executor executor(builder.program);
  const float denormal = 1e-40f;
  ASSERT_EQ(std::fpclassify(denormal), FP_SUBNORMAL);
  for (FloatModel model : {FloatModel::Fp32, FloatModel::MediumpAsFp16, FloatModel::Fp64}) {
    fill_float(executor, tiny, denormal);
#if GLINT_HAS_SSE_CONTROL
    const uint32_t caller = _mm_getcsr();
#endif
    ModeObserver observer;
    ExecutionOptions options;
    options.float_model = model;
    ASSERT_FALSE(executor.run(kAllLanes, options, &observer).failed());
#if GLINT_HAS_SSE_CONTROL
    EXPECT_EQ(_mm_getcsr() & 0x8040u, caller & 0x8040u) << "the caller's modes come back";
    EXPECT_EQ(observer.flushed, model != FloatModel::Fp64);
    const bool flushes = model != FloatModel::Fp64;
    EXPECT_EQ(executor.lanes(product)[0].f, flushes ? 0.0f : denormal) << static_cast<int>(model);
#endif
    EXPECT_EQ(executor.lanes(moved)[0].u, std::bit_cast<uint32_t>(denormal)) << "a move keeps the bits";
  }
}

TEST(InterpArithmetic, IntegerDivisionNeverTraps) {
  ProgramBuilder builder;
  uint32_t a = builder.int_reg(), b = builder.int_reg(), quotient = builder.int_reg();
  builder.emit(Op::IntDivide, quotient, a, b);
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    executor.lanes(a)[lane].i = lane % 3 == 2 ? INT32_MIN : 7 + lane;
    executor.lanes(b)[lane].i = lane % 3 == 0 ? 0 : (lane % 3 == 2 ? -1 : -2);
  }
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    int32_t expected = lane % 3 == 0 ? 0 : (lane % 3 == 2 ? INT32_MIN : (7 + lane) / -2);
    EXPECT_EQ(executor.lanes(quotient)[lane].i, expected) << lane;
  }
}

TEST(InterpArithmetic, SelectPicksPerLane) {
  ProgramBuilder builder;
  uint32_t n = builder.int_reg(), x = builder.float_reg(), ten = builder.int_constant(10);
  uint32_t minus = builder.float_constant(-1.0f), chosen = builder.float_reg(), below = builder.bool_reg();
  builder.emit(Op::IntLess, below, n, ten);
  builder.emit(Op::Select, chosen, below, x, minus);
  Executor executor(builder.program);
  set_lane_index_int(executor, n);
  set_lane_index_float(executor, x);
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_EQ(executor.lanes(chosen)[lane].f, lane < 10 ? static_cast<float>(lane) : -1.0f) << lane;
  }
}

TEST(InterpKernels, FloorAndCeilMatchLibm) {
  std::vector<float> values = {0.0f, -0.0f, 0.5f, -0.5f, 1.0f, -1.0f, 2.5f, -2.5f, 1e-30f, -1e-30f,
                               8388607.5f, -8388607.5f, 8388608.0f, 1e20f, -1e20f, 123456.789f,
                               std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (int i = -2000; i <= 2000; ++i) values.push_back(i * 0.0137f);
  for (float v : values) {
    EXPECT_EQ(std::signbit(kernels::floor_float(v)), std::signbit(std::floor(v))) << v;
    EXPECT_EQ(kernels::floor_float(v), std::floor(v)) << v;
    EXPECT_EQ(kernels::ceil_float(v), std::ceil(v)) << v;
    EXPECT_EQ(std::signbit(kernels::ceil_float(v)), std::signbit(std::ceil(v))) << v;
  }
  EXPECT_TRUE(std::isnan(kernels::floor_float(std::nanf(""))));
  EXPECT_EQ(kernels::float_to_int(-3.9f), -3);
  EXPECT_EQ(kernels::float_to_int(3e9f), INT32_MIN) << "out of range, as cvttps2dq gives";
  EXPECT_EQ(kernels::float_to_int(-3e9f), INT32_MIN);
  EXPECT_EQ(kernels::float_to_int(2147483520.0f), 2147483520);
  EXPECT_EQ(kernels::float_to_int(2147483648.0f), INT32_MIN);
  EXPECT_EQ(kernels::float_to_int(-2147483648.0f), INT32_MIN);
  EXPECT_EQ(kernels::float_to_int(-2147483520.0f), -2147483520);
}

// if (n < 10) y = 1; else y = 2; then z = y + 100 on every lane.
TEST(InterpControl, DivergentIfElseMasksLanes) {
  ProgramBuilder builder;
  uint32_t n = builder.int_reg(), ten = builder.int_constant(10), condition = builder.bool_reg();
  uint32_t one = builder.float_constant(1.0f), two = builder.float_constant(2.0f);
  uint32_t hundred = builder.float_constant(100.0f), y = builder.float_reg(), z = builder.float_reg();
  builder.emit(Op::IntLess, condition, n, ten);
  builder.if_begin(condition);
  builder.emit(Op::Move, y, one);
  builder.else_branch();
  builder.emit(Op::Move, y, two);
  builder.end_if();
  builder.emit(Op::FloatAdd, z, y, hundred);
  Executor executor(builder.program);
  for (LaneMask present : {kAllLanes, LaneMask{0x00000000ffffffffull}}) {
    set_lane_index_int(executor, n);
    fill_float(executor, y, -5.0f);
    fill_float(executor, z, -5.0f);
    ASSERT_FALSE(run_all(executor, present).failed());
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if (((present >> lane) & 1) == 0) continue;
      EXPECT_EQ(executor.lanes(y)[lane].f, lane < 10 ? 1.0f : 2.0f) << lane;
      EXPECT_EQ(executor.lanes(z)[lane].f, lane < 10 ? 101.0f : 102.0f) << lane;
    }
  }
}

TEST(InterpControl, UniformBranchSkipsTheUntakenSide) {
  ProgramBuilder builder;
  uint32_t condition = builder.bool_reg(), one = builder.float_constant(1.0f), y = builder.float_reg();
  uint32_t two = builder.float_constant(2.0f);
  builder.if_begin(condition);
  builder.emit(Op::Move, y, one);
  builder.else_branch();
  builder.emit(Op::Move, y, two);
  builder.end_if();
  Executor executor(builder.program);
  fill_int(executor, condition, 0);
  ASSERT_FALSE(run_all(executor).failed());
  // if, else, mov, endif: the then-branch's mov is never dispatched.
  EXPECT_EQ(executor.steps(), 4u);
  EXPECT_EQ(executor.lanes(y)[5].f, 2.0f);
  fill_int(executor, condition, 1);
  ASSERT_FALSE(run_all(executor).failed());
  EXPECT_EQ(executor.lanes(y)[5].f, 1.0f);
  EXPECT_EQ(executor.steps(), 4u);  // if, mov, else (no lanes: jump), endif
}

// for (i = 0; i < n; i++) { for (j = 0; j < 4; j++) { if (j == k) continue;
//   if (j == 2 && odd) break; sum += 10; } sum += 1; }  with n = lane % 4, k = lane % 3.
TEST(InterpControl, NestedLoopsWithDivergentBreakAndContinue) {
  ProgramBuilder builder;
  uint32_t n = builder.int_reg(), k = builder.int_reg(), odd = builder.bool_reg();
  uint32_t i = builder.int_reg(), j = builder.int_reg(), sum = builder.int_reg();
  uint32_t zero = builder.int_constant(0), one = builder.int_constant(1), two = builder.int_constant(2);
  uint32_t four = builder.int_constant(4), ten = builder.int_constant(10);
  uint32_t condition = builder.bool_reg(), is_two = builder.bool_reg();
  builder.emit(Op::Move, sum, zero);
  builder.emit(Op::Move, i, zero);
  builder.loop_begin();
  builder.emit(Op::IntLess, condition, i, n);
  builder.emit(Op::BreakIfFalse, kNoRegister, condition);
  builder.emit(Op::Move, j, zero);
  builder.loop_begin();
  builder.emit(Op::IntLess, condition, j, four);
  builder.emit(Op::BreakIfFalse, kNoRegister, condition);
  builder.emit(Op::IntEqual, condition, j, k);
  builder.if_begin(condition);
  builder.emit(Op::Continue);
  builder.end_if();
  builder.emit(Op::IntEqual, is_two, j, two);
  builder.emit(Op::BoolAnd, condition, is_two, odd);
  builder.if_begin(condition);
  builder.emit(Op::Break);
  builder.end_if();
  builder.emit(Op::IntAdd, sum, sum, ten);
  builder.emit(Op::LoopContinue);
  builder.emit(Op::IntAdd, j, j, one);
  builder.loop_end();
  builder.emit(Op::IntAdd, sum, sum, one);
  builder.emit(Op::LoopContinue);
  builder.emit(Op::IntAdd, i, i, one);
  builder.loop_end();
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    executor.lanes(n)[lane].i = lane % 4;
    executor.lanes(k)[lane].i = lane % 3;
    executor.lanes(odd)[lane].i = lane % 2;
  }
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    int expected = 0;
    for (int outer = 0; outer < lane % 4; ++outer) {
      for (int inner = 0; inner < 4; ++inner) {
        if (inner == lane % 3) continue;
        if (inner == 2 && lane % 2 == 1) break;
        expected += 10;
      }
      expected += 1;
    }
    EXPECT_EQ(executor.lanes(sum)[lane].i, expected) << lane;
    EXPECT_EQ(executor.lanes(i)[lane].i, lane % 4) << lane;
  }
}

// for (i = 0; i < 3; i++) { if (always) continue; x += 100; }: when every lane
// continues, the run must resume at the continue point (the i++), not skip it.
TEST(InterpControl, AllLanesContinueResumeAtTheContinuePoint) {
  ProgramBuilder builder;
  uint32_t i = builder.int_reg(), x = builder.int_reg(), always = builder.bool_reg(), condition = builder.bool_reg();
  uint32_t zero = builder.int_constant(0), one = builder.int_constant(1), three = builder.int_constant(3);
  uint32_t hundred = builder.int_constant(100);
  builder.emit(Op::Move, i, zero);
  builder.emit(Op::Move, x, zero);
  builder.loop_begin();
  builder.emit(Op::IntLess, condition, i, three);
  builder.emit(Op::BreakIfFalse, kNoRegister, condition);
  builder.if_begin(always);
  builder.emit(Op::Continue);
  builder.end_if();
  builder.emit(Op::IntAdd, x, x, hundred);
  builder.emit(Op::LoopContinue);
  builder.emit(Op::IntAdd, i, i, one);
  builder.loop_end();
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(always)[lane].i = lane != 7 ? 1 : 0;
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_EQ(executor.lanes(i)[lane].i, 3) << lane;
    EXPECT_EQ(executor.lanes(x)[lane].i, lane != 7 ? 0 : 300) << lane;
  }
  fill_int(executor, always, 1);
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) EXPECT_EQ(executor.lanes(x)[lane].i, 0) << lane;
}

// A loop without a continue point: lanes that continue rejoin at its end.
TEST(InterpControl, ContinueWithoutContinuePointRejoinsAtLoopEnd) {
  ProgramBuilder builder;
  uint32_t i = builder.int_reg(), x = builder.int_reg(), odd = builder.bool_reg(), condition = builder.bool_reg();
  uint32_t zero = builder.int_constant(0), one = builder.int_constant(1), four = builder.int_constant(4);
  builder.emit(Op::Move, i, zero);
  builder.emit(Op::Move, x, zero);
  builder.loop_begin();
  builder.emit(Op::IntLess, condition, i, four);
  builder.emit(Op::BreakIfFalse, kNoRegister, condition);
  builder.emit(Op::IntAdd, i, i, one);
  builder.emit(Op::IntEqual, condition, i, odd);  // odd lanes skip the add when i == 1
  builder.if_begin(condition);
  builder.emit(Op::Continue);
  builder.end_if();
  builder.emit(Op::IntAdd, x, x, one);
  builder.loop_end();
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(odd)[lane].i = lane % 2;
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) EXPECT_EQ(executor.lanes(x)[lane].i, lane % 2 ? 3 : 4) << lane;
}

// for (i = 0; i < 4; i++) { f(); acc += 1000; } with
// f() { if (i == k) { acc += 100; return; } acc += 1; }, k = lane % 5.
TEST(InterpControl, ReturnInsideCallInsideLoop) {
  ProgramBuilder builder;
  builder.program.calls.push_back(InlineCall{"f(", "f", {}, 0});
  uint32_t k = builder.int_reg(), i = builder.int_reg(), acc = builder.int_reg(), condition = builder.bool_reg();
  uint32_t zero = builder.int_constant(0), one = builder.int_constant(1), four = builder.int_constant(4);
  uint32_t hundred = builder.int_constant(100), thousand = builder.int_constant(1000);
  builder.emit(Op::Move, acc, zero);
  builder.emit(Op::Move, i, zero);
  builder.loop_begin();
  builder.emit(Op::IntLess, condition, i, four);
  builder.emit(Op::BreakIfFalse, kNoRegister, condition);
  builder.emit(Op::CallBegin, kNoRegister, kNoRegister, kNoRegister, kNoRegister, 1);
  builder.emit(Op::IntEqual, condition, i, k);
  builder.if_begin(condition);
  builder.emit(Op::IntAdd, acc, acc, hundred);
  builder.emit(Op::Return);
  builder.end_if();
  builder.emit(Op::IntAdd, acc, acc, one);
  builder.emit(Op::CallEnd);
  builder.emit(Op::IntAdd, acc, acc, thousand);
  builder.emit(Op::LoopContinue);
  builder.emit(Op::IntAdd, i, i, one);
  builder.loop_end();
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(k)[lane].i = lane % 5;
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    int expected = 0;
    for (int outer = 0; outer < 4; ++outer) {
      expected += outer == lane % 5 ? 100 : 1;
      expected += 1000;
    }
    EXPECT_EQ(executor.lanes(acc)[lane].i, expected) << lane;
  }
}

// if (odd) return; y = 5;  A return in main ends the lane for good.
TEST(InterpControl, ReturnInMainEndsLanes) {
  ProgramBuilder builder;
  uint32_t odd = builder.bool_reg(), five = builder.float_constant(5.0f), y = builder.float_reg();
  builder.if_begin(odd);
  builder.emit(Op::Return);
  builder.end_if();
  builder.emit(Op::Move, y, five);
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(odd)[lane].i = lane % 2;
  fill_float(executor, y, -1.0f);
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_EQ(executor.lanes(y)[lane].f, lane % 2 ? -1.0f : 5.0f) << lane;
  }
  EXPECT_EQ(executor.discarded(), 0u);
}

// loop { if (x > limit) discard; x += 1; if (x >= 40) break; }  then color = x.
TEST(InterpControl, DiscardTurnsLanesOffForGood) {
  ProgramBuilder builder;
  uint32_t x = builder.float_reg(), limit = builder.float_constant(30.0f), forty = builder.float_constant(40.0f);
  uint32_t one = builder.float_constant(1.0f), condition = builder.bool_reg(), color = builder.float_reg();
  builder.loop_begin();
  builder.emit(Op::FloatGreater, condition, x, limit);
  builder.if_begin(condition);
  builder.emit(Op::Discard);
  builder.end_if();
  builder.emit(Op::FloatAdd, x, x, one);
  builder.emit(Op::FloatGreaterEqual, condition, x, forty);
  builder.if_begin(condition);
  builder.emit(Op::Break);
  builder.end_if();
  builder.emit(Op::LoopContinue);
  builder.loop_end();
  builder.emit(Op::Move, color, x);
  Executor executor(builder.program);
  set_lane_index_float(executor, x);
  fill_float(executor, color, -1.0f);
  ASSERT_FALSE(run_all(executor).failed());
  // Lanes above 30 discard at once; the others climb past 30 before reaching 40.
  EXPECT_EQ(executor.discarded(), kAllLanes);
  for (int lane = 0; lane < kBatchLanes; ++lane) EXPECT_EQ(executor.lanes(color)[lane].f, -1.0f) << lane;

  // With a higher limit only the lanes that start above it discard.
  ProgramBuilder second = builder;
  for (Constant& constant : second.program.constants) {
    if (constant.reg == limit) {
      float high = 50.0f;
      std::memcpy(&constant.bits, &high, sizeof high);
    }
  }
  Executor high_limit(second.program);
  set_lane_index_float(high_limit, x);
  fill_float(high_limit, color, -1.0f);
  ASSERT_FALSE(run_all(high_limit).failed());
  LaneMask above_fifty = 0;
  for (int lane = 51; lane < kBatchLanes; ++lane) above_fifty |= LaneMask{1} << lane;
  EXPECT_EQ(high_limit.discarded(), above_fifty);
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    float expected = lane > 50 ? -1.0f : std::max(40.0f, lane + 1.0f);
    EXPECT_EQ(high_limit.lanes(color)[lane].f, expected) << lane;
  }
}

// An array of 4 vec2 at `base` (stride 2); lanes index it with lane - 1, so
// lane 0 (index -1) and lanes 5.. (index >= 4) are clamped.
TEST(InterpIndex, LoadAndStoreWithPerLaneIndices) {
  ProgramBuilder builder;
  uint32_t base = builder.reg(ScalarKind::Float, 8), index = builder.int_reg(), loaded = builder.float_reg();
  uint32_t value = builder.float_reg(), even = builder.bool_reg();
  builder.emit(Op::LoadIndexed, loaded, base + 1, index, 4, 2);  // .y of element index
  builder.if_begin(even);
  builder.emit(Op::StoreIndexed, base, value, index, 4, 2);      // .x of element index = value
  builder.end_if();
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    for (uint32_t r = 0; r < 8; ++r) executor.lanes(base + r)[lane].f = 100.0f * r + lane;
    executor.lanes(index)[lane].i = lane - 1;
    executor.lanes(value)[lane].f = -7.0f - lane;
    executor.lanes(even)[lane].i = lane % 2 == 0;
  }
  ASSERT_FALSE(run_all(executor).failed());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    int element = std::clamp(lane - 1, 0, 3);
    EXPECT_EQ(executor.lanes(loaded)[lane].f, 100.0f * (2 * element + 1) + lane) << lane;
    for (int e = 0; e < 4; ++e) {
      float expected = (lane % 2 == 0 && e == element) ? -7.0f - lane : 100.0f * (2 * e) + lane;
      EXPECT_EQ(executor.lanes(base + 2 * e)[lane].f, expected) << lane << " element " << e;
      EXPECT_EQ(executor.lanes(base + 2 * e + 1)[lane].f, 100.0f * (2 * e + 1) + lane) << lane;
    }
  }
}

TEST(InterpDerivative, FineAndCoarseOnAQuad) {
  ProgramBuilder builder;
  uint32_t v = builder.float_reg(), dx = builder.float_reg(), dy = builder.float_reg();
  uint32_t first_lane = builder.bool_reg(), masked_dx = builder.float_reg();
  builder.emit(Op::DerivativeX, dx, v);
  builder.emit(Op::DerivativeY, dy, v);
  builder.if_begin(first_lane);
  builder.emit(Op::DerivativeX, masked_dx, v);
  builder.end_if();
  Executor executor(builder.program);
  const float quad[4] = {1.0f, 3.0f, 7.0f, 13.0f};  // (x,y) (x+1,y) (x,y+1) (x+1,y+1)
  for (DerivativeMode mode : {DerivativeMode::Fine, DerivativeMode::Coarse}) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      executor.lanes(v)[lane].f = quad[lane % 4] * (1 + lane / 4);
      executor.lanes(first_lane)[lane].i = lane % 4 == 0;
      executor.lanes(masked_dx)[lane].f = -1.0f;
    }
    ExecutionOptions options;
    options.derivatives = mode;
    ASSERT_FALSE(executor.run(kAllLanes, options).failed());
    const bool fine = mode == DerivativeMode::Fine;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      float scale = static_cast<float>(1 + lane / 4);
      bool bottom_row = lane % 4 >= 2, right_column = lane % 2 == 1;
      float expected_dx = (fine && bottom_row ? 6.0f : 2.0f) * scale;
      float expected_dy = (fine && right_column ? 10.0f : 6.0f) * scale;
      EXPECT_EQ(executor.lanes(dx)[lane].f, expected_dx) << lane;
      EXPECT_EQ(executor.lanes(dy)[lane].f, expected_dy) << lane;
      // Only the quad's first lane is active but it still sees its neighbours.
      EXPECT_EQ(executor.lanes(masked_dx)[lane].f, lane % 4 == 0 ? 2.0f * scale : -1.0f) << lane;
    }
  }
}

TEST(InterpBudget, EndlessLoopStopsAndNamesItsLine) {
  ProgramBuilder builder;
  uint32_t x = builder.float_reg(), one = builder.float_constant(1.0f);
  builder.at_line(3);
  builder.emit(Op::Move, x, one);
  builder.at_line(7);
  builder.loop_begin();
  builder.at_line(8);
  builder.emit(Op::Statement);
  builder.emit(Op::FloatAdd, x, x, one);
  builder.at_line(7);
  builder.loop_end();
  Executor executor(builder.program);
  ExecutionOptions options;
  options.step_budget = 1000;
  ExecutionError error = executor.run(kAllLanes, options);
  ASSERT_TRUE(error.failed());
  EXPECT_NE(error.message.find("1000"), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("line 7"), std::string::npos) << error.message;
  EXPECT_EQ(error.where.line, 7u);
  EXPECT_LE(executor.steps(), 1000u);
  EXPECT_GE(executor.steps(), 990u);
  // A later run with a fresh budget starts clean.
  options.step_budget = 10;
  EXPECT_TRUE(executor.run(kAllLanes, options).failed());
  EXPECT_LE(executor.steps(), 10u);
}

class RecordingObserver : public ExecutionObserver {
 public:
  void after_instruction(uint32_t pc, LaneMask active) override { calls.push_back({pc, active}); }
  std::vector<std::pair<uint32_t, LaneMask>> calls;
};

TEST(InterpObserver, SeesEveryInstructionWithItsMask) {
  ProgramBuilder builder;
  uint32_t condition = builder.bool_reg(), y = builder.float_reg(), one = builder.float_constant(1.0f);
  builder.if_begin(condition);
  builder.emit(Op::Move, y, one);
  builder.end_if();
  Executor executor(builder.program);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(condition)[lane].i = lane < 3;
  RecordingObserver observer;
  ASSERT_FALSE(executor.run(0xff, ExecutionOptions{}, &observer).failed());
  ASSERT_EQ(observer.calls.size(), 3u);
  EXPECT_EQ(observer.calls[0], (std::pair<uint32_t, LaneMask>{0, 0xff}));
  EXPECT_EQ(observer.calls[1], (std::pair<uint32_t, LaneMask>{1, 0x7}));
  EXPECT_EQ(observer.calls[2], (std::pair<uint32_t, LaneMask>{2, 0x7}));
}

TEST(InterpProgram, MalformedProgramsAreRejected) {
  ProgramBuilder unbalanced;
  uint32_t condition = unbalanced.bool_reg();
  unbalanced.emit(Op::IfBegin, kNoRegister, condition);
  EXPECT_THROW(Executor{unbalanced.program}, ProgramError);

  ProgramBuilder out_of_range;
  uint32_t x = out_of_range.float_reg();
  out_of_range.emit(Op::FloatAdd, x, x, 99);
  EXPECT_THROW(Executor{out_of_range.program}, ProgramError);

  ProgramBuilder writes_constant;
  uint32_t constant = writes_constant.float_constant(1.0f);
  writes_constant.emit(Op::FloatAdd, constant, constant, constant);
  EXPECT_THROW(Executor{writes_constant.program}, ProgramError);

  ProgramBuilder stray_break;
  stray_break.emit(Op::Break);
  EXPECT_THROW(Executor{stray_break.program}, ProgramError);

  ProgramBuilder array_past_end;
  uint32_t base = array_past_end.reg(ScalarKind::Float, 3), index = array_past_end.int_reg();
  array_past_end.emit(Op::LoadIndexed, base, base, index, 4, 1);  // 4 elements need r0..r3: r3 is the index
  EXPECT_NO_THROW(Executor{array_past_end.program});
  array_past_end.program.code[0].c = 5;
  EXPECT_THROW(Executor{array_past_end.program}, ProgramError);
}

TEST(InterpProgram, WritesPastTheEndOrIntoConstantsAreRejected) {
  ProgramBuilder texture;
  uint32_t sampler = texture.int_reg(), coordinates = texture.reg(ScalarKind::Float, 2), lod = texture.float_reg();
  uint32_t color = texture.reg(ScalarKind::Float, 3);  // one register short of RGBA
  texture.emit(Op::Texture2D, color, sampler, coordinates, lod);
  EXPECT_THROW(Executor{texture.program}, ProgramError) << "RGBA would end past the last register";
  texture.reg(ScalarKind::Float);
  EXPECT_NO_THROW(Executor{texture.program});
  texture.program.constants.push_back({color + 3, 0});
  EXPECT_THROW(Executor{texture.program}, ProgramError) << "alpha is a constant register";

  ProgramBuilder store;
  uint32_t base = store.reg(ScalarKind::Float, 6), index = store.int_reg(), value = store.float_reg();
  store.emit(Op::StoreIndexed, base + 1, value, index, 3, 2);  // .y of three vec2
  EXPECT_NO_THROW(Executor{store.program});
  store.program.constants.push_back({base + 5, 0});
  EXPECT_THROW(Executor{store.program}, ProgramError) << "the last element's .y is a constant";
  store.program.constants.back().reg = base + 4;
  EXPECT_NO_THROW(Executor{store.program}) << "an .x the store never writes may be a constant";
}

// ops.def's `writes` column, enumerated by interp/op_writes.h for every caller.
TEST(InterpProgram, WrittenRegistersFollowTheWritesColumn) {
  Instruction instruction;
  instruction.dst = 7;
  instruction.op = Op::IfBegin;
  EXPECT_EQ(registers_written(instruction).count, 0u);
  instruction.op = Op::FloatAdd;
  WrittenRegisters written = registers_written(instruction);
  EXPECT_EQ(written.first, 7u);
  EXPECT_EQ(written.count, 1u);
  EXPECT_FALSE(written.one_per_lane);
  instruction.op = Op::TextureCube;
  written = registers_written(instruction, 99);
  EXPECT_EQ(written.first, 7u);
  EXPECT_EQ(written.count, 4u) << "RGBA, whatever the index";
  EXPECT_EQ(written.last(), 10u);

  // Three vec2, their .y: registers 7, 9 and 11.
  instruction.op = Op::StoreIndexed;
  instruction.c = 3;
  instruction.imm = 2;
  written = registers_written(instruction);
  EXPECT_TRUE(written.one_per_lane);
  std::vector<uint32_t> candidates;
  written.for_each([&](uint32_t reg) { candidates.push_back(reg); });
  EXPECT_EQ(candidates, (std::vector<uint32_t>{7, 9, 11}));
  const std::pair<int32_t, uint32_t> exact[] = {{0, 7}, {1, 9}, {2, 11}, {-4, 7}, {3, 11}, {INT_MAX, 11}};
  for (const auto& [index, reg] : exact) {
    written = registers_written(instruction, index);
    EXPECT_EQ(written.count, 1u) << index;
    EXPECT_EQ(written.first, reg) << index;
  }
  for (int i = 0; i < static_cast<int>(Op::Count); ++i) {
    const Op op = static_cast<Op>(i);
    EXPECT_EQ(op_writes(op) == OpWrites::None, op_group(op) == OpGroup::Control) << op_mnemonic(op);
  }
}

TEST(InterpProgram, EveryOpHasAMnemonicAndSourceCount) {
  std::set<std::string> seen;
  for (int i = 0; i < static_cast<int>(Op::Count); ++i) {
    Op op = static_cast<Op>(i);
    std::string mnemonic = op_mnemonic(op);
    EXPECT_FALSE(mnemonic.empty()) << i;
    EXPECT_TRUE(seen.insert(mnemonic).second) << "duplicate mnemonic " << mnemonic;
    EXPECT_GE(op_source_count(op), 0);
    EXPECT_LE(op_source_count(op), 4);
  }
  EXPECT_STREQ(op_mnemonic(Op::FloatAdd), "fadd");
  EXPECT_EQ(op_source_count(Op::Select), 3);
  EXPECT_EQ(op_group(Op::DerivativeX), OpGroup::Derivative);
  EXPECT_STREQ(stage_name(Stage::Fragment), "fragment");
}

Type make_type(Type::Base base, uint8_t vector_size, uint8_t matrix_columns = 0) {
  Type type;
  type.base = base;
  type.vector_size = vector_size;
  type.matrix_columns = matrix_columns;
  return type;
}

TEST(InterpProgram, TypeLayoutAndNames) {
  Type vec3 = make_type(Type::Base::Float, 3);
  EXPECT_EQ(vec3.register_count(), 3u);
  EXPECT_EQ(vec3.glsl_name(), "vec3");
  Type mat4 = make_type(Type::Base::Float, 4, 4);
  EXPECT_EQ(mat4.register_count(), 16u);
  EXPECT_EQ(mat4.glsl_name(), "mat4");
  Type light;
  light.base = Type::Base::Struct;
  light.struct_name = "Light";
  light.fields = {{"position", vec3}, {"intensity", make_type(Type::Base::Float, 1)}};
  light.array_size = 2;
  EXPECT_EQ(light.element_register_count(), 4u);
  EXPECT_EQ(light.register_count(), 8u);
  EXPECT_EQ(light.glsl_name(), "Light[2]");
  EXPECT_EQ(make_type(Type::Base::Bool, 2).glsl_name(), "bvec2");
  EXPECT_EQ(make_type(Type::Base::Int, 1).glsl_name(), "int");

  Program program;
  Variable time;
  time.name = "time";
  time.type = make_type(Type::Base::Float, 1);
  program.uniforms.push_back(time);
  ASSERT_NE(program.find_uniform("time"), nullptr);
  EXPECT_EQ(program.find_uniform("time")->name, "time");
  EXPECT_EQ(program.find_uniform("missing"), nullptr);
  EXPECT_EQ(program.find_varying("time"), nullptr);
}

TEST(InterpDisassembler, ListsMnemonicsRegistersAndLines) {
  ProgramBuilder builder;
  uint32_t x = builder.float_reg(), condition = builder.bool_reg(), two = builder.float_constant(2.0f);
  builder.at_line(12);
  builder.emit(Op::FloatMultiply, x, x, two);
  builder.if_begin(condition);
  builder.emit(Op::Discard);
  builder.end_if();
  std::string listing = disassemble(builder.program);
  EXPECT_NE(listing.find("fmul"), std::string::npos) << listing;
  EXPECT_NE(listing.find("r0, r0, r2"), std::string::npos) << listing;
  EXPECT_NE(listing.find("discard"), std::string::npos) << listing;
  EXPECT_NE(listing.find("endif"), std::string::npos) << listing;
  EXPECT_NE(listing.find("test.frag:12"), std::string::npos) << listing;
  EXPECT_NE(listing.find("r2 = 2"), std::string::npos) << listing;
  // One line per instruction, plus the header and one per constant.
  size_t lines = static_cast<size_t>(std::count(listing.begin(), listing.end(), '\n'));
  EXPECT_EQ(lines, builder.program.code.size() + 2);
}

}  // namespace
}  // namespace glint
