// glint render --show's encoding of a value as a colour, documented in
// --help and the README: scalars through a colormap over a range, vectors'
// components as R, G, B (and A) over a range, bools white and black, and
// one stated colour each for NaN, +Inf, -Inf, fragments that never reached
// the statement or whose value read a variable their path never assigned,
// and discarded fragments. Also the legend and the panels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/scene/canvas.h"
#include "tools/show/show_frame.h"

namespace glint {

enum class Colormap : uint8_t { Viridis, Gray, Diverging };

inline constexpr Color kNanColor{255, 0, 255};             // magenta
inline constexpr Color kPositiveInfinityColor{255, 0, 0};  // red
inline constexpr Color kNegativeInfinityColor{0, 0, 255};  // blue
inline constexpr Color kNotReachedColor{128, 128, 128};    // grey
inline constexpr Color kNotAssignedColor{176, 176, 176};   // light grey: read a variable its path never assigned
inline constexpr Color kDiscardedColor{255, 160, 0};       // orange

// A number as legends and summaries print it, to `digits` significant digits.
std::string number_text(double value, int digits = 4);

// Throws UsageError for an unknown name.
Colormap parse_colormap(const std::string& name);
// The colour of t in [0, 1] (clamped).
Color colormap_color(Colormap colormap, double t);

struct ShowRange {
  double low = 0, high = 1;
};

// Parses "LO,HI" (LO < HI); throws UsageError naming `option`.
ShowRange parse_show_range(const std::string& text, const std::string& option);
// The frame's own range: its finite min and max (a span of 1 around a constant).
ShowRange frame_range(const ShowStatistics& statistics);

// An RGBA image, rows top first.
struct RgbaImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;
};

// The frame's colours, one pixel per pixel; the background stays black.
RgbaImage encode_show_frame(const ShowFrame& frame, const ShowRange& range, Colormap colormap);

// What a legend holds: a heading, lines of text, a colour bar over a range
// (HI at the top), and swatches with their names.
struct Legend {
  std::vector<std::string> lines;  // the first is the heading
  bool bar = false;
  Colormap colormap = Colormap::Viridis;
  ShowRange range;
  std::vector<std::pair<Color, std::string>> swatches;
};
RgbaImage with_legend(const RgbaImage& image, const Legend& legend);

// The --show legend: the colour bar with its range for a scalar, the range
// and its meaning for a vector, and the special colours.
Legend show_legend(const ShowFrame& frame, const ShowRange& range, Colormap colormap);

// Panels side by side (or `columns` to a row), each under its title.
RgbaImage panels(const std::vector<RgbaImage>& images, const std::vector<std::string>& titles, int columns);

}  // namespace glint
