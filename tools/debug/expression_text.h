// The debugger's reading of an expression's text before glslang sees it:
// the calls of the shader's own functions in it, an assignment's two sides,
// an assigned variable's accessors, and the file-scope constants a shader
// declares, which the compiled Program keeps only as folded values.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace glint {

// A call `name(arguments…)` spanning the bytes [begin, end) of an expression.
struct CallText {
  size_t begin = 0, end = 0;
  std::string name;
  std::vector<std::string> arguments;
};

// The outermost calls of functions `is_function` names, left to right
// (calls inside their arguments are left to the arguments' own reading).
std::vector<CallText> find_calls(const std::string& expression, const std::function<bool(const std::string&)>& is_function);

// `target = value` or a compound `target += value` (-=, *=, /=): false when
// the expression assigns nothing at its top level.
struct AssignmentText {
  std::string target;
  std::string operation;  // "=", "+=", "-=", "*=" or "/="
  std::string value;
};
bool split_assignment(const std::string& expression, AssignmentText& assignment);

// The accessors after an assigned variable's name: `.field` or `.xyz`, and `[index]`.
struct Accessor {
  bool index = false;
  std::string text;  // the field or swizzle, or the index expression
};
// Reads `N.x`, `weights[i]`, `lights[1].color`; false with a message when it is no variable's part.
bool parse_target(const std::string& target, std::string& name, std::vector<Accessor>& accessors, std::string& error);

// A file-scope `const TYPE NAME = INITIALIZER;` of a shader's text.
struct FileConstant {
  std::string name;
  std::string initializer;
};
std::vector<FileConstant> file_constants(const std::string& shader_text);

// The expression with each constant it names (and `shadowed` does not)
// replaced by its parenthesized initializer, constants in those too.
std::string substitute_constants(const std::string& expression, const std::vector<FileConstant>& constants,
                                 const std::function<bool(const std::string&)>& shadowed);

// The identifiers of an expression that are not fields or swizzles (after a '.').
std::vector<std::string> expression_names(const std::string& expression);

}  // namespace glint
