// What a name in a student's shader could be, for the hints (hints.cpp):
// the functions the student defined, the names three.js's prelude declares,
// GLSL's built-ins by stage and version, close spellings among the names
// that could be the fix, and the hint for an undeclared identifier.
// Included by hints.cpp and interface_check.cpp only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "frontend/frontend.h"

namespace glint {

bool is_identifier_char(char c);
// Whether the `size` bytes at `at` in `text` are a whole identifier, not part of a longer one.
bool is_whole_word(const std::string& text, size_t at, size_t size);

// A function definition found by scanning the (comment-free) text.
struct FunctionSpan {
  std::string name;
  std::string parameters;                  // the text between the parentheses
  uint32_t name_line = 0;                  // student line of the name
  uint32_t first_line = 0, last_line = 0;  // student lines of the body's braces
};
std::vector<FunctionSpan> find_functions(const std::string& code, uint32_t first_line);
const FunctionSpan* find_function(const std::vector<FunctionSpan>& functions, const std::string& name);

// What three.js r92 declares for a ShaderMaterial, and in which stages.
struct PreludeName {
  const char* name;
  const char* declaration;
  bool vertex, fragment;
};
const PreludeName* find_prelude_name(const std::string& name);

size_t edit_distance(const std::string& a, const std::string& b);

// The name a glslang message quotes first ("'V': undeclared identifier" -> "V").
std::string quoted_name(const std::string& message);

// Byte offset to student line, for a text whose first line is `first_line`.
uint32_t line_of_offset(const std::string& text, size_t offset, uint32_t first_line);

// One stage's text as the hints read it.
struct ShaderText {
  const std::string& code;                    // comments blanked
  const std::vector<FunctionSpan>& functions;
  Stage stage;
  int version = 100;                          // 100, or 300 for '#version 300 es'
  uint32_t version_line = 0;                  // student line of the #version directive; 0 without one
};

// The type `name` is declared with in `code` ("vec3", "sampler2D", a struct's
// name), or "" when the text declares no variable of that name; three.js's
// prelude names have their prelude type.
std::string declared_type(const std::string& code, const std::string& name);

// A close spelling of `name` among what could replace it: for a variable,
// the variables the shader declares, the prelude's names and the built-in
// variables of its stage and version; for a function, the shader's functions
// and the built-in functions and constructors of its version. "" when none.
std::string similar_variable(const std::string& name, const ShaderText& shader);
std::string similar_function(const std::string& name, const ShaderText& shader);

bool is_builtin_function(const std::string& name, int version);

// The hint for glslang's "'name': undeclared identifier" on `line`.
std::string undeclared_hint(const std::string& name, uint32_t line, const ShaderText& shader);

}  // namespace glint
