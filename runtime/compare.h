// Comparison of two renderings of one scene (glint's and a reference
// driver's): coverage, shading, vertex outputs, and a heat map. Pure
// functions over frames and output tables; nothing here draws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/framebuffer.h"

namespace glint {

// Pixels in image coordinates: origin at the top-left, y grows downwards.
struct PixelBox {
  int min_x = 0, min_y = 0, max_x = -1, max_y = -1;  // inclusive; empty when max < min
  bool empty() const { return max_x < min_x || max_y < min_y; }
  void add(int x, int y);
};

struct CoverageComparison {
  uint64_t covered_glint = 0, covered_reference = 0;
  uint64_t covered_either = 0, covered_both = 0;
  uint64_t only_glint = 0, only_reference = 0;
  PixelBox mismatch_box;          // every pixel only one side covered
  double mismatch_fraction = 0;   // (only_glint + only_reference) / covered_either; 0 when nothing is covered
};

struct PixelColor {
  uint8_t rgba[4] = {0, 0, 0, 0};
};

// Statistics over a set of pixels both sides covered. Differences are in
// 8-bit levels (0..255) of the quantized images, per channel, RGBA.
struct ShadingStatistics {
  uint64_t pixels = 0;
  int max_difference = 0;       // largest channel difference of any pixel
  double mean_difference = 0;   // mean over every channel of every pixel
  double rmse = 0;              // root mean square over every channel of every pixel
  double psnr = 0;              // 20 log10(255 / rmse) dB; infinity when rmse is 0
  uint64_t above_1 = 0;         // pixels whose largest channel difference exceeds 1 level
  uint64_t above_2 = 0;         // … exceeds 2 levels
  uint64_t within_tolerance = 0;  // pixels whose largest channel difference is <= the tolerance
  double within_fraction = 1;     // within_tolerance / pixels; 1 when there are no pixels
  // The pixel with the largest difference (first in row order on ties).
  int worst_x = -1, worst_y = -1;
  PixelColor worst_glint, worst_reference;
};

struct ShadingComparison {
  int tolerance = 2;            // levels counted as agreeing, for within_*
  ShadingStatistics both;       // every pixel both sides covered
  // Pixels whose 3x3 neighbourhood is covered on both sides (pixels on the
  // image border never are): away from edges, where rasterization rules
  // cannot differ, so only the shading counts.
  ShadingStatistics interior;
};

struct FrameComparison {
  int width = 0, height = 0;
  CoverageComparison coverage;
  ShadingComparison shading;
};

// Compares two frames of the same size on their 8-bit images (what a PNG
// holds and what a driver reads back). Throws std::invalid_argument when the
// sizes differ or a frame's arrays do not match its size.
FrameComparison compare_frames(const Framebuffer& glint, const Framebuffer& reference, int tolerance = 2);

// Heat map as 8-bit RGBA, top row first. Pixels both sides cover show their
// largest channel difference times `gain` on a black-blue-green-yellow-red
// ramp (identical pixels dark grey, so the shape stays visible); pixels only
// one side covers are magenta; pixels neither covers are black.
std::vector<uint8_t> heat_map(const Framebuffer& glint, const Framebuffer& reference, int gain = 32);

// Distance between two floats in units in the last place: how many float32
// values lie between them (0 when equal, +0 and -0 included). NaN against
// anything but NaN, and infinities against finite values, count as the
// largest distance.
uint64_t ulp_distance(float a, float b);

// Every vertex's gl_Position and varyings, one vertex after another: what a
// driver's transform feedback wrote, or what glint's vertex stage computed.
struct VertexOutputTable {
  std::vector<std::string> names;  // "gl_Position", then each captured varying ("v", "colors[1]", …)
  std::vector<uint32_t> offsets;   // first float of names[i] within one vertex
  std::vector<uint32_t> sizes;     // floats of names[i] (a mat3 takes 9, column-major)
  uint32_t floats_per_vertex = 0;
  uint32_t vertex_count = 0;       // the geometry's vertex_count: each unique vertex once
  std::vector<float> values;       // vertex_count * floats_per_vertex

  const float* vertex(uint32_t index) const { return values.data() + static_cast<size_t>(index) * floats_per_vertex; }
  // Offset of a name, or -1 when it was not captured.
  int offset_of(const std::string& name) const;
};

struct VertexOutputDifference {
  std::string name;            // "gl_Position", a varying, or an array element "colors[1]"
  uint32_t components = 0;
  uint32_t vertices = 0;       // vertices compared
  double max_absolute = 0;     // largest |glint - reference| of any component
  uint32_t absolute_vertex = 0, absolute_component = 0;
  float glint_value = 0, reference_value = 0;  // at absolute_vertex/absolute_component
  uint64_t max_ulp = 0;
  uint32_t ulp_vertex = 0, ulp_component = 0;
};

struct VertexComparison {
  std::vector<VertexOutputDifference> outputs;  // in the reference's order
  std::vector<std::string> only_glint, only_reference;  // outputs one side lacks or sizes that differ
  uint32_t vertices = 0;                        // vertices compared
};

// Compares vertex outputs by name. `compared` marks the vertices to compare
// (glint shades only those the draw uses); empty means all. A vertex index
// past either table is skipped.
VertexComparison compare_vertex_outputs(const VertexOutputTable& glint, const VertexOutputTable& reference,
                                        const std::vector<uint8_t>& compared = {});

// Acceptance thresholds (issue 4): fractions, not percentages.
struct DiffThresholds {
  double min_interior_within = 0.9995;  // interior pixels within tolerance
  double max_coverage_mismatch = 0.0005;  // of covered pixels
};

bool within_thresholds(const FrameComparison& comparison, const DiffThresholds& thresholds);

// Median of a non-empty list (the mean of the middle two for an even count); 0 when empty.
double median(std::vector<double> values);

}  // namespace glint
