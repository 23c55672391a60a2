// The chart of error against run time that glint diff --modes and glint
// check --precision-report --precision-plot draw, as an RGBA image.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace glint {

struct PlotPoint {
  std::string label;   // e.g. "fp32", "llvmpipe"
  double time_ms = 0;  // x: median frame time
  double error = 0;    // y: error in 8-bit levels (log axis; 0 sits on its floor)
};

// A chart of error (log y) against frame time (x), one labelled marker per
// point, as 8-bit RGBA rows top first; sets width and height.
std::vector<uint8_t> draw_error_plot(const std::vector<PlotPoint>& points, const std::string& title,
                                     const std::string& x_label, const std::string& y_label, int& width, int& height);

}  // namespace glint
