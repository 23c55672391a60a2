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
#include "interp/exponential_lanes.h"
#include "interp/float_kernels.h"
#include "interp/float_ops.h"
#include "interp/op_writes.h"

namespace glint::lanes {

// What a data op needs of the executor's state. `Storage` is Scalar for the
// 32-bit register file or WideScalar for the Fp64 one; `Bits` is its raw
// unsigned view, which moves and indexed loads copy whatever the kind.
template <class Storage>
struct LaneContext {
  using Bits = std::conditional_t<std::is_same_v<Storage, Scalar>, uint32_t, uint64_t>;
  using Real = std::conditional_t<std::is_same_v<Storage, Scalar>, float, double>;

  Storage* registers;
  const uint32_t* active_bits;  // ~0u where a lane is active; read only when !all_active
  bool all_active;
  DerivativeMode derivatives;

  Storage* lanes(uint32_t reg) const { return registers + static_cast<size_t>(reg) * kBatchLanes; }
  bool active(int lane) const { return all_active || active_bits[lane] != 0; }
};

// A lane's value read as T (float or double for floats, int32_t for ints
// and bools, the unsigned Bits for raw copies).
template <class T>
inline T value_of(const Scalar& scalar) {
  if constexpr (std::is_same_v<T, float>) return scalar.f;
  else if constexpr (std::is_same_v<T, int32_t>) return scalar.i;
  else return scalar.u;
}

template <class T>
inline T value_of(const WideScalar& scalar) {
  if constexpr (std::is_same_v<T, double>) return scalar.f;
  else if constexpr (std::is_same_v<T, int32_t>) return static_cast<int32_t>(scalar.i);
  else return scalar.u;
}

// The raw bits a result is stored as; ints are sign-extended in a wide
// register so that reading them back as int64 gives the same number.
template <class Bits, class T>
inline Bits bits_of(T value) {
  if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>) return std::bit_cast<Bits>(value);
  else if constexpr (std::is_same_v<T, int32_t>) return static_cast<Bits>(static_cast<int64_t>(value));
  else return static_cast<Bits>(value);
}

// Inactive lanes keep their bits: dst = active ? result : dst, without branches.
template <class Bits>
inline Bits blend(Bits result, Bits old, uint32_t keep_result) {
  if constexpr (sizeof(Bits) == 4) {
    return (result & keep_result) | (old & ~keep_result);
  } else {
    const Bits keep = static_cast<Bits>(static_cast<int64_t>(static_cast<int32_t>(keep_result)));
    return (result & keep) | (old & ~keep);
  }
}

// Masked results are computed into a local buffer first: it cannot alias
// the register file, so both loops vectorize without overlap checks. The
// destination is addressed as plain unsigned because GCC 12 does not
// vectorize a read-modify-write through a union member.
template <class Storage, class Bits>
inline void blend_into(const LaneContext<Storage>& context, Storage* dst, const Bits* result) {
  const uint32_t* keep = context.active_bits;
  Bits* out = &dst[0].u;
  for (int lane = 0; lane < kBatchLanes; ++lane) out[lane] = blend(result[lane], out[lane], keep[lane]);
}

template <class A, class Storage, class F>
inline void map1(const LaneContext<Storage>& context, const Instruction& instruction, F function) {
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* a = context.lanes(instruction.a);
  Storage* dst = context.lanes(instruction.dst);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) dst[lane].u = bits_of<Bits>(function(value_of<A>(a[lane])));
  } else {
    alignas(64) Bits result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) result[lane] = bits_of<Bits>(function(value_of<A>(a[lane])));
    blend_into(context, dst, result);
  }
}

template <class A, class B, class Storage, class F>
inline void map2(const LaneContext<Storage>& context, const Instruction& instruction, F function) {
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* a = context.lanes(instruction.a);
  const Storage* b = context.lanes(instruction.b);
  Storage* dst = context.lanes(instruction.dst);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      dst[lane].u = bits_of<Bits>(function(value_of<A>(a[lane]), value_of<B>(b[lane])));
    }
  } else {
    alignas(64) Bits result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      result[lane] = bits_of<Bits>(function(value_of<A>(a[lane]), value_of<B>(b[lane])));
    }
    blend_into(context, dst, result);
  }
}

