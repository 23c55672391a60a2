// GLSL ES 1.00 §8.4 Geometric Functions, expanded the way Mesa defines
// them (dot products left to right, normalize as x * inversesqrt, or sign
// for a float).
#include "frontend/builtins/builtins.h"

namespace glint {

namespace {

Value scalar_value(uint32_t reg) {
  Value value;
  value.type = scalar_type(ScalarKind::Float);
  value.registers.push_back(reg);
  return value;
}

// Mesa's length is sqrt(dot(x, x)) for every size, so a denormal float's
// length is 0 and length(1e30) is Inf; its one-component distance is
// |p0 - p1|.
uint32_t length_of(Lowerer& lowerer, const Value& x) {
  return lowerer.scalar(Op::Sqrt, ScalarKind::Float, lowerer.dot(x, x));
}

}  // namespace

bool lower_geometric(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  const std::vector<Value>& arguments = call.arguments;
  switch (call.op) {
    case glslang::EOpLength: result = scalar_value(length_of(lowerer, arguments[0])); return true;
    case glslang::EOpDistance: {
      Value difference = lowerer.componentwise(Op::FloatSubtract, ScalarKind::Float, {arguments[0], arguments[1]});
      result = scalar_value(difference.registers.size() == 1
                                ? lowerer.scalar(Op::Abs, ScalarKind::Float, difference.registers[0])
                                : length_of(lowerer, difference));
      return true;
    }
    case glslang::EOpDot: result = scalar_value(lowerer.dot(arguments[0], arguments[1])); return true;
    case glslang::EOpCross: {
      const std::vector<uint32_t>& x = arguments[0].registers;
      const std::vector<uint32_t>& y = arguments[1].registers;
      result.type = vector_type(ScalarKind::Float, 3);
      const int next[3][2] = {{1, 2}, {2, 0}, {0, 1}};
      for (const auto& pair : next) {
        uint32_t a = lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, x[pair[0]], y[pair[1]]);
        uint32_t b = lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, y[pair[0]], x[pair[1]]);
        result.registers.push_back(lowerer.scalar(Op::FloatSubtract, ScalarKind::Float, a, b));
      }
      return true;
    }
    case glslang::EOpNormalize: {
      const Value& x = arguments[0];
      // Mesa normalizes a float as sign(x): normalize(0) = 0, normalize(NaN) = 0.
      if (x.registers.size() == 1) {
        result = scalar_value(lowerer.scalar(Op::Sign, ScalarKind::Float, x.registers[0]));
        return true;
      }
      // §8.4: normalize(0) is undefined; inversesqrt(0) is where glint's checks see it.
      uint32_t inverse_length = lowerer.scalar(Op::InverseSqrt, ScalarKind::Float, lowerer.dot(x, x));
      result = lowerer.componentwise(Op::FloatMultiply, ScalarKind::Float, {x, scalar_value(inverse_length)});
      return true;
    }
    case glslang::EOpFaceForward: {
      // faceforward(N, I, Nref) = dot(Nref, I) < 0 ? N : -N.
      uint32_t d = lowerer.dot(arguments[2], arguments[1]);
      uint32_t negative = lowerer.scalar(Op::FloatLess, ScalarKind::Bool, d, lowerer.float_constant(0.0f));
      Value negated = lowerer.componentwise(Op::FloatNegate, ScalarKind::Float, {arguments[0]});
      result = lowerer.select(negative, arguments[0], negated);
      return true;
    }
    case glslang::EOpReflect: {
      // reflect(I, N) = I - 2 * dot(N, I) * N.
      uint32_t d = lowerer.dot(arguments[1], arguments[0]);
      uint32_t twice = lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, lowerer.float_constant(2.0f), d);
      Value scaled = lowerer.componentwise(Op::FloatMultiply, ScalarKind::Float, {scalar_value(twice), arguments[1]});
      result = lowerer.componentwise(Op::FloatSubtract, ScalarKind::Float, {arguments[0], scaled});
      return true;
    }
    case glslang::EOpRefract: {
      // refract(I, N, eta): k = 1 - eta^2 (1 - dot(N, I)^2); 0 when k < 0, else eta I - (eta dot(N, I) + sqrt(k)) N.
      const Value& incident = arguments[0];
      const Value& normal = arguments[1];
      uint32_t eta = arguments[2].registers[0];
      uint32_t one = lowerer.float_constant(1.0f);
      uint32_t d = lowerer.dot(normal, incident);
      uint32_t d2 = lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, d, d);
      uint32_t inner = lowerer.scalar(Op::FloatSubtract, ScalarKind::Float, one, d2);
      // eta * (eta * inner), in Mesa's order, which rounds differently from eta^2 * inner.
      uint32_t scaled = lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, eta,
                                       lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, eta, inner));
      uint32_t k = lowerer.scalar(Op::FloatSubtract, ScalarKind::Float, one, scaled);
      uint32_t zero = lowerer.float_constant(0.0f);
      uint32_t total_reflection = lowerer.scalar(Op::FloatLess, ScalarKind::Bool, k, zero);
      // sqrt of 0 where k < 0, so the lanes that take the zero branch never compute sqrt(k < 0);
      // a NaN k stays NaN, as in Mesa.
      uint32_t root = lowerer.scalar(Op::Sqrt, ScalarKind::Float,
                                     lowerer.scalar(Op::Select, ScalarKind::Float, total_reflection, zero, k));
      uint32_t factor = lowerer.scalar(Op::FloatAdd, ScalarKind::Float,
                                       lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, eta, d), root);
      Value refracted = lowerer.componentwise(
          Op::FloatSubtract, ScalarKind::Float,
          {lowerer.componentwise(Op::FloatMultiply, ScalarKind::Float, {scalar_value(eta), incident}),
           lowerer.componentwise(Op::FloatMultiply, ScalarKind::Float, {scalar_value(factor), normal})});
      Value zeros = lowerer.splat(zero, ScalarKind::Float, static_cast<int>(incident.registers.size()));
      result = lowerer.select(total_reflection, zeros, refracted);
      return true;
    }
    default: return false;
  }
}

}  // namespace glint
