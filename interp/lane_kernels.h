// The data ops of the IR, each a plain loop over the lanes of a batch. Only
// the executor includes this. Every loop reads its sources and writes its
// destination at the same lane, so dst may alias a source; the compiler
// vectorizes with a runtime overlap check.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "interp/executor.h"
#include "interp/float_kernels.h"

namespace glint::lanes {

// What a data op needs of the executor's state.
struct LaneContext {
  Scalar* registers;
  const uint32_t* active_bits;  // ~0u where a lane is active; read only when !all_active
  bool all_active;
  DerivativeMode derivatives;

  Scalar* lanes(uint32_t reg) const { return registers + static_cast<size_t>(reg) * kBatchLanes; }
};

template <class T>
inline T value_of(const Scalar& scalar) {
  if constexpr (std::is_same_v<T, float>) return scalar.f;
  else if constexpr (std::is_same_v<T, int32_t>) return scalar.i;
  else return scalar.u;
}

template <class T>
inline uint32_t bits_of(T value) {
  return std::bit_cast<uint32_t>(value);
}

// Inactive lanes keep their bits: dst = active ? result : dst, without branches.
inline uint32_t blend(uint32_t result, uint32_t old, uint32_t keep_result) {
  return (result & keep_result) | (old & ~keep_result);
}

// Masked results are computed into a local buffer first: it cannot alias
// the register file, so both loops vectorize without overlap checks. The
// destination is addressed as plain uint32_t because GCC 12 does not
// vectorize a read-modify-write through a union member.
inline void blend_into(const LaneContext& context, Scalar* dst, const uint32_t* result) {
  const uint32_t* keep = context.active_bits;
  uint32_t* out = &dst[0].u;
  for (int lane = 0; lane < kBatchLanes; ++lane) out[lane] = blend(result[lane], out[lane], keep[lane]);
}

template <class A, class F>
inline void map1(const LaneContext& context, const Instruction& instruction, F function) {
  const Scalar* a = context.lanes(instruction.a);
  Scalar* dst = context.lanes(instruction.dst);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) dst[lane].u = bits_of(function(value_of<A>(a[lane])));
  } else {
    alignas(64) uint32_t result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) result[lane] = bits_of(function(value_of<A>(a[lane])));
    blend_into(context, dst, result);
  }
}

template <class A, class B, class F>
inline void map2(const LaneContext& context, const Instruction& instruction, F function) {
  const Scalar* a = context.lanes(instruction.a);
  const Scalar* b = context.lanes(instruction.b);
  Scalar* dst = context.lanes(instruction.dst);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      dst[lane].u = bits_of(function(value_of<A>(a[lane]), value_of<B>(b[lane])));
    }
  } else {
    alignas(64) uint32_t result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      result[lane] = bits_of(function(value_of<A>(a[lane]), value_of<B>(b[lane])));
    }
    blend_into(context, dst, result);
  }
}

template <class A, class B, class C, class F>
inline void map3(const LaneContext& context, const Instruction& instruction, F function) {
  const Scalar* a = context.lanes(instruction.a);
  const Scalar* b = context.lanes(instruction.b);
  const Scalar* c = context.lanes(instruction.c);
  Scalar* dst = context.lanes(instruction.dst);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      dst[lane].u = bits_of(function(value_of<A>(a[lane]), value_of<B>(b[lane]), value_of<C>(c[lane])));
    }
  } else {
    alignas(64) uint32_t result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      result[lane] = bits_of(function(value_of<A>(a[lane]), value_of<B>(b[lane]), value_of<C>(c[lane])));
    }
    blend_into(context, dst, result);
  }
}

// Writes a batch computed into a scratch buffer (for ops whose lanes read
// other lanes or other registers, so dst cannot be written in place).
inline void store_computed(const LaneContext& context, uint32_t dst_reg, const uint32_t* result) {
  Scalar* dst = context.lanes(dst_reg);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) dst[lane].u = result[lane];
  } else {
    blend_into(context, dst, result);
  }
}

