// GLSL ES 1.00 §8.3 Common Functions, component-wise, with a scalar float
// argument repeated where the spec allows genType f(genType, float). The
// derivatives of §8.8 (OES_standard_derivatives) live here too: they are
// component-wise functions of the same shape.
#include <limits>

#include "frontend/builtins/builtins.h"

namespace glint {

namespace {

// Integer forms (GLSL ES 3.00 §8.3) have no op of their own: compare and select.
Value integer_min_max(Lowerer& lowerer, const Value& x, const Value& y, bool minimum) {
  Value less = lowerer.componentwise(minimum ? Op::IntLess : Op::IntGreater, ScalarKind::Bool, {x, y});
  Value result;
  result.type = x.registers.size() >= y.registers.size() ? x.type : y.type;
  for (size_t i = 0; i < less.registers.size(); ++i) {
    uint32_t a = x.registers.size() == 1 ? x.registers[0] : x.registers[i];
    uint32_t b = y.registers.size() == 1 ? y.registers[0] : y.registers[i];
    result.registers.push_back(lowerer.scalar(Op::Select, ScalarKind::Int, less.registers[i], a, b));
  }
  return result;
}

}  // namespace

bool lower_common(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  const std::vector<Value>& arguments = call.arguments;
  bool is_int = !arguments.empty() && arguments[0].kind() == ScalarKind::Int;
  Op op = Op::Nop;
  switch (call.op) {
    case glslang::EOpAbs:
      if (is_int) {
        // abs(x) = x < 0 ? -x : x, component by component.
        Value zero = lowerer.splat(lowerer.int_constant(0), ScalarKind::Int, 1);
        Value negative = lowerer.componentwise(Op::IntLess, ScalarKind::Bool, {arguments[0], zero});
        Value negated = lowerer.componentwise(Op::IntNegate, ScalarKind::Int, {arguments[0]});
        result.type = arguments[0].type;
        for (size_t i = 0; i < negative.registers.size(); ++i) {
          result.registers.push_back(lowerer.scalar(Op::Select, ScalarKind::Int, negative.registers[i],
                                                    negated.registers[i], arguments[0].registers[i]));
        }
        return true;
      }
      op = Op::Abs;
      break;
    case glslang::EOpSign:
      if (is_int) {
        // GLSL ES 3.00 §8.3: sign(x) is 1, 0 or -1, from two comparisons and selects.
        Value zero = lowerer.splat(lowerer.int_constant(0), ScalarKind::Int, 1);
        Value positive = lowerer.componentwise(Op::IntGreater, ScalarKind::Bool, {arguments[0], zero});
        Value negative = lowerer.componentwise(Op::IntLess, ScalarKind::Bool, {arguments[0], zero});
        result.type = arguments[0].type;
        for (size_t i = 0; i < positive.registers.size(); ++i) {
          uint32_t below = lowerer.scalar(Op::Select, ScalarKind::Int, negative.registers[i], lowerer.int_constant(-1),
                                          lowerer.int_constant(0));
          result.registers.push_back(
              lowerer.scalar(Op::Select, ScalarKind::Int, positive.registers[i], lowerer.int_constant(1), below));
        }
        return true;
      }
      op = Op::Sign;
      break;
    case glslang::EOpTrunc: {
      // GLSL ES 3.00 §8.3: trunc(x) = sign(x) * floor(|x|), exact for every float.
      Value magnitude = lowerer.componentwise(Op::Floor, ScalarKind::Float,
                                              {lowerer.componentwise(Op::Abs, ScalarKind::Float, arguments)});
      result = lowerer.componentwise(Op::FloatMultiply, ScalarKind::Float,
                                     {lowerer.componentwise(Op::Sign, ScalarKind::Float, arguments), magnitude});
      return true;
    }
    case glslang::EOpIsNan:
      // Only NaN differs from itself (IEEE 754).
      result = lowerer.componentwise(Op::FloatNotEqual, ScalarKind::Bool, {arguments[0], arguments[0]});
      return true;
    case glslang::EOpIsInf: {
      Value infinity = lowerer.splat(lowerer.float_constant(std::numeric_limits<float>::infinity()), ScalarKind::Float, 1);
      result = lowerer.componentwise(Op::FloatEqual, ScalarKind::Bool,
                                     {lowerer.componentwise(Op::Abs, ScalarKind::Float, arguments), infinity});
      return true;
    }
    case glslang::EOpFloor: op = Op::Floor; break;
    case glslang::EOpCeil: op = Op::Ceil; break;
    case glslang::EOpFract: op = Op::Fract; break;
    case glslang::EOpMod: op = Op::Mod; break;
    case glslang::EOpMin:
      if (is_int) {
        result = integer_min_max(lowerer, arguments[0], arguments[1], true);
        return true;
      }
      op = Op::Min;
      break;
    case glslang::EOpMax:
      if (is_int) {
        result = integer_min_max(lowerer, arguments[0], arguments[1], false);
        return true;
      }
      op = Op::Max;
      break;
    case glslang::EOpClamp:
      if (is_int) {
        Value low = integer_min_max(lowerer, arguments[0], arguments[1], false);
        result = integer_min_max(lowerer, low, arguments[2], true);
        return true;
      }
      op = Op::Clamp;
      break;
    case glslang::EOpMix:
      if (arguments[2].kind() == ScalarKind::Bool) {
        // GLSL ES 3.00 §8.3: mix(x, y, bvec a) takes y where a is true.
        result.type = arguments[0].type;
        for (size_t i = 0; i < arguments[0].registers.size(); ++i) {
          ScalarKind kind = arguments[0].kind();
          result.registers.push_back(lowerer.scalar(Op::Select, kind, arguments[2].registers[i],
                                                    arguments[1].registers[i], arguments[0].registers[i]));
        }
        return true;
      }
      op = Op::Mix;
      break;
    case glslang::EOpStep: op = Op::Step; break;
    case glslang::EOpSmoothStep: op = Op::Smoothstep; break;
    case glslang::EOpDPdx:
    case glslang::EOpDPdxFine:
    case glslang::EOpDPdxCoarse: op = Op::DerivativeX; break;
    case glslang::EOpDPdy:
    case glslang::EOpDPdyFine:
    case glslang::EOpDPdyCoarse: op = Op::DerivativeY; break;
    case glslang::EOpFwidth:
    case glslang::EOpFwidthFine:
    case glslang::EOpFwidthCoarse: {
      // OES_standard_derivatives: fwidth(p) = abs(dFdx(p)) + abs(dFdy(p)).
      Value x = lowerer.componentwise(Op::Abs, ScalarKind::Float,
                                      {lowerer.componentwise(Op::DerivativeX, ScalarKind::Float, arguments)});
      Value y = lowerer.componentwise(Op::Abs, ScalarKind::Float,
                                      {lowerer.componentwise(Op::DerivativeY, ScalarKind::Float, arguments)});
      result = lowerer.componentwise(Op::FloatAdd, ScalarKind::Float, {x, y});
      return true;
    }
    default: return false;
  }
  if (is_int && op != Op::Nop) {
    lowerer.fail("the integer form of this built-in is not supported yet", call.node);
  }
  result = lowerer.componentwise(op, ScalarKind::Float, arguments);
  return true;
}

}  // namespace glint
