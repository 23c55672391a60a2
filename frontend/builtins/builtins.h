// The GLSL ES 1.00 §8 built-in functions, lowered to scalar IR ops. One file
// per group of the spec: §8.1 trig.cpp, §8.2 exponential.cpp, §8.3 common.cpp
// (with §8.8's derivatives), §8.4 geometric.cpp, §8.5 matrix.cpp,
// §8.6 relational.cpp, §8.7 texture.cpp.
#pragma once

#include <vector>

#include <glslang/Include/intermediate.h>

#include "frontend/lowering.h"

namespace glint {

// One call of a built-in, its arguments already evaluated left to right.
struct BuiltinCall {
  glslang::TOperator op = glslang::EOpNull;
  glslang::TIntermOperator* node = nullptr;
  std::vector<Value> arguments;
  Type result_type;
};

// Each group returns false when `call.op` is not one of its functions.
bool lower_trigonometry(Lowerer& lowerer, const BuiltinCall& call, Value& result);
bool lower_exponential(Lowerer& lowerer, const BuiltinCall& call, Value& result);
bool lower_common(Lowerer& lowerer, const BuiltinCall& call, Value& result);
bool lower_geometric(Lowerer& lowerer, const BuiltinCall& call, Value& result);
bool lower_matrix(Lowerer& lowerer, const BuiltinCall& call, Value& result);
bool lower_relational(Lowerer& lowerer, const BuiltinCall& call, Value& result);
bool lower_texture(Lowerer& lowerer, const BuiltinCall& call, Value& result);

// Tries every group; fails with the function's name when none knows it.
Value lower_builtin(Lowerer& lowerer, const BuiltinCall& call);

// The GLSL name of a built-in's operator, for messages ("" when unknown).
const char* builtin_name(glslang::TOperator op);

}  // namespace glint