// Clamps each lane's element index to [0, count - 1] (GLSL ES 1.00 §4.1.9
// leaves out-of-range indexing undefined; clamping never reads outside the array).
inline uint32_t clamped_element(int32_t index, uint32_t count) {
  int32_t last = static_cast<int32_t>(count) - 1;
  return static_cast<uint32_t>(index < 0 ? 0 : (index > last ? last : index));
}

inline void load_indexed(const LaneContext& context, const Instruction& instruction) {
  const Scalar* index = context.lanes(instruction.b);
  const uint32_t stride = static_cast<uint32_t>(instruction.imm);
  alignas(64) uint32_t result[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    uint32_t reg = instruction.a + clamped_element(index[lane].i, instruction.c) * stride;
    result[lane] = context.registers[static_cast<size_t>(reg) * kBatchLanes + lane].u;
  }
  store_computed(context, instruction.dst, result);
}

inline void store_indexed(const LaneContext& context, const Instruction& instruction) {
  const Scalar* index = context.lanes(instruction.b);
  const Scalar* value = context.lanes(instruction.a);
  const uint32_t stride = static_cast<uint32_t>(instruction.imm);
  // Read every value before writing: `a` may be one of the array's own registers.
  alignas(64) uint32_t values[kBatchLanes];
  alignas(64) uint32_t targets[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    values[lane] = value[lane].u;
    targets[lane] = instruction.dst + clamped_element(index[lane].i, instruction.c) * stride;
  }
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    if (context.all_active || context.active_bits[lane] != 0) {
      context.registers[static_cast<size_t>(targets[lane]) * kBatchLanes + lane].u = values[lane];
    }
  }
}

// Quads are lanes 4k..4k+3 = (x,y) (x+1,y) (x,y+1) (x+1,y+1). All four lanes
// are read whether active or not: masked lanes keep their last values, which
// is what drivers difference too.
inline void derivative(const LaneContext& context, const Instruction& instruction, bool along_x) {
  const Scalar* a = context.lanes(instruction.a);
  const bool fine = context.derivatives == DerivativeMode::Fine;
  alignas(64) uint32_t result[kBatchLanes];
  for (int quad = 0; quad < kBatchLanes; quad += 4) {
    float v0 = a[quad].f, v1 = a[quad + 1].f, v2 = a[quad + 2].f, v3 = a[quad + 3].f;
    if (along_x) {
      float top = v1 - v0;
      float bottom = fine ? v3 - v2 : top;
      result[quad] = result[quad + 1] = bits_of(top);
      result[quad + 2] = result[quad + 3] = bits_of(bottom);
    } else {
      float left = v2 - v0;
      float right = fine ? v3 - v1 : left;
      result[quad] = result[quad + 2] = bits_of(left);
      result[quad + 1] = result[quad + 3] = bits_of(right);
    }
  }
  store_computed(context, instruction.dst, result);
}

template <Op>
inline constexpr bool kNoKernelFor = false;