template <class A, class B, class C, class Storage, class F>
inline void map3(const LaneContext<Storage>& context, const Instruction& instruction, F function) {
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* a = context.lanes(instruction.a);
  const Storage* b = context.lanes(instruction.b);
  const Storage* c = context.lanes(instruction.c);
  Storage* dst = context.lanes(instruction.dst);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      dst[lane].u = bits_of<Bits>(function(value_of<A>(a[lane]), value_of<B>(b[lane]), value_of<C>(c[lane])));
    }
  } else {
    alignas(64) Bits result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      result[lane] = bits_of<Bits>(function(value_of<A>(a[lane]), value_of<B>(b[lane]), value_of<C>(c[lane])));
    }
    blend_into(context, dst, result);
  }
}

// Writes a batch computed into a scratch buffer (for ops whose lanes read
// other lanes or other registers, so dst cannot be written in place).
template <class Storage, class Bits>
[[gnu::always_inline]] inline void store_computed(const LaneContext<Storage>& context, uint32_t dst_reg,
                                                  const Bits* result) {
  Storage* dst = context.lanes(dst_reg);
  if (context.all_active) {
    for (int lane = 0; lane < kBatchLanes; ++lane) dst[lane].u = result[lane];
  } else {
    blend_into(context, dst, result);
  }
}

template <class Storage>
inline void load_indexed(const LaneContext<Storage>& context, const Instruction& instruction) {
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* index = context.lanes(instruction.b);
  const uint32_t stride = static_cast<uint32_t>(instruction.imm);
  alignas(64) Bits result[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    uint32_t reg = instruction.a + clamped_element(value_of<int32_t>(index[lane]), instruction.c) * stride;
    result[lane] = context.registers[static_cast<size_t>(reg) * kBatchLanes + lane].u;
  }
  store_computed(context, instruction.dst, result);
}

template <class Storage>
inline void store_indexed(const LaneContext<Storage>& context, const Instruction& instruction) {
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* index = context.lanes(instruction.b);
  const Storage* value = context.lanes(instruction.a);
  const uint32_t stride = static_cast<uint32_t>(instruction.imm);
  // Read every value before writing: `a` may be one of the array's own registers.
  alignas(64) Bits values[kBatchLanes];
  alignas(64) uint32_t targets[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    values[lane] = value[lane].u;
    targets[lane] = instruction.dst + clamped_element(value_of<int32_t>(index[lane]), instruction.c) * stride;
  }
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    if (context.active(lane)) {
      context.registers[static_cast<size_t>(targets[lane]) * kBatchLanes + lane].u = values[lane];
    }
  }
}

// Quads are lanes 4k..4k+3 = (x,y) (x+1,y) (x,y+1) (x+1,y+1). All four lanes
// are read whether active or not: masked lanes keep their last values, which
// is what drivers difference too.
template <class Storage>
inline void derivative(const LaneContext<Storage>& context, const Instruction& instruction, bool along_x) {
  using Bits = typename LaneContext<Storage>::Bits;
  using Real = typename LaneContext<Storage>::Real;
  const Storage* a = context.lanes(instruction.a);
  const bool fine = context.derivatives == DerivativeMode::Fine;
  alignas(64) Bits result[kBatchLanes];
  for (int quad = 0; quad < kBatchLanes; quad += 4) {
    Real v0 = value_of<Real>(a[quad]), v1 = value_of<Real>(a[quad + 1]);
    Real v2 = value_of<Real>(a[quad + 2]), v3 = value_of<Real>(a[quad + 3]);
    if (along_x) {
      Real top = v1 - v0;
      Real bottom = fine ? v3 - v2 : top;
      result[quad] = result[quad + 1] = bits_of<Bits>(top);
      result[quad + 2] = result[quad + 3] = bits_of<Bits>(bottom);
    } else {
      Real left = v2 - v0;
      Real right = fine ? v3 - v1 : left;
      result[quad] = result[quad + 2] = bits_of<Bits>(left);
      result[quad + 1] = result[quad + 3] = bits_of<Bits>(right);
    }
  }
  store_computed(context, instruction.dst, result);
}

