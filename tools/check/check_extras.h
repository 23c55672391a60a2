// glint check --precision-report and --explain.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/scene/scene_input.h"

namespace glint {

// Draws the scene with mediump as fp16, highp as fp32, and fp64, and measures
// each frame's colour against the fp64 one (8-bit levels) and its draw time.
// Rows: {"model", "max_levels", "mean_levels", "pixels_over", "threshold", "milliseconds", "stopped"}; with
// --stress, a row per model for each stress case too, with its "case".
nlohmann::json precision_report(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                                const RenderOptions& options, double threshold);

// What the run left out: attributes not read (not generated), varyings not
// read (not interpolated), built-in uniforms not read (not computed), student
// and prelude functions never called (dropped), and fragments early depth
// testing skipped, from the Programs and the render's statistics.
struct Explanation {
  std::vector<std::string> lines;
  nlohmann::json json;
};
Explanation explain_run(const LoadedScene& loaded, const RenderStatistics& statistics);

}  // namespace glint
