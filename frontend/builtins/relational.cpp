// GLSL ES 1.00 §8.6 Vector Relational Functions, component-wise, and the
// reductions any() and all().
#include "frontend/builtins/builtins.h"

namespace glint {

bool lower_relational(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  const std::vector<Value>& arguments = call.arguments;
  bool is_float = !arguments.empty() && arguments[0].kind() == ScalarKind::Float;
  Op op = Op::Nop;
  switch (call.op) {
    case glslang::EOpLessThan: op = is_float ? Op::FloatLess : Op::IntLess; break;
    case glslang::EOpLessThanEqual: op = is_float ? Op::FloatLessEqual : Op::IntLessEqual; break;
    case glslang::EOpGreaterThan: op = is_float ? Op::FloatGreater : Op::IntGreater; break;
    case glslang::EOpGreaterThanEqual: op = is_float ? Op::FloatGreaterEqual : Op::IntGreaterEqual; break;
    case glslang::EOpVectorEqual: op = is_float ? Op::FloatEqual : Op::IntEqual; break;
    case glslang::EOpVectorNotEqual: op = is_float ? Op::FloatNotEqual : Op::IntNotEqual; break;
    case glslang::EOpVectorLogicalNot: op = Op::BoolNot; break;
    case glslang::EOpAny:
    case glslang::EOpAll: {
      Op combine = call.op == glslang::EOpAny ? Op::BoolOr : Op::BoolAnd;
      const std::vector<uint32_t>& components = arguments[0].registers;
      uint32_t reduced = components[0];
      for (size_t i = 1; i < components.size(); ++i) {
        reduced = lowerer.scalar(combine, ScalarKind::Bool, reduced, components[i]);
      }
      result.type = scalar_type(ScalarKind::Bool);
      result.registers.push_back(reduced);
      return true;
    }
    default: return false;
  }
  result = lowerer.componentwise(op, ScalarKind::Bool, arguments);
  return true;
}

}  // namespace glint