// Rounds the active lanes of a float register to binary16, for the
// MediumpAsFp16 model after a mediump or lowp op wrote it.
inline void round_register_to_half(const LaneContext<Scalar>& context, uint32_t reg) {
  const Scalar* values = context.lanes(reg);
  alignas(64) uint32_t result[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) result[lane] = std::bit_cast<uint32_t>(kernels::round_to_half(values[lane].f));
  store_computed(context, reg, result);
}

// pow over the batch: powf lane by lane, then pow_special_cases in a pass
// that vectorizes; the composition is pow_real, the op's one definition.
// powf is called only where its value is kept: pow_special_cases gives
// x <= 0 and NaN x their value itself, and an inactive lane is not stored.
// (Half the lanes of a Phong highlight's pow(max(dot(V, R), 0.0), n) are 0.)
// A float run takes powf's bits eight lanes at a time where
// interp/exponential_lanes.h can.
template <class Storage>
inline void pow_lanes(const LaneContext<Storage>& context, const Instruction& instruction) {
  using Real = typename LaneContext<Storage>::Real;
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* x = context.lanes(instruction.a);
  const Storage* y = context.lanes(instruction.b);
  alignas(64) Storage power[kBatchLanes];
  if constexpr (std::is_same_v<Storage, Scalar>) {
    uint64_t kept = 0;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      kept |= static_cast<uint64_t>(x[lane].f > 0.0f && context.active(lane)) << lane;
    }
    exponential::pow_batch(x, y, power, kept);
  } else {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const Real base = value_of<Real>(x[lane]);
      const bool kept = base > Real(0) && context.active(lane);
      power[lane].f = kept ? std::pow(base, value_of<Real>(y[lane])) : Real(0);
    }
  }
  alignas(64) Bits result[kBatchLanes];
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    const Real special = kernels::pow_special_cases(value_of<Real>(x[lane]), value_of<Real>(y[lane]), power[lane].f);
    result[lane] = bits_of<Bits>(special);
  }
  store_computed(context, instruction.dst, result);
}

// exp over a float run's batch: float_op<Op::Exp>, expf of the lane's
// value with denormals flushed, eight lanes at a time where
// interp/exponential_lanes.h can; an inactive lane is not stored.
inline void exp_lanes(const LaneContext<Scalar>& context, const Instruction& instruction) {
  const Scalar* a = context.lanes(instruction.a);
  alignas(64) Scalar flushed[kBatchLanes];
  uint64_t wanted = 0;
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    flushed[lane].f = kernels::denormal_as_zero(a[lane].f);
    wanted |= static_cast<uint64_t>(context.active(lane)) << lane;
  }
  alignas(64) Scalar result[kBatchLanes];
  exponential::exp_batch(flushed, result, wanted);
  store_computed(context, instruction.dst, &result[0].u);
}

// dot() of one lane over kComponents consecutive registers from a and from
// b: each product, then the sums left to right, as the lowering writes it,
// so the result has the bits of the fmul and fadd ops it stands for.
template <int kComponents, class Real, class Storage>
[[gnu::always_inline]] inline Real lane_dot(const Storage* a, const Storage* b, int lane) {
  Real sum = value_of<Real>(a[lane]) * value_of<Real>(b[lane]);
  for (int k = 1; k < kComponents; ++k) {
    sum = sum + value_of<Real>(a[k * kBatchLanes + lane]) * value_of<Real>(b[k * kBatchLanes + lane]);
  }
  return sum;
}

// A fused op (interp/dot_fusion.h) over vectors of kComponents registers.
// Dot: dst = dot(a, b). Normalize: dst + k = a + k times the op's own
// inversesqrt of dot(a, a), each product as the lowering writes it.
template <Op kOp, int kComponents, class Storage>
[[gnu::always_inline]] inline void fused_lanes(const LaneContext<Storage>& context, const Instruction& instruction) {
  using Real = typename LaneContext<Storage>::Real;
  using Bits = typename LaneContext<Storage>::Bits;
  const Storage* a = context.lanes(instruction.a);
  if constexpr (kOp == Op::Dot) {
    const Storage* b = context.lanes(instruction.b);
    alignas(64) Bits result[kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) result[lane] = bits_of<Bits>(lane_dot<kComponents, Real>(a, b, lane));
    store_computed(context, instruction.dst, result);
  } else {
    static_assert(kOp == Op::Normalize, "a fused op in ops.def has no kernel in interp/lane_kernels.h");
    alignas(64) Bits result[kComponents][kBatchLanes];
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const Real scale = kernels::float_op<Op::InverseSqrt>(lane_dot<kComponents, Real>(a, a, lane), Real(0), Real(0));
      for (int k = 0; k < kComponents; ++k) {
        result[k][lane] = bits_of<Bits>(value_of<Real>(a[k * kBatchLanes + lane]) * scale);
      }
    }
    for (int k = 0; k < kComponents; ++k) store_computed(context, instruction.dst + static_cast<uint32_t>(k), result[k]);
  }
}

