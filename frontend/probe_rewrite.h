// Rewriting a student's fragment shader so that a GL driver hands back one
// intermediate value: `glint diff --first-divergence` probes the driver's
// value of a variable right after a statement. Works on the text (comments
// and preprocessor lines skipped), so the driver sees the student's own
// statements, in the student's own lines.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "frontend/edited_text.h"

namespace glint {

// The globals the probe stores into and counts the statement's executions
// in; the caller declares them (kProbeDeclaration) ahead of the student's text.
inline constexpr const char* kProbeVariable = "glint_probe_value";
inline constexpr const char* kProbeExecutions = "glint_probe_executions";
inline constexpr const char* kProbeDeclaration = "highp vec4 glint_probe_value;\nhighp int glint_probe_executions;\n";

struct ProbePoint {
  // Where the statement starts in `text` (1-based), as glint's trace gives
  // it; line 0 probes at the start of main, before any statement (inputs).
  uint32_t line = 0, column = 0;
  std::string capture;  // a vec4 GLSL expression, valid right after the statement
  // Which execution of the statement to store after (1 is the first); 0
  // stores after every one, so the last stays.
  uint32_t execution = 0;
  std::string output = "gl_FragColor";  // or "gl_FragData[0]", whichever the shader writes
  // Stores right before main's closing brace instead of after `line` (which
  // must then be 0): the value at the end of main, with main's locals in scope.
  bool at_end_of_main = false;
  // Leaves `discard` as it is: for glint's own run, which reports discarded
  // fragments itself; a driver needs it turned into return to write the pixel.
  bool keep_discard = false;
  // Statements the new main runs first, before the student's main (e.g. to
  // give a varying the probe may leave unwritten a value).
  std::string prologue;
};

// A statement the text rewrite cannot probe (a loop header, a compound
// statement, no main). what() is one line.
class ProbeRewriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The student's fragment text with main renamed, the capture stored right
// after the statement (braces added around a brace-less if/else/loop body),
// `discard` in main turned into `return` so the pixel is still written, and
// a new main that runs the student's and writes the capture to gl_FragColor.
std::string rewrite_for_probe(const std::string& text, const ProbePoint& point);
// The same rewrite made on a text being edited, its edits recorded, so
// that positions can be read back in the student's text.
void rewrite_for_probe(EditedText& text, const ProbePoint& point);

}  // namespace glint
