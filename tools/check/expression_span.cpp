// Reading an operation's operands back out of its line: a scan outwards
// from the operator at parenthesis depth 0, stopping at an operator that
// binds less tightly (GLSL ES 1.00 §5.1: * and / before + and -, all left
// to right), a separator, or the bracket that encloses the operation.
#include "tools/check/expression_span.h"

#include <cctype>
#include <cstring>

namespace glint {

namespace {

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

int precedence(char c) {
  if (c == '*' || c == '/') return 2;
  if (c == '+' || c == '-') return 1;
  return 0;
}

// Characters that end an operation wherever they stand at depth 0.
bool is_separator(char c) { return std::strchr(",;=?:<>&|!{}", c) != nullptr; }

std::string trimmed(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

// The sign of an exponent, as in 1e-4, belongs to its number.
bool is_exponent_sign(const std::string& line, size_t at) {
  if (at < 2 || (line[at - 1] != 'e' && line[at - 1] != 'E')) return false;
  size_t digits = at - 1;
  while (digits > 0 && (std::isdigit(static_cast<unsigned char>(line[digits - 1])) || line[digits - 1] == '.')) --digits;
  return digits < at - 1 && (digits == 0 || !is_identifier_char(line[digits - 1]));
}

// A + or - with an operand before it (not a sign).
bool is_binary_at(const std::string& line, size_t at) {
  if (is_exponent_sign(line, at)) return false;
  size_t before = at;
  while (before > 0 && (line[before - 1] == ' ' || line[before - 1] == '\t')) --before;
  if (before == 0) return false;
  const char c = line[before - 1];
  return is_identifier_char(c) || c == ')' || c == ']' || c == '.';
}

size_t left_end(const std::string& line, size_t op, int level) {
  int depth = 0;
  for (size_t at = op; at > 0; --at) {
    const char c = line[at - 1];
    if (c == ')' || c == ']') {
      ++depth;
    } else if (c == '(' || c == '[') {
      if (depth == 0) return at;
      --depth;
    } else if (depth == 0 && is_separator(c)) {
      return at;
    } else if (depth == 0 && precedence(c) > 0 && precedence(c) < level && is_binary_at(line, at - 1)) {
      return at;
    }
  }
  return 0;
}

size_t right_end(const std::string& line, size_t after, int level) {
  int depth = 0;
  bool operand = false;
  for (size_t at = after; at < line.size(); ++at) {
    const char c = line[at];
    if (c == '(' || c == '[') {
      ++depth;
    } else if (c == ')' || c == ']') {
      if (depth == 0) return at;
      --depth;
    } else if (depth == 0 && is_separator(c)) {
      return at;
    } else if (depth == 0 && operand && precedence(c) > 0 && precedence(c) <= level && is_binary_at(line, at)) {
      return at;
    }
    if (c != ' ' && c != '\t') operand = true;
  }
  return line.size();
}

// The call whose name starts at `name` and whose '(' is at `open`.
ExpressionSpan call_span(const std::string& line, size_t name, size_t open) {
  ExpressionSpan span;
  size_t close = open + 1;
  for (int depth = 0; close < line.size(); ++close) {
    if (line[close] == '(' || line[close] == '[') ++depth;
    if ((line[close] == ')' || line[close] == ']') && depth-- == 0) break;
  }
  if (close >= line.size()) return span;
  size_t name_end = name;
  while (name_end < open && is_identifier_char(line[name_end])) ++name_end;
  span.text = line.substr(name, close + 1 - name);
  span.callee = line.substr(name, name_end - name);
  size_t comma = open + 1;
  for (int depth = 0; comma < close; ++comma) {
    if (line[comma] == '(' || line[comma] == '[') ++depth;
    if (line[comma] == ')' || line[comma] == ']') --depth;
    if (depth == 0 && line[comma] == ',') break;
  }
  span.left = trimmed(line.substr(open + 1, comma - open - 1));
  return span;
}

// The call whose '(' is at `open`, when a function's name stands before it.
ExpressionSpan call_before(const std::string& line, size_t open) {
  size_t end = open;
  while (end > 0 && line[end - 1] == ' ') --end;
  size_t name = end;
  while (name > 0 && is_identifier_char(line[name - 1])) --name;
  if (name == end || std::isdigit(static_cast<unsigned char>(line[name]))) return ExpressionSpan{};
  return call_span(line, name, open);
}

}  // namespace

ExpressionSpan expression_at(const std::string& line, uint32_t column) {
  ExpressionSpan span;
  if (column == 0 || column > line.size()) return span;
  size_t at = column - 1;
  if (line[at] == ')') {
    // A built-in call located at its closing parenthesis.
    for (int depth = 0; at > 0; --at) {
      const char c = line[at - 1];
      if (c == ')') ++depth;
      if (c == '(' && depth-- == 0) return call_before(line, at - 1);
    }
    return span;
  }
  if (is_identifier_char(line[at])) {
    size_t end = at;
    while (end < line.size() && is_identifier_char(line[end])) ++end;
    size_t open = end;
    while (open < line.size() && line[open] == ' ') ++open;
    if (open < line.size() && line[open] == '(' && !std::isdigit(static_cast<unsigned char>(line[at])))
      return call_span(line, at, open);
    // An operand: the operation is the operator after it.
    at = end;
    while (at < line.size() && line[at] == ' ') ++at;
    if (at >= line.size()) return span;
  }
  const int level = precedence(line[at]);
  if (level == 0 || (at + 1 < line.size() && line[at + 1] == '=')) return span;
  const size_t begin = left_end(line, at, level);
  const size_t end = right_end(line, at + 1, level);
  span.left = trimmed(line.substr(begin, at - begin));
  span.right = trimmed(line.substr(at + 1, end - at - 1));
  span.operation = line[at];
  if (span.left.empty() || span.right.empty()) return ExpressionSpan{};
  span.text = trimmed(line.substr(begin, end - begin));
  return span;
}

ExpressionSpan enclosing_call(const std::string& line, uint32_t column) {
  if (column == 0 || column > line.size()) return ExpressionSpan{};
  for (size_t at = column - 1, depth = 0; at > 0; --at) {
    const char c = line[at - 1];
    if (c == ')') ++depth;
    if (c == '(' && depth-- == 0) return call_before(line, at - 1);
  }
  return ExpressionSpan{};
}

}  // namespace glint