// A fused op's component count is its imm, which check_code keeps to 2..4.
// Without always_inline, flatten leaves this switch a call out of the AVX2
// loop, into its baseline copy.
template <Op kOp, class Storage>
[[gnu::always_inline]] inline void fused_op(const LaneContext<Storage>& context, const Instruction& instruction) {
  switch (instruction.imm) {
    case 2: fused_lanes<kOp, 2>(context, instruction); break;
    case 3: fused_lanes<kOp, 3>(context, instruction); break;
    default: fused_lanes<kOp, 4>(context, instruction); break;
  }
}

// A Float op over the batch: its one scalar definition mapped over the lanes.
// One that calls libm is called for the active lanes only when some are
// not, as blend_into keeps the others (Cook-Torrance's exp() in its if).
template <Op kOp, class Storage>
inline void map_float_op(const LaneContext<Storage>& context, const Instruction& instruction) {
  using R = typename LaneContext<Storage>::Real;
  using Bits = typename LaneContext<Storage>::Bits;
  constexpr int kSources = op_source_count(kOp);
  static_assert(kSources >= 1 && kSources <= 3, "a float op reads one to three registers");
  if constexpr (kernels::float_op_calls_libm(kOp)) {
    static_assert(kSources == 1, "a float op that calls libm reads one register");
    if (!context.all_active) {
      const Storage* a = context.lanes(instruction.a);
      alignas(64) Bits result[kBatchLanes];
      for (int lane = 0; lane < kBatchLanes; ++lane) {
        const R value = value_of<R>(a[lane]);
        result[lane] = context.active(lane) ? bits_of<Bits>(kernels::float_op<kOp>(value, R(0), R(0))) : Bits(0);
      }
      blend_into(context, context.lanes(instruction.dst), result);
      return;
    }
  }
  if constexpr (kSources == 1) {
    map1<R>(context, instruction, [](R a) { return kernels::float_op<kOp>(a, R(0), R(0)); });
  } else if constexpr (kSources == 2) {
    map2<R, R>(context, instruction, [](R a, R b) { return kernels::float_op<kOp>(a, b, R(0)); });
  } else {
    map3<R, R, R>(context, instruction, [](R a, R b, R c) { return kernels::float_op<kOp>(a, b, c); });
  }
}

template <Op>
inline constexpr bool kNoKernelFor = false;

