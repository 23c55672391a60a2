// The student's text of the operation a finding points at: the line and
// column glslang gives an operation (its operator, or its function's name)
// read back into the expression as written, `1.0 - VH` for the subtraction
// at the '-' of `pow( 1.0 - VH, 5.0 )`, so that messages name the student's
// expression rather than an internal op.
#pragma once

#include <cstdint>
#include <string>

namespace glint {

struct ExpressionSpan {
  std::string text;   // the whole operation, e.g. "D * F * G / ( 4.0 * NL * NV )"; "" when none is found
  std::string left;   // a binary operator's operands, or a call's first argument
  std::string right;  // a binary operator's right operand, or "" for a call
  char operation = 0;  // '+', '-', '*' or '/'; 0 for a call
  std::string callee;  // the called function's name, for a call
};

// `column` counts from 1, as diagnostics do.
ExpressionSpan expression_at(const std::string& line, uint32_t column);

// The call whose parentheses enclose `column`: normalize's argument is where
// glslang locates normalize's own work.
ExpressionSpan enclosing_call(const std::string& line, uint32_t column);

}  // namespace glint
