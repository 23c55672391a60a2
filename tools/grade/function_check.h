// Calling one GLSL function of a student's shader on many inputs: a wrapper
// around the student's own code (main renamed through the frontend) whose
// main returns the function's value, run through the Executor in batches.
// Functions that read varyings or uniforms (V computed inside from
// point_position, L from light_position) get them set to one consistent
// point: the student's own vertex shader run on a vertex built from the
// inputs, with identity matrices, so every accepted convention agrees.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "tools/grade/assignment.h"
#include "tools/grade/reflection_models.h"

namespace glint::grade {

// A function of the student's that a check calls, and what each parameter is.
struct ReflectionFunction {
  bool found = false;
  std::string failure;  // why none was found or it cannot be called
  Stage stage = Stage::Fragment;
  const ShaderSource* source = nullptr;  // the pair's shader that defines it
  FunctionDefinition definition;
  std::vector<char> roles;  // per parameter: 'C', 'L', 'N', 'V' or 'H'
  uint32_t call_line = 0;   // where main calls it (0 when main does not)
  bool called = false;      // main calls it (directly or through another function)
  // No such function (or only one main never calls): main computes the colour itself, and the
  // "function" of a point is what both shaders draw there; `definition` is the fragment main.
  bool whole_shader = false;
};

// The function a reflection check grades: the first of `names` (globs,
// case and one typo forgiven) that main calls; else the vec3 function of
// three or four vec3 parameters that main calls; else the whole shaders.
// Parameters map to C, L, N, V by their names, else in the lecture's order.
ReflectionFunction find_reflection_function(const ShaderPair& pair, const std::vector<std::string>& names);

// The lecture's role a name says: 'C' (colour), 'L', 'N', 'V', 'H', or 0.
char role_by_name(const std::string& name);

struct FunctionRun {
  bool ran = false;
  std::string failure;                       // why it could not run (compile error, stopped, …)
  std::vector<glm::dvec3> results;           // one per point
  std::vector<std::string> undefined;        // glint check's findings where a result is NaN or Inf: "file:line: …"
};

// Calls `function` at each point. Never throws for bad student code.
FunctionRun run_reflection_function(const ShaderPair& pair, const ReflectionFunction& function,
                                    const std::vector<ShadingPoint>& points, uint64_t step_budget);

// The generic function check of an assignment: `check.function` with the
// check's arguments, compared with the same function of a reference.
struct FunctionSample {
  std::vector<float> values;  // the arguments' components, in order
  std::string label;          // e.g. "grazing light (N·L = 0)"; empty for random samples
};
std::vector<FunctionSample> function_samples(const Check& check);

struct GenericRun {
  bool ran = false;
  std::string failure;
  std::vector<std::array<float, 4>> results;  // one per sample; unused components 0
  std::vector<std::string> undefined;
};
GenericRun run_function(const ShaderPair& pair, const Check& check, const std::vector<FunctionSample>& samples,
                        uint64_t step_budget);

// "(1, 0.5, 0)" for the argument values of one sample, by the check's argument names.
std::string describe_sample(const Check& check, const FunctionSample& sample);
// "C = (1, 1, 1), L = (0.71, 0, 0.71), …" for a shading point.
std::string describe_point(const ShadingPoint& point);
// "(0.5, 0.25, 1)"; NaN and infinities spelled as such, never "-nan".
std::string vector_text(const double* values, int components);

}  // namespace glint::grade