// One data op over the batch. Control ops never reach here; a data op added
// to ops.def without a kernel below stops the build at the static_assert.
template <Op kOp, class Storage>
[[gnu::always_inline]] inline void execute_data(const LaneContext<Storage>& context, const Instruction& instruction) {
  using namespace kernels;
  using Real = typename LaneContext<Storage>::Real;
  using Bits = typename LaneContext<Storage>::Bits;
  using R = Real;
  using I = int32_t;
  const auto& in = instruction;
  const auto& cx = context;
  if constexpr (kOp == Op::Move) map1<Bits>(cx, in, [](Bits a) { return a; });
  else if constexpr (kOp == Op::Select) map3<I, Bits, Bits>(cx, in, [](I a, Bits b, Bits c) { return a != 0 ? b : c; });
  // Float arithmetic, §8 functions and comparisons: one definition, interp/float_ops.h.
  else if constexpr (kOp == Op::Pow) pow_lanes(cx, in);
  else if constexpr (kOp == Op::Exp && std::is_same_v<Storage, Scalar>) exp_lanes(cx, in);
  else if constexpr (op_group(kOp) == OpGroup::Float) map_float_op<kOp>(cx, in);
  // Integers.
  else if constexpr (kOp == Op::IntNegate) map1<I>(cx, in, [](I a) { return int_negate(a); });
  else if constexpr (kOp == Op::IntAdd) map2<I, I>(cx, in, [](I a, I b) { return int_add(a, b); });
  else if constexpr (kOp == Op::IntSubtract) map2<I, I>(cx, in, [](I a, I b) { return int_subtract(a, b); });
  else if constexpr (kOp == Op::IntMultiply) map2<I, I>(cx, in, [](I a, I b) { return int_multiply(a, b); });
  else if constexpr (kOp == Op::IntDivide) map2<I, I>(cx, in, [](I a, I b) { return int_divide(a, b); });
  else if constexpr (kOp == Op::IntLess) map2<I, I>(cx, in, [](I a, I b) { return I{a < b}; });
  else if constexpr (kOp == Op::IntLessEqual) map2<I, I>(cx, in, [](I a, I b) { return I{a <= b}; });
  else if constexpr (kOp == Op::IntGreater) map2<I, I>(cx, in, [](I a, I b) { return I{a > b}; });
  else if constexpr (kOp == Op::IntGreaterEqual) map2<I, I>(cx, in, [](I a, I b) { return I{a >= b}; });
  else if constexpr (kOp == Op::IntEqual) map2<I, I>(cx, in, [](I a, I b) { return I{a == b}; });
  else if constexpr (kOp == Op::IntNotEqual) map2<I, I>(cx, in, [](I a, I b) { return I{a != b}; });
  // Booleans; any nonzero int counts as true so a stray bit cannot leak through.
  else if constexpr (kOp == Op::BoolAnd) map2<I, I>(cx, in, [](I a, I b) { return I{(a != 0) & (b != 0)}; });
  else if constexpr (kOp == Op::BoolOr) map2<I, I>(cx, in, [](I a, I b) { return I{(a != 0) | (b != 0)}; });
  else if constexpr (kOp == Op::BoolXor) map2<I, I>(cx, in, [](I a, I b) { return I{(a != 0) != (b != 0)}; });
  else if constexpr (kOp == Op::BoolNot) map1<I>(cx, in, [](I a) { return I{a == 0}; });
  // Conversions (GLSL ES 1.00 §5.4.1).
  else if constexpr (kOp == Op::IntToFloat) map1<I>(cx, in, [](I a) { return static_cast<R>(a); });
  else if constexpr (kOp == Op::FloatToInt) map1<R>(cx, in, [](R a) { return real_to_int(a); });
  else if constexpr (kOp == Op::BoolToFloat) map1<I>(cx, in, [](I a) { return a != 0 ? R(1) : R(0); });
  else if constexpr (kOp == Op::FloatToBool) map1<R>(cx, in, [](R a) { return I{a != R(0)}; });
  else if constexpr (kOp == Op::IntToBool) map1<I>(cx, in, [](I a) { return I{a != 0}; });
  // Indexing and derivatives read across registers or lanes.
  else if constexpr (kOp == Op::LoadIndexed) load_indexed(cx, in);
  else if constexpr (kOp == Op::StoreIndexed) store_indexed(cx, in);
  else if constexpr (kOp == Op::DerivativeX) derivative(cx, in, true);
  else if constexpr (kOp == Op::DerivativeY) derivative(cx, in, false);
  // Fused ops (interp/dot_fusion.h). A product and its sum are two roundings, as the fmul and fadd were.
  else if constexpr (kOp == Op::MultiplyAdd) map3<R, R, R>(cx, in, [](R a, R b, R c) { return a * b + c; });
  else if constexpr (kOp == Op::MultiplySubtract) map3<R, R, R>(cx, in, [](R a, R b, R c) { return a * b - c; });
  else if constexpr (kOp == Op::SubtractProduct) map3<R, R, R>(cx, in, [](R a, R b, R c) { return c - a * b; });
  else if constexpr (op_group(kOp) == OpGroup::Fused) fused_op<kOp>(cx, in);
  else static_assert(kNoKernelFor<kOp>, "an op in ops.def has no kernel in interp/lane_kernels.h");
}

}  // namespace glint::lanes
