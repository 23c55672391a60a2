// One definition of each Float op of ops.def, for every real type a float
// model computes in: the executor maps float_op<kOp, float> (Fp32,
// MediumpAsFp16) or float_op<kOp, double> (Fp64) over a batch, and the
// dynamic checks' fp64 shadow calls the double one lane by lane, so the
// shadow and the Fp64 model cannot disagree.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "interp/float_kernels.h"
#include "interp/program.h"

namespace glint::kernels {

template <Op>
inline constexpr bool kNoFloatKernelFor = false;

// Float op kOp on operands a, b, c in ops.def's order; operands the op does
// not read are ignored. The result is a Real, or for a comparison an int32_t
// 0 or 1 (a Bool register). std:: overloads pick float or double.
template <Op kOp, class Real>
[[gnu::always_inline]] inline auto float_op(Real a, Real b, Real c) {
  using I = int32_t;
  if constexpr (kOp == Op::FloatNegate) return -a;
  else if constexpr (kOp == Op::FloatAdd) return a + b;
  else if constexpr (kOp == Op::FloatSubtract) return a - b;
  else if constexpr (kOp == Op::FloatMultiply) return a * b;
  else if constexpr (kOp == Op::FloatDivide) return a / b;
  else if constexpr (kOp == Op::Radians) return radians_real(a);
  else if constexpr (kOp == Op::Degrees) return degrees_real(a);
  else if constexpr (kOp == Op::Sin) return std::sin(denormal_as_zero(a));
  else if constexpr (kOp == Op::Cos) return std::cos(denormal_as_zero(a));
  else if constexpr (kOp == Op::Tan) return tan_real(a);
  else if constexpr (kOp == Op::Asin) return asin_real(a);
  else if constexpr (kOp == Op::Acos) return acos_real(a);
  else if constexpr (kOp == Op::Atan) return atan_real(a);
  else if constexpr (kOp == Op::Atan2) return atan2_real(a, b);
  else if constexpr (kOp == Op::Pow) return pow_real(a, b);
  else if constexpr (kOp == Op::Exp) return std::exp(denormal_as_zero(a));
  else if constexpr (kOp == Op::Log) return std::log(denormal_as_zero(a));
  else if constexpr (kOp == Op::Exp2) return std::exp2(denormal_as_zero(a));
  else if constexpr (kOp == Op::Log2) return std::log2(denormal_as_zero(a));
  else if constexpr (kOp == Op::Sqrt) return std::sqrt(a);
  else if constexpr (kOp == Op::InverseSqrt) return inverse_sqrt_real(a);
  else if constexpr (kOp == Op::Abs) return std::fabs(a);
  else if constexpr (kOp == Op::Sign) return sign_real(a);
  else if constexpr (kOp == Op::Floor) return floor_real(a);
  else if constexpr (kOp == Op::Ceil) return ceil_real(a);
  else if constexpr (kOp == Op::Fract) return fract_real(a);
  else if constexpr (kOp == Op::Mod) return mod_real(a, b);
  else if constexpr (kOp == Op::Min) return min_real(a, b);
  else if constexpr (kOp == Op::Max) return max_real(a, b);
  else if constexpr (kOp == Op::Clamp) return clamp_real(a, b, c);
  else if constexpr (kOp == Op::Mix) return mix_real(a, b, c);
  else if constexpr (kOp == Op::Step) return step_real(a, b);
  else if constexpr (kOp == Op::Smoothstep) return smoothstep_real(a, b, c);
  // Comparisons give Bool registers. NaN compares unordered.
  else if constexpr (kOp == Op::FloatLess) return I{a < b};
  else if constexpr (kOp == Op::FloatLessEqual) return I{a <= b};
  else if constexpr (kOp == Op::FloatGreater) return I{a > b};
  else if constexpr (kOp == Op::FloatGreaterEqual) return I{a >= b};
  else if constexpr (kOp == Op::FloatEqual) return I{a == b};
  else if constexpr (kOp == Op::FloatNotEqual) return I{a != b};
  else static_assert(kNoFloatKernelFor<kOp>, "a Float op in ops.def has no definition in interp/float_ops.h");
}

// The ops above whose definition calls libm for each lane: no vector loop
// computes them, so a lane computed for nothing costs a whole call.
constexpr bool float_op_calls_libm(Op op) {
  return op == Op::Sin || op == Op::Cos || op == Op::Tan || op == Op::Exp || op == Op::Log || op == Op::Exp2 ||
         op == Op::Log2;
}

// float_op as a Real (a comparison's 0 or 1 too); NaN for ops of other groups.
template <Op kOp, class Real>
Real float_op_as_real(Real a, Real b, Real c) {
  if constexpr (op_group(kOp) == OpGroup::Float) return static_cast<Real>(float_op<kOp, Real>(a, b, c));
  else return std::numeric_limits<Real>::quiet_NaN();
}

// float_op for an op known only at run time, through a table expanded from ops.def.
template <class Real>
Real float_op_at_run_time(Op op, Real a, Real b, Real c) {
  using Function = Real (*)(Real, Real, Real);
  static constexpr Function kFunctions[] = {
#define GLINT_OP(name, mnemonic, sources, group, writes) &float_op_as_real<Op::name, Real>,
#include "interp/ops.def"
#undef GLINT_OP
  };
  return op_table::is_known_op(op) ? kFunctions[static_cast<size_t>(op)](a, b, c)
                                   : std::numeric_limits<Real>::quiet_NaN();
}

}  // namespace glint::kernels
