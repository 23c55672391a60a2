// glint diff: draws one scene with the interpreter and with a Mesa driver,
// and compares vertex outputs, coverage and shading. May include
// tools/invocation/, tools/scene/ and below.
//
// --json prints one object with these fields (differences in 8-bit levels,
// fractions in 0..1, coordinates in image pixels with the origin top-left):
//   scene, width, height, driver, renderer, tolerance, pass
//   thresholds {min_interior_within, max_coverage_mismatch}
//   coverage {glint, reference, either, both, only_glint, only_reference,
//             mismatch_fraction, mismatch_box: null | {min_x, min_y, max_x, max_y}}
//   shading, interior: {pixels, max_difference, mean_difference, rmse,
//             psnr (null when the images agree exactly), above_1, above_2,
//             within_tolerance, within_fraction,
//             worst: null | {x, y, glint: [r,g,b,a], reference: [r,g,b,a],
//                     command: the glint debug command that opens it}}
//   vertices: [{mesh, name, captured, vertices, only_glint: [..], only_reference: [..],
//             outputs: [{name, components, max_absolute, absolute_vertex,
//                        absolute_component, glint, reference, max_ulp,
//                        ulp_vertex, ulp_component}]}]
//     (max_absolute is the string "inf" when one side is NaN and the other
//     not; vertex indices are the geometry's, components within the output)
//   timing {frames, glint: {parse_compile_ms, parse_ms, lowering_ms, frame_ms}, reference: {setup_ms, frame_ms}}
//     (parse_compile_ms is the whole load: scene, text, glslang and lowering)
//     glint's frame_ms is render() (uniforms, every stage) per frame; the
//     reference's setup_ms is GL compile, link, upload, capture, the JIT
//     warm-up draw and the read-back of the first frame, and its frame_ms
//     the draw calls and glFinish alone. Both frame times are medians.
//   heatmap (path or null), warnings [..]
//   first_divergence (only with --first-divergence): see tools/diff/first_divergence.h
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/compare.h"
#include "tools/diff/first_divergence.h"
#include "tools/scene/scene_input.h"

namespace glint {

struct MeshVertexComparison {
  size_t mesh = 0;
  std::string name;
  bool captured = false;  // the driver gave its transform-feedback outputs
  VertexComparison comparison;
};

struct Timing {
  int frames = 0;
  double glint_parse_compile_ms = 0, glint_frame_ms = 0;
  double glint_parse_ms = 0, glint_lowering_ms = 0;  // parts of parse_compile: glslang, and the lowering to IR
  double reference_setup_ms = 0, reference_frame_ms = 0;
};

struct DiffReport {
  std::string scene, driver, renderer, heatmap;
  FrameComparison frame;
  DiffThresholds thresholds;
  bool pass = false;
  std::vector<MeshVertexComparison> vertices;
  Timing timing;
  std::vector<std::string> warnings;
};

struct FrameDiffOptions {
  std::string driver = "llvmpipe";
  std::string heatmap;  // PNG to write, or empty
  int frames = 5;
  int tolerance = 2;
  double min_interior_within_percent = 99.95;
  double max_coverage_mismatch_percent = 0.05;
  FirstDivergenceOptions first_divergence;
};

struct FrameDiff {
  DiffReport report;
  std::optional<FirstDivergenceResult> divergence;
};

// Draws the scene `options.frames` times on each side and compares them.
// `load_ms` is what loading and compiling took. Throws ShaderFailure when a
// shader stops or the driver refuses the scene.
FrameDiff run_frame_diff(const LoadedScene& loaded, const SceneOptions& scene, const FrameDiffOptions& options,
                         double load_ms);

std::string format_frame_diff_text(const FrameDiff& diff, const SceneOptions& scene);
nlohmann::json format_frame_diff_json(const FrameDiff& diff, const SceneOptions& scene);

// Runs glint's vertex stage over one mesh of the scene, keeping every output
// the vertex shader writes, laid out as transform feedback captures them.
struct GlintVertexOutputs {
  VertexOutputTable table;        // gl_Position, then every written varying, arrays element by element
  std::vector<uint8_t> shaded;    // per geometry vertex: 1 when the draw used (so glint shaded) it
  ExecutionError error;           // a batch stopped early (step budget)
};
GlintVertexOutputs glint_vertex_outputs(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh);

}  // namespace glint
