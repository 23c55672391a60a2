// glslang's info log to Diagnostics in the student's lines, hints for the
// mistakes students make, and the vertex/fragment interface (link) check.
#pragma once

#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "interp/program.h"

namespace glslang {
class TIntermediate;
}

namespace glint {

// Parses glslang's info log ("ERROR: 1:12: 'V' : undeclared identifier").
// Lines of string `student_string` are mapped to the student's file
// (line + source.first_line - 1); messages from another string say they come
// from the three.js prelude. Drops the "N compilation errors" summary.
std::vector<Diagnostic> parse_glslang_log(const std::string& info_log, const ShaderSource& source,
                                          Stage stage, int student_string);

// Adds hints, moves a diagnostic to a better line when glslang points past
// the real mistake (the unclosed `(` of `void main(`, the line missing its
// `;`), and drops the follow-on errors glslang reports on the line of an
// undeclared identifier.
void add_hints(std::vector<Diagnostic>& diagnostics, const ShaderSource& source, Stage stage);

// What WebGL's link step would reject or warn about: a varying the fragment
// shader reads but the vertex shader lacks, or declares with another type
// (errors); a varying the vertex shader writes but the fragment shader never
// declares (warning).
std::vector<Diagnostic> check_interface(const Program& vertex, const Program& fragment,
                                        const ShaderPair& sources);

// For each undeclared identifier among `diagnostics` (of `stage`, whose text
// is `source`) that the other stage, compiled as `other` from
// `other_source`, declares as a varying: a hint with the declaration to copy,
// in the other stage's type, array size and written precision.
void hint_varyings_of_other_stage(std::span<Diagnostic> diagnostics, Stage stage, const ShaderSource& source,
                                  const Program& other, const ShaderSource& other_source);

// One scalar, vector or matrix member of a struct uniform, by its path
// ("light.color"), with its precision qualifier as glslang resolved it
// ("" when it has none).
struct MemberPrecision {
  std::string path;
  std::string precision;
};
using StructUniformPrecisions = std::map<std::string, std::vector<MemberPrecision>>;

// What one parsed stage declares that program.h does not record.
struct StageQualifiers {
  StructUniformPrecisions struct_uniforms;  // member precisions of each struct uniform
  std::set<std::string> invariant;          // varyings and built-ins declared invariant
  bool invariant_all = false;               // #pragma STDGL invariant(all): every output is (§4.6.1)
  std::set<std::string> varyings;           // every varying the stage declares
};
// Whether the text (outside comments) has #pragma STDGL invariant(all).
bool has_invariant_all_pragma(const std::string& text);
StageQualifiers stage_qualifiers(const glslang::TIntermediate& intermediate);
// Link errors for struct uniforms whose members' precisions differ between
// the stages (GLSL ES 1.00 §4.5.3) and for mismatched invariance (§4.6.4).
std::vector<Diagnostic> check_stage_qualifiers(const StageQualifiers& vertex, const StageQualifiers& fragment,
                                               const Program& fragment_program, const ShaderPair& sources);

// Text helpers shared by source.cpp, diagnostics.cpp, hints.cpp and
// interface_check.cpp. A "student line" is a line of the student's file
// (a page's line for a script block). Columns count Unicode characters,
// 1-based, so a Japanese character before a token counts once.

// The text of one student line, without its newline; on the first line of a
// script block the part before the shader is replaced by spaces so columns
// stay the page's. "" when the line is outside the shader.
std::string student_line_text(const ShaderSource& source, uint32_t line);
// Number of the last student line of the shader.
uint32_t last_student_line(const ShaderSource& source);
// `text` with every byte inside a // or /* */ comment replaced by a space
// (newlines kept), so searches for code never match inside comments.
std::string blank_comments(const std::string& text);
// 1-based column (in characters) of byte `byte` of `line`.
uint32_t column_of_byte(const std::string& line, size_t byte);
// Byte offset of 1-based character column `column` in `line` (clamped to its size).
size_t byte_of_column(const std::string& line, uint32_t column);

}  // namespace glint
