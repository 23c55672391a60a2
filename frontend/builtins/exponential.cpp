// GLSL ES 1.00 §8.2 Exponential Functions, component-wise.
#include "frontend/builtins/builtins.h"

namespace glint {

bool lower_exponential(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  Op op = Op::Nop;
  switch (call.op) {
    case glslang::EOpPow: op = Op::Pow; break;  // §8.2: undefined for x < 0, or x = 0 and y <= 0.
    case glslang::EOpExp: op = Op::Exp; break;
    case glslang::EOpLog: op = Op::Log; break;  // §8.2: undefined for x <= 0.
    case glslang::EOpExp2: op = Op::Exp2; break;
    case glslang::EOpLog2: op = Op::Log2; break;
    case glslang::EOpSqrt: op = Op::Sqrt; break;  // §8.2: undefined for x < 0.
    case glslang::EOpInverseSqrt: op = Op::InverseSqrt; break;
    default: return false;
  }
  result = lowerer.componentwise(op, ScalarKind::Float, call.arguments);
  return true;
}

}  // namespace glint
