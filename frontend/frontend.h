// frontend/: shader sources (files, HTML pages, three.js materials) to
// checked Programs, with diagnostics in the student's own line numbers.
// It includes interp/ (for the IR) and glslang, which no other folder may.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "interp/program.h"

namespace glint {

// One shader's text and where it came from. `first_line` is the line of the
// file on which `text` begins (a script block's lines are the page's lines).
struct ShaderSource {
  std::string file;        // as the user named it, e.g. "phong.html" or "shader.vert"
  std::string text;        // the shader as written (BOM and CRLF already normalized)
  uint32_t first_line = 1;
  uint32_t first_column = 1;  // column of text[0] on first_line
  std::string id;          // script id, when from a page

  bool operator==(const ShaderSource&) const = default;
};

struct ShaderPair {
  ShaderSource vertex, fragment;

  bool operator==(const ShaderPair&) const = default;
};

struct Diagnostic {
  enum class Severity { Error, Warning, Note };
  Severity severity = Severity::Error;
  std::string file;
  uint32_t line = 0, column = 0;  // the student's; 0 when the whole shader is meant
  std::string message;
  std::string hint;               // what to change; empty when there is nothing to add
  std::string source_line;        // the offending line, for the caret display
};

// "file:line:col: error: message", then the source line with a caret, then "hint: …".
std::string format_diagnostic(const Diagnostic& diagnostic);

// Thrown when input cannot be read at all (missing file, no script blocks,
// ambiguous page); `what()` is one line. Exit code 2.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a .vert/.frag file.
ShaderSource load_shader_file(const std::string& path);
// "page.html" or "page.html#vertId,fragId". With no ids the page must hold
// exactly one vertex and one fragment block; otherwise the error lists the ids.
ShaderPair load_page(const std::string& page_with_ids);
// One script block of a page by its id; the error lists the ids when none matches.
ShaderSource load_page_block(const std::string& page, const std::string& id);

struct MaterialOptions {
  bool raw = false;            // RawShaderMaterial: no prelude
  bool vertex_colors = false;  // adds #define USE_COLOR and attribute vec3 color
};

// The #version directive a shader starts with (after blanks and comments),
// which must stay the first thing a compiler reads; version 0 when there is none.
struct VersionDirective {
  int version = 0;
  size_t line_length = 0;  // through the end of its line, newline included
};
VersionDirective find_version_directive(const std::string& text);

struct CompiledPair {
  Program vertex, fragment;
  std::vector<Diagnostic> diagnostics;  // errors and warnings, in the student's lines
  bool ok() const;                      // no error diagnostics
  // Wall time of both stages: glslang's parse, check and link, and the lowering to IR.
  double parse_ms = 0, lowering_ms = 0;
};

// Parses, type-checks (glslang, ES 100 unless the source says #version 300 es),
// lowers both stages and checks their interface against each other.
CompiledPair compile_pair(const ShaderPair& sources, const MaterialOptions& options);

// The version of the glslang glint is linked with, e.g. "12.0.0".
std::string glslang_version();

// One parameter of a user function as the student declared it.
struct FunctionParameter {
  std::string qualifier;  // "in", "out", "inout" or "const in"
  std::string type;       // "vec3", "float", a struct's name; arrays as "float[4]"
  std::string name;       // "" for an unnamed parameter
};

// A call inside a function body: a user function, or a built-in by its GLSL name.
struct FunctionCall {
  std::string name;  // "pow", "dot", "PhongReflection", ...
  uint32_t line = 0;  // the student's line
};

// A global the function reads (directly or through the functions it calls).
struct GlobalRead {
  std::string name;
  std::string storage;  // "uniform", "attribute", "varying" or "global"
};

// One user function definition (prototypes are not definitions), from glslang's AST.
struct FunctionDefinition {
  std::string name, return_type;
  std::vector<FunctionParameter> parameters;
  uint32_t line = 0;                      // the student's line of the name
  uint32_t first_line = 0, last_line = 0;  // the student's lines from the return type to the closing brace
  size_t begin = 0, end = 0;              // that range as bytes [begin, end) of the source's text
  size_t name_offset = 0;                 // byte of the name in the source's text
  std::vector<FunctionCall> calls;        // in the order the AST holds them
  std::vector<GlobalRead> globals;        // each name once
  // "vec3 PhongReflection(vec3 C, const in vec3 L)", as declared (qualifier "in" left out).
  std::string signature() const;
};

struct FunctionListing {
  std::vector<FunctionDefinition> functions;  // in the order of the text
  std::string error;                          // "" when glslang found no error in the stage
};

// The user functions `source` defines as `stage` (with the prelude `options`
// says), comments, line breaks and overloads as the student wrote them.
// After a compile error, the functions glslang read up to its first error of
// syntax (all of them when there is none).
FunctionListing list_functions(const ShaderSource& source, Stage stage, const MaterialOptions& options);

struct RenamedMain {
  std::string text;   // the source's text with main's name replaced; every line kept
  std::string error;  // "" when main was found
};

// `source`'s text with its main() definition renamed to `name`, found
// through glslang, so comments and line breaks anywhere in the definition do
// not hide it (and a main in a comment is never renamed).
RenamedMain rename_main(const ShaderSource& source, Stage stage, const MaterialOptions& options,
                        const std::string& name);

// A variable in scope where the debugger stopped, for compile_expression.
struct ScopeVariable {
  std::string name;
  Type type;
};

// One expression compiled for the debugger: a Program whose uniforms are
// the scope's variables (bind their values by name) and whose value lands in
// `result_registers`, one per scalar in the layout of `type`.
struct CompiledExpression {
  Program program;
  Type type;
  std::vector<uint32_t> result_registers;
  std::string error;  // glslang's (or the lowering's) message when it does not compile
  bool ok() const { return error.empty(); }
};

// Compiles a GLSL ES 1.00 expression over `scope` as a tiny `stage` shader,
// with glslang and the same lowering as compile_pair; the built-ins of the
// stage (gl_FragCoord, gl_Position, ...) may be named too.
CompiledExpression compile_expression(const std::string& expression, Stage stage,
                                      const std::vector<ScopeVariable>& scope);

}  // namespace glint
