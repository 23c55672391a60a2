// GLSL ES 1.00 §8.5 Matrix Functions (and GLSL ES 3.00's transpose and
// outerProduct, which are register renames and products).
#include "frontend/builtins/builtins.h"

namespace glint {

bool lower_matrix(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  const std::vector<Value>& arguments = call.arguments;
  switch (call.op) {
    case glslang::EOpMul:
      // matrixCompMult(x, y) arrives as a component-wise multiply of two matrices.
      if (arguments.size() != 2) return false;
      result = lowerer.componentwise(Op::FloatMultiply, ScalarKind::Float, arguments);
      return true;
    case glslang::EOpTranspose: {
      const Value& m = arguments[0];
      int rows = m.type.vector_size, columns = m.type.matrix_columns;
      result.type = m.type;
      result.type.vector_size = static_cast<uint8_t>(columns);
      result.type.matrix_columns = static_cast<uint8_t>(rows);
      for (int row = 0; row < rows; ++row) {
        for (int column = 0; column < columns; ++column) {
          result.registers.push_back(m.registers[static_cast<size_t>(column * rows + row)]);
        }
      }
      return true;
    }
    case glslang::EOpOuterProduct: {
      const Value& c = arguments[0];
      const Value& r = arguments[1];
      result.type = call.result_type;
      for (uint32_t column : r.registers) {
        for (uint32_t row : c.registers) {
          result.registers.push_back(lowerer.scalar(Op::FloatMultiply, ScalarKind::Float, row, column));
        }
      }
      return true;
    }
    case glslang::EOpDeterminant: {
      // GLSL ES 3.00 §8.6: by cofactor expansion along the first column.
      const Value& m = arguments[0];
      int size = m.type.vector_size;
      auto at = [&](int column, int row) { return m.registers[static_cast<size_t>(column * size + row)]; };
      auto f = [&](Op op, uint32_t a, uint32_t b) { return lowerer.scalar(op, ScalarKind::Float, a, b); };
      auto det2 = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
        return f(Op::FloatSubtract, f(Op::FloatMultiply, a, d), f(Op::FloatMultiply, c, b));
      };
      uint32_t value = kNoRegister;
      if (size == 2) {
        value = det2(at(0, 0), at(0, 1), at(1, 0), at(1, 1));
      } else if (size == 3) {
        uint32_t a = f(Op::FloatMultiply, at(0, 0), det2(at(1, 1), at(1, 2), at(2, 1), at(2, 2)));
        uint32_t b = f(Op::FloatMultiply, at(0, 1), det2(at(1, 0), at(1, 2), at(2, 0), at(2, 2)));
        uint32_t c = f(Op::FloatMultiply, at(0, 2), det2(at(1, 0), at(1, 1), at(2, 0), at(2, 1)));
        value = f(Op::FloatAdd, f(Op::FloatSubtract, a, b), c);
      } else {
        lowerer.fail("determinant() of a mat4 is not supported yet", call.node);
      }
      result.type = scalar_type(ScalarKind::Float);
      result.registers.push_back(value);
      return true;
    }
    default: return false;
  }
}

}  // namespace glint
