// glint check names an operation as the student wrote it: the expression
// read back from the column glslang gives it, and hints in its operands.
#include <gtest/gtest.h>

#include <string>

#include "tools/check/check_report.h"
#include "tools/check/expression_span.h"

namespace glint {
namespace {

const std::string kFresnel = "float F = F0 + ( 1.0 - F0 ) * pow( 1.0 - VH, 5.0 );";
const std::string kSpecular = "ds = D * F * G / ( 4.0 * NL * NV );";

uint32_t column_of(const std::string& line, const std::string& text, size_t nth = 0) {
  size_t at = line.find(text);
  while (nth-- > 0) at = line.find(text, at + 1);
  return static_cast<uint32_t>(at + 1);
}

TEST(CheckExpression, AnOperatorsOperandsStopAtWhatBindsLessTightly) {
  const ExpressionSpan subtraction = expression_at(kFresnel, column_of(kFresnel, "-", 1));
  EXPECT_EQ(subtraction.text, "1.0 - VH");
  EXPECT_EQ(subtraction.operation, '-');
  EXPECT_EQ(expression_at(kFresnel, column_of(kFresnel, "-")).text, "1.0 - F0");
  EXPECT_EQ(expression_at(kFresnel, column_of(kFresnel, "*")).text, "( 1.0 - F0 ) * pow( 1.0 - VH, 5.0 )");
  EXPECT_EQ(expression_at(kFresnel, column_of(kFresnel, "+")).text, "F0 + ( 1.0 - F0 ) * pow( 1.0 - VH, 5.0 )");

  const ExpressionSpan division = expression_at(kSpecular, column_of(kSpecular, "/"));
  EXPECT_EQ(division.text, "D * F * G / ( 4.0 * NL * NV )");
  EXPECT_EQ(division.left, "D * F * G");
  EXPECT_EQ(division.right, "( 4.0 * NL * NV )");
  EXPECT_EQ(expression_at(kSpecular, column_of(kSpecular, "*", 2)).text, "4.0 * NL");
}

TEST(CheckExpression, ACallRunsToItsClosingParenthesis) {
  const ExpressionSpan call = expression_at(kFresnel, column_of(kFresnel, "pow"));
  EXPECT_EQ(call.text, "pow( 1.0 - VH, 5.0 )");
  EXPECT_EQ(call.callee, "pow");
  EXPECT_EQ(call.left, "1.0 - VH");
  const std::string line = "vec3 L = normalize( light_position - point_position.xyz );";
  EXPECT_EQ(expression_at(line, column_of(line, "normalize")).text, "normalize( light_position - point_position.xyz )");
  EXPECT_EQ(expression_at(line, column_of(line, "-")).text, "light_position - point_position.xyz");
}

TEST(CheckExpression, SignsAndExponentsAreNotOperators) {
  const std::string line = "x = -a * b - 1e-4;";
  EXPECT_EQ(expression_at(line, column_of(line, "*")).text, "-a * b");
  EXPECT_EQ(expression_at(line, column_of(line, "- 1")).text, "-a * b - 1e-4");
  EXPECT_TRUE(expression_at(line, 200).text.empty());
  EXPECT_TRUE(expression_at("x += 1.0;", 3).text.empty()) << "a compound assignment is no operation of its own";
}

TEST(CheckExpression, HintsUseTheStudentsOperands) {
  CheckFinding division;
  division.kind = "divisor-sign-change";
  division.count = 3;
  division.source_line = kSpecular;
  division.column = column_of(kSpecular, "/");
  name_expression(division);
  EXPECT_EQ(division.expression, "D * F * G / ( 4.0 * NL * NV )");
  EXPECT_EQ(division.hint.rfind("guard the divisor: D * F * G / max(4.0 * NL * NV, 1e-4)", 0), 0u) << division.hint;

  CheckFinding cancellation;
  cancellation.kind = "precision-loss";
  cancellation.count = 1;
  cancellation.source_line = kFresnel;
  cancellation.column = column_of(kFresnel, "-", 1);
  name_expression(cancellation);
  EXPECT_EQ(cancellation.expression, "1.0 - VH");
  EXPECT_NE(cancellation.hint.find("max(1.0 - VH, 0.0)"), std::string::npos) << cancellation.hint;
  EXPECT_NE(format_finding(cancellation).find("[precision-loss] in `1.0 - VH`: "), std::string::npos)
      << format_finding(cancellation);
}

}  // namespace
}  // namespace glint