// One data op over the batch. Control ops never reach here; a data op added
// to ops.def without a kernel below stops the build at the static_assert.
template <Op kOp>
inline void execute_data(const LaneContext& context, const Instruction& instruction) {
  using namespace kernels;
  const auto& in = instruction;
  const auto& cx = context;
  if constexpr (kOp == Op::Move) map1<uint32_t>(cx, in, [](uint32_t a) { return a; });
  else if constexpr (kOp == Op::Select)
    map3<int32_t, uint32_t, uint32_t>(cx, in, [](int32_t a, uint32_t b, uint32_t c) { return a != 0 ? b : c; });
  // Float arithmetic and §8 functions.
  else if constexpr (kOp == Op::FloatNegate) map1<float>(cx, in, [](float a) { return -a; });
  else if constexpr (kOp == Op::FloatAdd) map2<float, float>(cx, in, [](float a, float b) { return a + b; });
  else if constexpr (kOp == Op::FloatSubtract) map2<float, float>(cx, in, [](float a, float b) { return a - b; });
  else if constexpr (kOp == Op::FloatMultiply) map2<float, float>(cx, in, [](float a, float b) { return a * b; });
  else if constexpr (kOp == Op::FloatDivide) map2<float, float>(cx, in, [](float a, float b) { return a / b; });
  else if constexpr (kOp == Op::Radians) map1<float>(cx, in, [](float a) { return radians_float(a); });
  else if constexpr (kOp == Op::Degrees) map1<float>(cx, in, [](float a) { return degrees_float(a); });
  else if constexpr (kOp == Op::Sin) map1<float>(cx, in, [](float a) { return std::sin(a); });
  else if constexpr (kOp == Op::Cos) map1<float>(cx, in, [](float a) { return std::cos(a); });
  else if constexpr (kOp == Op::Tan) map1<float>(cx, in, [](float a) { return std::tan(a); });
  else if constexpr (kOp == Op::Asin) map1<float>(cx, in, [](float a) { return std::asin(a); });
  else if constexpr (kOp == Op::Acos) map1<float>(cx, in, [](float a) { return std::acos(a); });
  else if constexpr (kOp == Op::Atan) map1<float>(cx, in, [](float a) { return std::atan(a); });
  else if constexpr (kOp == Op::Atan2) map2<float, float>(cx, in, [](float y, float x) { return std::atan2(y, x); });
  else if constexpr (kOp == Op::Pow) map2<float, float>(cx, in, [](float a, float b) { return pow_float(a, b); });
  else if constexpr (kOp == Op::Exp) map1<float>(cx, in, [](float a) { return std::exp(a); });
  else if constexpr (kOp == Op::Log) map1<float>(cx, in, [](float a) { return std::log(a); });
  else if constexpr (kOp == Op::Exp2) map1<float>(cx, in, [](float a) { return std::exp2(a); });
  else if constexpr (kOp == Op::Log2) map1<float>(cx, in, [](float a) { return std::log2(a); });
  else if constexpr (kOp == Op::Sqrt) map1<float>(cx, in, [](float a) { return std::sqrt(a); });
  else if constexpr (kOp == Op::InverseSqrt) map1<float>(cx, in, [](float a) { return inverse_sqrt_float(a); });
  else if constexpr (kOp == Op::Abs) map1<float>(cx, in, [](float a) { return std::fabs(a); });
  else if constexpr (kOp == Op::Sign) map1<float>(cx, in, [](float a) { return sign_float(a); });
  else if constexpr (kOp == Op::Floor) map1<float>(cx, in, [](float a) { return floor_float(a); });
  else if constexpr (kOp == Op::Ceil) map1<float>(cx, in, [](float a) { return ceil_float(a); });
  else if constexpr (kOp == Op::Fract) map1<float>(cx, in, [](float a) { return fract_float(a); });
  else if constexpr (kOp == Op::Mod) map2<float, float>(cx, in, [](float a, float b) { return mod_float(a, b); });
  else if constexpr (kOp == Op::Min) map2<float, float>(cx, in, [](float a, float b) { return min_float(a, b); });
  else if constexpr (kOp == Op::Max) map2<float, float>(cx, in, [](float a, float b) { return max_float(a, b); });
  else if constexpr (kOp == Op::Clamp)
    map3<float, float, float>(cx, in, [](float a, float b, float c) { return clamp_float(a, b, c); });
  else if constexpr (kOp == Op::Mix)
    map3<float, float, float>(cx, in, [](float a, float b, float c) { return mix_float(a, b, c); });
  else if constexpr (kOp == Op::Step) map2<float, float>(cx, in, [](float a, float b) { return step_float(a, b); });
  else if constexpr (kOp == Op::Smoothstep)
    map3<float, float, float>(cx, in, [](float a, float b, float c) { return smoothstep_float(a, b, c); });
  // Comparisons give Bool registers: int 0 or 1. NaN compares unordered.
  else if constexpr (kOp == Op::FloatLess) map2<float, float>(cx, in, [](float a, float b) { return int32_t{a < b}; });
  else if constexpr (kOp == Op::FloatLessEqual)
    map2<float, float>(cx, in, [](float a, float b) { return int32_t{a <= b}; });
  else if constexpr (kOp == Op::FloatGreater)
    map2<float, float>(cx, in, [](float a, float b) { return int32_t{a > b}; });
  else if constexpr (kOp == Op::FloatGreaterEqual)
    map2<float, float>(cx, in, [](float a, float b) { return int32_t{a >= b}; });
  else if constexpr (kOp == Op::FloatEqual) map2<float, float>(cx, in, [](float a, float b) { return int32_t{a == b}; });
  else if constexpr (kOp == Op::FloatNotEqual)
    map2<float, float>(cx, in, [](float a, float b) { return int32_t{a != b}; });
  // Integers.
  else if constexpr (kOp == Op::IntNegate) map1<int32_t>(cx, in, [](int32_t a) { return int_negate(a); });
  else if constexpr (kOp == Op::IntAdd) map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int_add(a, b); });
  else if constexpr (kOp == Op::IntSubtract)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int_subtract(a, b); });
  else if constexpr (kOp == Op::IntMultiply)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int_multiply(a, b); });
  else if constexpr (kOp == Op::IntDivide)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int_divide(a, b); });
  else if constexpr (kOp == Op::IntLess) map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{a < b}; });
  else if constexpr (kOp == Op::IntLessEqual)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{a <= b}; });
  else if constexpr (kOp == Op::IntGreater)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{a > b}; });
  else if constexpr (kOp == Op::IntGreaterEqual)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{a >= b}; });
  else if constexpr (kOp == Op::IntEqual) map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{a == b}; });
  else if constexpr (kOp == Op::IntNotEqual)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{a != b}; });
  // Booleans; any nonzero int counts as true so a stray bit cannot leak through.
  else if constexpr (kOp == Op::BoolAnd)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{(a != 0) & (b != 0)}; });
  else if constexpr (kOp == Op::BoolOr)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{(a != 0) | (b != 0)}; });
  else if constexpr (kOp == Op::BoolXor)
    map2<int32_t, int32_t>(cx, in, [](int32_t a, int32_t b) { return int32_t{(a != 0) != (b != 0)}; });
  else if constexpr (kOp == Op::BoolNot) map1<int32_t>(cx, in, [](int32_t a) { return int32_t{a == 0}; });
  // Conversions (GLSL ES 1.00 §5.4.1).
  else if constexpr (kOp == Op::IntToFloat) map1<int32_t>(cx, in, [](int32_t a) { return static_cast<float>(a); });
  else if constexpr (kOp == Op::FloatToInt) map1<float>(cx, in, [](float a) { return float_to_int(a); });
  else if constexpr (kOp == Op::BoolToFloat) map1<int32_t>(cx, in, [](int32_t a) { return a != 0 ? 1.0f : 0.0f; });
  else if constexpr (kOp == Op::FloatToBool) map1<float>(cx, in, [](float a) { return int32_t{a != 0.0f}; });
  else if constexpr (kOp == Op::IntToBool) map1<int32_t>(cx, in, [](int32_t a) { return int32_t{a != 0}; });
  // Indexing and derivatives read across registers or lanes.
  else if constexpr (kOp == Op::LoadIndexed) load_indexed(cx, in);
  else if constexpr (kOp == Op::StoreIndexed) store_indexed(cx, in);
  else if constexpr (kOp == Op::DerivativeX) derivative(cx, in, true);
  else if constexpr (kOp == Op::DerivativeY) derivative(cx, in, false);
  else static_assert(kNoKernelFor<kOp>, "an op in ops.def has no kernel in interp/lane_kernels.h");
}

}  // namespace glint::lanes
