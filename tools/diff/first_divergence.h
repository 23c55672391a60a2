// glint diff --first-divergence: follows the worst pixel back to the first
// statement of its fragment shader where the interpreter's value departs
// from the driver's. The driver's values come from re-drawing the pixel's
// mesh with the shader rewritten (frontend/probe_rewrite.h) to write one
// variable, right after one execution of one statement, into a float colour
// target; the statements' executions are compared in execution order, so
// the first value that differs is the one reported.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/invocation/invocation.h"
#include "tools/scene/scene_input.h"
#include "interp/executor.h"
#include "runtime/compare.h"
#include "tools/diff/divergence_search.h"
#include "runtime/reference/probe_draw.h"

namespace glint {

struct FirstDivergenceOptions {
  bool enabled = false;
  DivergenceTolerance tolerance;
  std::string pixel;  // "X,Y" (image coordinates, top left); empty: the worst pixel
  // Values compared one by one before the search bisects the rest.
  size_t linear_probes = 256;
  // A test hook: the traced re-run uses this float model ("fp32", "fp64",
  // "mediump-fp16"), so that glint departs from the driver on purpose.
  std::string float_model;
};

// Adds --first-divergence and its tuning options to a subcommand.

// A value both sides can produce: one variable (or a column or element of
// one) right after one execution of one statement for the pixel.
struct ProbeCandidate {
  std::string name;          // as GLSL names it there: "n", "lights[1].color", "m[2]", "gl_FragColor"
  SourceLocation where;      // the statement, in the student's file lines
  uint32_t text_line = 0, text_column = 0;  // the same in the shader's text; line 0: an input, read at main's start
  std::string capture;       // the vec4 GLSL expression the probe stores
  int components = 0;        // 1..4 of the capture that hold the value
  uint32_t execution = 0;    // which execution of the statement (1 is the first); 0 for an input
  uint32_t executions = 0;   // how many times the pixel executed the statement
  float glint[4] = {0, 0, 0, 0};
};

// The fragment a pixel shows in glint's draw, with its trace's candidates.
struct TracedPixel {
  bool shaded = false;       // false: glint's image shows no fragment there
  size_t mesh = 0;
  const CompiledMaterial* material = nullptr;
  const Program* program = nullptr;
  std::vector<ProbeCandidate> inputs;      // varyings and gl_FragCoord at main's start
  std::vector<ProbeCandidate> statements;  // one per statement execution and variable, in execution order
};

// Draws the scene with a probe at image pixel (x, y) and traces the visible
// fragment. `execution`, when given, replaces the draw's options for the
// traced re-run (a FloatModel, as a deliberate divergence). Throws UsageError.
TracedPixel trace_pixel_candidates(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel,
                                   const std::optional<ExecutionOptions>& execution = std::nullopt);

// Draws the pixel's mesh alone with the candidate probed, and reads (x, y).
// Throws ReferenceError (driver) or ProbeRewriteError (no place for the probe).
std::vector<float> driver_probe_value(FloatReferenceDriver& driver, const LoadedScene& loaded,
                                      const SceneOptions& scene, const TracedPixel& pixel,
                                      const ProbeCandidate& candidate, int x, int y);

struct DivergenceValue {
  ProbeCandidate candidate;
  std::vector<float> driver;
};

struct FirstDivergenceResult {
  // "images_agree", "no_shading_difference", "not_shaded", "found",
  // "shader_agrees" (every probed value agrees), "failed".
  std::string status;
  std::string message;  // one line saying what was found
  int x = -1, y = -1;
  size_t mesh = 0;
  std::string file;
  std::vector<std::string> source_lines;  // the fragment shader's text, for the caret display
  uint32_t first_line = 1;                // file line of source_lines[0]
  std::optional<DivergenceValue> divergent, previous;
  std::vector<DivergenceValue> inputs;    // every input, with the driver's value (empty when unavailable)
  std::vector<bool> inputs_agree;
  size_t statements = 0;                  // candidates searched over
  int probes = 0;                         // driver draws
  bool exhaustive = true;                 // every value before the one found was compared
  std::vector<std::string> skipped;       // candidates that could not be probed, and why
};

// The whole analysis for `glint diff`: picks the pixel (the worst one of
// `frame` unless options.pixel says), traces it and searches it against
// the named driver. Throws UsageError for a bad option; every other failure
// becomes the result's status.
FirstDivergenceResult find_first_divergence(const LoadedScene& loaded, const SceneOptions& scene,
                                            const std::string& driver, const FrameComparison& frame,
                                            const FirstDivergenceOptions& options);

// {status, message, pixel: {x, y}, mesh, stage: "fragment",
//  statement: null | {name, components, glint: [..], driver: [..], file, line, column, source_line,
//                     execution, executions},
//  previous_agreeing: null | the same, inputs: [the same without file/line, plus agrees],
//  statements, probes, exhaustive, skipped: [..]}; NaN and infinities as
//  runtime/json_number.h spells them.
nlohmann::json first_divergence_json(const FirstDivergenceResult& result);
void print_first_divergence(std::ostream& out, const FirstDivergenceResult& result);

}  // namespace glint
