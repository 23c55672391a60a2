// Scalar building blocks: component-wise ops, conversions, comparisons and
// the matrix products, expanded into one op per scalar.
#include "frontend/lowering.h"

namespace glint {

uint32_t Lowerer::scalar(Op op, ScalarKind kind, uint32_t a, uint32_t b, uint32_t c) {
  uint32_t dst = new_register(kind);
  emit(op, dst, a, b, c);
  return dst;
}

Value Lowerer::componentwise(Op op, ScalarKind result_kind, const std::vector<Value>& arguments) {
  size_t widest = 0;
  for (size_t i = 0; i < arguments.size(); ++i) {
    if (arguments[i].registers.size() > arguments[widest].registers.size()) widest = i;
  }
  Value result;
  result.type = arguments[widest].type;
  result.type.base = vector_type(result_kind, 1).base;
  size_t size = arguments[widest].registers.size();
  for (size_t component = 0; component < size; ++component) {
    uint32_t sources[3] = {kNoRegister, kNoRegister, kNoRegister};
    for (size_t i = 0; i < arguments.size() && i < 3; ++i) {
      const std::vector<uint32_t>& registers = arguments[i].registers;
      sources[i] = registers.size() == 1 ? registers[0] : registers[component];
    }
    result.registers.push_back(scalar(op, result_kind, sources[0], sources[1], sources[2]));
  }
  return result;
}

uint32_t Lowerer::dot(const Value& x, const Value& y) {
  uint32_t sum = scalar(Op::FloatMultiply, ScalarKind::Float, x.registers[0], y.registers[0]);
  for (size_t i = 1; i < x.registers.size(); ++i) {
    uint32_t product = scalar(Op::FloatMultiply, ScalarKind::Float, x.registers[i], y.registers[i]);
    sum = scalar(Op::FloatAdd, ScalarKind::Float, sum, product);
  }
  return sum;
}

Value Lowerer::component(const Value& value, uint32_t index) const {
  Value result;
  result.type = scalar_type(program_.register_kinds[value.registers[index]]);
  result.registers.push_back(value.registers[index]);
  return result;
}

Value Lowerer::splat(uint32_t reg, ScalarKind kind, int size) const {
  Value result;
  result.type = vector_type(kind, size);
  result.registers.assign(static_cast<size_t>(size), reg);
  return result;
}

Value Lowerer::float_vector_constant(const std::vector<float>& values) {
  Value result;
  result.type = vector_type(ScalarKind::Float, static_cast<int>(values.size()));
  for (float value : values) result.registers.push_back(float_constant(value));
  return result;
}

Value Lowerer::convert(const Value& value, ScalarKind to) {
  Value result;
  result.type = value.type;
  result.type.base = vector_type(to, 1).base;
  for (uint32_t reg : value.registers) {
    ScalarKind from = program_.register_kinds[reg];
    if (from == to) {
      result.registers.push_back(reg);
      continue;
    }
    Op op = Op::Move;
    if (from == ScalarKind::Float) op = to == ScalarKind::Int ? Op::FloatToInt : Op::FloatToBool;
    if (from == ScalarKind::Int) op = to == ScalarKind::Float ? Op::IntToFloat : Op::IntToBool;
    // A bool is an int holding 0 or 1, so bool to int is a plain move.
    if (from == ScalarKind::Bool) op = to == ScalarKind::Float ? Op::BoolToFloat : Op::Move;
    result.registers.push_back(scalar(op, to, reg));
  }
  return result;
}

Value Lowerer::copy_to_temporary(const Value& value) {
  Value result = new_value(value.type);
  if (result.registers.size() != value.registers.size()) {
    // A value whose registers do not follow its type's layout (never expected).
    throw LoweringError("internal error: value of " + value.type.glsl_name() + " has the wrong size",
                        glslang::TSourceLoc{});
  }
  for (size_t i = 0; i < value.registers.size(); ++i) emit(Op::Move, result.registers[i], value.registers[i]);
  return result;
}

Value Lowerer::contiguous(const Value& value) {
  for (size_t i = 1; i < value.registers.size(); ++i) {
    if (value.registers[i] != value.registers[0] + i) return copy_to_temporary(value);
  }
  return value;
}

Value Lowerer::select(uint32_t condition, const Value& if_true, const Value& if_false) {
  Value result;
  result.type = if_true.type;
  for (size_t i = 0; i < if_true.registers.size(); ++i) {
    ScalarKind kind = program_.register_kinds[if_true.registers[i]];
    result.registers.push_back(scalar(Op::Select, kind, condition, if_true.registers[i], if_false.registers[i]));
  }
  return result;
}

uint32_t Lowerer::all_equal(const Value& left, const Value& right, bool not_equal) {
  uint32_t all = kNoRegister;
  for (size_t i = 0; i < left.registers.size(); ++i) {
    Op op = program_.register_kinds[left.registers[i]] == ScalarKind::Float ? Op::FloatEqual : Op::IntEqual;
    uint32_t equal = scalar(op, ScalarKind::Bool, left.registers[i], right.registers[i]);
    all = all == kNoRegister ? equal : scalar(Op::BoolAnd, ScalarKind::Bool, all, equal);
  }
  // GLSL ES 1.00 §5.7: a != b is true when any component differs.
  return not_equal ? scalar(Op::BoolNot, ScalarKind::Bool, all) : all;
}

// m * v: result[r] = m[0][r]*v[0] + m[1][r]*v[1] + ..., left to right.
Value Lowerer::matrix_times_vector(const Value& matrix, const Value& vector) {
  int rows = matrix.type.vector_size, columns = matrix.type.matrix_columns;
  Value result;
  result.type = vector_type(ScalarKind::Float, rows);
  for (int row = 0; row < rows; ++row) {
    uint32_t sum = kNoRegister;
    for (int column = 0; column < columns; ++column) {
      uint32_t product = scalar(Op::FloatMultiply, ScalarKind::Float,
                                matrix.registers[static_cast<size_t>(column * rows + row)], vector.registers[column]);
      sum = sum == kNoRegister ? product : scalar(Op::FloatAdd, ScalarKind::Float, sum, product);
    }
    result.registers.push_back(sum);
  }
  return result;
}

// v * m: result[c] = v[0]*m[c][0] + v[1]*m[c][1] + ..., a dot with each column.
Value Lowerer::vector_times_matrix(const Value& vector, const Value& matrix) {
  int rows = matrix.type.vector_size, columns = matrix.type.matrix_columns;
  Value result;
  result.type = vector_type(ScalarKind::Float, columns);
  for (int column = 0; column < columns; ++column) {
    uint32_t sum = kNoRegister;
    for (int row = 0; row < rows; ++row) {
      uint32_t product = scalar(Op::FloatMultiply, ScalarKind::Float, vector.registers[row],
                                matrix.registers[static_cast<size_t>(column * rows + row)]);
      sum = sum == kNoRegister ? product : scalar(Op::FloatAdd, ScalarKind::Float, sum, product);
    }
    result.registers.push_back(sum);
  }
  return result;
}

// a * b: each column of the result is a times that column of b.
Value Lowerer::matrix_times_matrix(const Value& left, const Value& right) {
  int inner = left.type.matrix_columns, columns = right.type.matrix_columns;
  Value result;
  result.type = left.type;
  result.type.matrix_columns = static_cast<uint8_t>(columns);
  for (int column = 0; column < columns; ++column) {
    Value column_vector;
    column_vector.type = vector_type(ScalarKind::Float, inner);
    for (int k = 0; k < inner; ++k) column_vector.registers.push_back(right.registers[static_cast<size_t>(column * inner + k)]);
    Value product = matrix_times_vector(left, column_vector);
    result.registers.insert(result.registers.end(), product.registers.begin(), product.registers.end());
  }
  return result;
}

Value Lowerer::arithmetic(glslang::TOperator op, const Value& left, const Value& right, const glslang::TType& result,
                          const TIntermNode* node) {
  bool is_float = left.kind() == ScalarKind::Float;
  ScalarKind kind = left.kind();
  switch (op) {
    case glslang::EOpAdd: return componentwise(is_float ? Op::FloatAdd : Op::IntAdd, kind, {left, right});
    case glslang::EOpSub: return componentwise(is_float ? Op::FloatSubtract : Op::IntSubtract, kind, {left, right});
    case glslang::EOpMul:
    case glslang::EOpVectorTimesScalar:
    case glslang::EOpMatrixTimesScalar:
      return componentwise(is_float ? Op::FloatMultiply : Op::IntMultiply, kind, {left, right});
    case glslang::EOpDiv: return componentwise(is_float ? Op::FloatDivide : Op::IntDivide, kind, {left, right});
    case glslang::EOpMatrixTimesVector: return matrix_times_vector(left, right);
    case glslang::EOpVectorTimesMatrix: return vector_times_matrix(left, right);
    case glslang::EOpMatrixTimesMatrix: return matrix_times_matrix(left, right);
    case glslang::EOpLessThan:
      return componentwise(is_float ? Op::FloatLess : Op::IntLess, ScalarKind::Bool, {left, right});
    case glslang::EOpLessThanEqual:
      return componentwise(is_float ? Op::FloatLessEqual : Op::IntLessEqual, ScalarKind::Bool, {left, right});
    case glslang::EOpGreaterThan:
      return componentwise(is_float ? Op::FloatGreater : Op::IntGreater, ScalarKind::Bool, {left, right});
    case glslang::EOpGreaterThanEqual:
      return componentwise(is_float ? Op::FloatGreaterEqual : Op::IntGreaterEqual, ScalarKind::Bool, {left, right});
    case glslang::EOpVectorEqual:
      return componentwise(is_float ? Op::FloatEqual : Op::IntEqual, ScalarKind::Bool, {left, right});
    case glslang::EOpVectorNotEqual:
      return componentwise(is_float ? Op::FloatNotEqual : Op::IntNotEqual, ScalarKind::Bool, {left, right});
    case glslang::EOpEqual:
    case glslang::EOpNotEqual: {
      Value value;
      value.type = scalar_type(ScalarKind::Bool);
      value.registers.push_back(all_equal(left, right, op == glslang::EOpNotEqual));
      return value;
    }
    case glslang::EOpLogicalXor: return componentwise(Op::BoolXor, ScalarKind::Bool, {left, right});
    case glslang::EOpMod:
      if (is_float) return componentwise(Op::Mod, ScalarKind::Float, {left, right});
      fail("the integer operator '%' is not supported (GLSL ES 1.00 reserves it)", node);
    default: break;
  }
  fail("the operator on '" + std::string(result.getCompleteString().c_str()) + "' is not supported yet", node);
}

}  // namespace glint
