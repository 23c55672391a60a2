// Judging a student's reflection function: the variant of the lecture's
// models that fits what it returned, and feedback that names the term and
// the vector that differ ("your specular uses R·L where the lecture uses
// R·V (line 41)"); whether its coefficients are the hint's; and, for toon
// shading, whether its response is quantized into flat bands.
#pragma once

#include <string>
#include <vector>

#include "runtime/framebuffer.h"
#include "tools/grade/assignment.h"
#include "tools/grade/function_check.h"
#include "tools/grade/reflection_models.h"

namespace glint::grade {

struct ReflectionAnalysis {
  bool ran = false;
  std::string failure;                 // why the function could not be judged
  ReflectionFunction function;
  std::vector<ShadingPoint> points;
  FunctionRun run;
  std::vector<VariantFit> fits;        // best first
  double tolerance = 2e-3;
  // The best fit of each accepted model (over its accepted variants).
  const VariantFit* best_of(const std::string& model) const;
  // The best fit of a model's variants, mistakes included: the student's own coefficients.
  const VariantFit* closest_of(const std::string& model) const;
};

// Finds the task's reflection function, calls it on the shading points and
// fits every variant the task could be confused with.
ReflectionAnalysis analyse_reflection(const ShaderPair& pair, const Task& task, double tolerance, uint64_t step_budget);

struct Verdict {
  bool passed = false;
  double fraction = 0;  // of the check's points
  std::string text;
};

// The reflection check: the function is one of the task's models.
Verdict judge_reflection(const ReflectionAnalysis& analysis, const Task& task);

// The hint's coefficients, from the function's fit, or `image_fits` (model, coefficients) when there is none.
Verdict judge_coefficients(const ReflectionAnalysis& analysis, const Task& task,
                           const std::vector<std::pair<std::string, Coefficients>>& image_fits);

// Quantization of a response (luminances along a sweep, or binned over an
// image): jumps between bands and flat bands.
struct Quantization {
  bool varies = false;  // the response changes at all
  int bands = 1;        // flat or not, separated by jumps
  double flat = 0;      // fraction of the sweep with no change at all
};
Quantization quantization_of(const std::vector<double>& response);

// The toon check from the function's two sweeps.
Verdict judge_toon_function(const ShaderPair& pair, const ReflectionFunction& function, uint64_t step_budget);
// The toon check from an image: its luminance against N·L per pixel (`terms`' first channel).
Verdict judge_toon_image(const Framebuffer& student, const Framebuffer& terms);
// Whether the image's brightness follows N·L (rank correlation over the object).
Verdict judge_follows_diffuse(const Framebuffer& student, const Framebuffer& terms);

}  // namespace glint::grade
