// glint render --show and --map: the frame of a GLSL expression (or of a
// map of the run) as an image with its legend, and its statistics.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/show/show_image.h"

namespace glint {

struct ShowOptions {
  std::vector<std::string> expressions;  // --show, one panel each
  std::vector<std::string> maps;         // --map, one panel each
  uint32_t line = 0;                     // --at: the student's line; 0 the end of main
  std::string stage = "fragment";        // --stage
  std::string range;                     // --range LO,HI; empty: the frame's min and max
  std::string colormap = "viridis";
  bool no_legend = false;
  bool grid = false;  // --grid: panels in rows of about the square root of their count
  bool requested() const { return !expressions.empty() || !maps.empty(); }
};

struct ShowPanel {
  std::string title;  // the expression, or "map NAME"
  std::string type;   // the GLSL type shown, or the map's unit
  ShowRange range;
  ShowStatistics statistics;
  std::vector<std::string> notes;  // what the panel cannot vouch for
};

struct ShowResult {
  RgbaImage image;
  std::vector<ShowPanel> panels;
};

// Draws every requested panel, one observed run each. Throws UsageError
// (bad option, expression or line) or ShaderFailure.
ShowResult run_show(const LoadedScene& loaded, const SceneOptions& scene, const ShowOptions& options);

// "N: vec3 over 2500 fragments, range -1 to 1 (given), 0 NaN, 0 Inf", a line a panel.
std::string show_summary(const ShowResult& result);
nlohmann::json show_json(const ShowResult& result);

}  // namespace glint
