// GLSL ES 1.00 §8.1 Angle and Trigonometry Functions, component-wise.
#include "frontend/builtins/builtins.h"

namespace glint {

namespace {

// GLSL ES 3.00 §8.1's hyperbolic functions, from exp and log as drivers expand them.
Value hyperbolic(Lowerer& lowerer, glslang::TOperator op, const Value& argument) {
  Value result;
  result.type = argument.type;
  uint32_t one = lowerer.float_constant(1.0f), half = lowerer.float_constant(0.5f);
  auto f = [&](Op scalar_op, uint32_t a, uint32_t b = kNoRegister) { return lowerer.scalar(scalar_op, ScalarKind::Float, a, b); };
  for (uint32_t x : argument.registers) {
    uint32_t value = kNoRegister;
    if (op == glslang::EOpSinh || op == glslang::EOpCosh) {
      uint32_t up = f(Op::Exp, x), down = f(Op::Exp, f(Op::FloatNegate, x));
      value = f(Op::FloatMultiply, f(op == glslang::EOpSinh ? Op::FloatSubtract : Op::FloatAdd, up, down), half);
    } else if (op == glslang::EOpTanh) {
      // tanh(x) = (e^2x - 1) / (e^2x + 1); |x| is clamped to 10, where tanh is 1 in float, so e^2x never overflows.
      uint32_t clamped = lowerer.scalar(Op::Clamp, ScalarKind::Float, x, lowerer.float_constant(-10.0f),
                                        lowerer.float_constant(10.0f));
      uint32_t e = f(Op::Exp, f(Op::FloatMultiply, lowerer.float_constant(2.0f), clamped));
      value = f(Op::FloatDivide, f(Op::FloatSubtract, e, one), f(Op::FloatAdd, e, one));
    } else if (op == glslang::EOpAsinh) {
      // asinh(x) = sign(x) log(|x| + sqrt(x^2 + 1))
      uint32_t magnitude = f(Op::Abs, x);
      uint32_t root = f(Op::Sqrt, f(Op::FloatAdd, f(Op::FloatMultiply, x, x), one));
      value = f(Op::FloatMultiply, f(Op::Sign, x), f(Op::Log, f(Op::FloatAdd, magnitude, root)));
    } else if (op == glslang::EOpAcosh) {
      // acosh(x) = log(x + sqrt(x^2 - 1)); §8.1: undefined for x < 1.
      uint32_t root = f(Op::Sqrt, f(Op::FloatSubtract, f(Op::FloatMultiply, x, x), one));
      value = f(Op::Log, f(Op::FloatAdd, x, root));
    } else {
      // atanh(x) = log((1 + x) / (1 - x)) / 2; §8.1: undefined for |x| >= 1.
      value = f(Op::FloatMultiply, half,
                f(Op::Log, f(Op::FloatDivide, f(Op::FloatAdd, one, x), f(Op::FloatSubtract, one, x))));
    }
    result.registers.push_back(value);
  }
  return result;
}

}  // namespace

bool lower_trigonometry(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  Op op = Op::Nop;
  switch (call.op) {
    case glslang::EOpRadians: op = Op::Radians; break;
    case glslang::EOpDegrees: op = Op::Degrees; break;
    case glslang::EOpSin: op = Op::Sin; break;
    case glslang::EOpCos: op = Op::Cos; break;
    case glslang::EOpTan: op = Op::Tan; break;
    case glslang::EOpAsin: op = Op::Asin; break;
    case glslang::EOpAcos: op = Op::Acos; break;
    // atan(y, x) and atan(y_over_x) share glslang's operator.
    case glslang::EOpAtan: op = call.arguments.size() == 2 ? Op::Atan2 : Op::Atan; break;
    case glslang::EOpSinh:
    case glslang::EOpCosh:
    case glslang::EOpTanh:
    case glslang::EOpAsinh:
    case glslang::EOpAcosh:
    case glslang::EOpAtanh: result = hyperbolic(lowerer, call.op, call.arguments[0]); return true;
    default: return false;
  }
  result = lowerer.componentwise(op, ScalarKind::Float, call.arguments);
  return true;
}

}  // namespace glint
