// Function checks: call one GLSL function of a student's shader (e.g.
// PhongReflection(C, L, N, V)) on many sampled inputs, by compiling a wrapper
// around the student's own code and running it through the Executor in
// batches of kBatchLanes lanes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tools/grade/assignment.h"
#include "frontend/frontend.h"

namespace glint::grade {

struct FunctionSample {
  std::vector<float> values;  // the arguments' components, in order
  std::string label;          // e.g. "grazing light (N·L = 0)"; empty for random samples
};

// Deterministic samples: the extreme cases first, then random ones from a fixed seed.
std::vector<FunctionSample> function_samples(const Check& check);

struct FunctionRun {
  bool ran = false;
  std::string failure;                      // why it could not run (compile error, missing function, …)
  std::vector<std::array<float, 4>> results;  // one per sample; unused components 0
};

// Runs `check.function` of `pair` on every sample. Never throws for bad student code.
FunctionRun run_function(const ShaderPair& pair, const Check& check, const std::vector<FunctionSample>& samples,
                         uint64_t step_budget);

// "(1, 0.5, 0)" for the argument values of one sample, by the check's argument names.
std::string describe_sample(const Check& check, const FunctionSample& sample);

}  // namespace glint::grade
