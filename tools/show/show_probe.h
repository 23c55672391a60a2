// glint render --show: the student's fragment shader rewritten so that one
// run of the draw leaves, in every fragment's registers, the value of a
// GLSL expression at the end of a statement (frontend/probe_rewrite.h), and
// the number of times the fragment reached it. Both glint and a driver run
// the same text.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/scene/scene_input.h"

namespace glint {

// The GLSL type of the shown expression, as the encoding needs it.
enum class ShowKind : uint8_t { Scalar, Vector, Bool };

struct ShowType {
  ShowKind kind = ShowKind::Scalar;
  int components = 1;  // 1 for scalars and bools, 2..4 for vectors
  std::string glsl;    // "float", "vec3", "bool", ...
};

// An expression or line the probe cannot show, named in the student's file
// and line: exit code 1, as for a shader that does not compile.
class ShowExpressionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ShowRequest {
  std::string expression;  // anything the debugger's print accepts in scope there
  uint32_t line = 0;       // the student's line; 0: the end of main
  // Vertex: the expression is evaluated in the vertex shader and handed to
  // the fragment shader as a varying, interpolated as every varying is.
  Stage stage = Stage::Fragment;
};

// One material's fragment shader with the probe in, compiled by glint.
struct ShowProbe {
  ShowType type;
  std::string text;  // the fragment text with the probe, to compile after the material's prelude
  CompiledPair programs;
  uint32_t value_register = kNoRegister;       // glint_probe_value, 4 floats
  uint32_t executions_register = kNoRegister;  // glint_probe_executions, an int
  // Whether some path may store a value computed from a variable it never
  // assigned (interp/defined_values.h); only then is the run watched for it.
  bool may_read_unassigned = false;
  // --stage vertex: whether some path of the vertex shader may hand on a
  // value computed from a variable it never assigned. glint does not follow
  // that per vertex, so the frame says it may show leftovers.
  bool vertex_may_read_unassigned = false;
};

// Builds and compiles the probe for `material`. Throws ShowExpressionError
// naming the student's file and line when the expression does not compile
// there or LINE holds no statement the probe can follow.
ShowProbe make_show_probe(const CompiledMaterial& material, const ShowRequest& request);

// The probe of --map branch:LINE: the condition of the `if` on the
// student's line `line` passed through a function that records, in the
// probe's value, x = 1 when it was ever true and y = 1 when ever false.
ShowProbe make_branch_probe(const CompiledMaterial& material, uint32_t line);

// The fragment text that stores `capture` (a vec4 GLSL expression over the
// scope at the request's point) into gl_FragColor, with `discard` turned
// into return, and the declarations it needs: what a driver draws for a
// shown expression. Throws ShowExpressionError as make_show_probe does.
std::string driver_probe_text(const CompiledMaterial& material, const ShowRequest& request, const std::string& capture);

}  // namespace glint
