// glint render --map: images of the run itself rather than of a value:
// ub (where a non-finite value was first produced, by kind and op), cost
// (instructions per fragment), branch:LINE (which way the if went),
// hits:LINE (fragments that reached the line, by how often) and overdraw
// (fragments per pixel), each with its legend.
#pragma once

#include <cstdint>
#include <string>

#include "tools/show/show_frame.h"
#include "tools/show/show_image.h"

namespace glint {

struct ShowMapRequest {
  std::string name;   // "ub", "cost", "branch", "hits", "overdraw"
  uint32_t line = 0;  // branch and hits: the student's line
};

// Parses "ub", "cost", "branch:LINE", "hits:LINE" or "overdraw"; throws UsageError.
ShowMapRequest parse_show_map(const std::string& text);

struct ShowMapImage {
  RgbaImage image;
  Legend legend;
  ShowStatistics statistics;  // of the counted quantity, over the fragments that have one
  std::string unit;           // what is counted
};

// Draws the map (one observed run). Throws ShowExpressionError or ShaderFailure.
ShowMapImage draw_show_map(const LoadedScene& loaded, const SceneOptions& scene, const ShowMapRequest& request);

// The colours of --map branch.
inline constexpr Color kBranchThenColor{60, 200, 90}, kBranchElseColor{60, 120, 230}, kBranchBothColor{240, 200, 40};

}  // namespace glint
