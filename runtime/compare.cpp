// Frame and vertex-output comparison, on the quantized images both sides
// end up as.
#include "runtime/compare.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace glint {

int VertexOutputTable::offset_of(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(offsets[i]);
  return -1;
}

void PixelBox::add(int x, int y) {
  if (empty()) {
    min_x = max_x = x;
    min_y = max_y = y;
    return;
  }
  min_x = std::min(min_x, x);
  max_x = std::max(max_x, x);
  min_y = std::min(min_y, y);
  max_y = std::max(max_y, y);
}

namespace {

void check_frame(const Framebuffer& frame, const char* side) {
  const size_t pixels = static_cast<size_t>(std::max(frame.width, 0)) * static_cast<size_t>(std::max(frame.height, 0));
  if (frame.color.size() != pixels * 4 || frame.covered.size() != pixels)
    throw std::invalid_argument(std::string("the ") + side + " frame's arrays do not match its " +
                                std::to_string(frame.width) + "x" + std::to_string(frame.height) + " size");
}

// Sums kept while walking one set of pixels.
class ShadingAccumulator {
 public:
  explicit ShadingAccumulator(int tolerance) : tolerance_(tolerance) {}

  void add(int x, int y, const uint8_t* glint, const uint8_t* reference) {
    int largest = 0;
    for (int channel = 0; channel < 4; ++channel) {
      const int difference = std::abs(int{glint[channel]} - int{reference[channel]});
      largest = std::max(largest, difference);
      sum_ += difference;
      sum_of_squares_ += static_cast<double>(difference) * difference;
    }
    ++statistics_.pixels;
    if (largest > 1) ++statistics_.above_1;
    if (largest > 2) ++statistics_.above_2;
    if (largest <= tolerance_) ++statistics_.within_tolerance;
    if (largest > statistics_.max_difference || statistics_.worst_x < 0) {
      statistics_.max_difference = largest;
      statistics_.worst_x = x;
      statistics_.worst_y = y;
      std::memcpy(statistics_.worst_glint.rgba, glint, 4);
      std::memcpy(statistics_.worst_reference.rgba, reference, 4);
    }
  }

  ShadingStatistics finish() {
    if (statistics_.pixels == 0) {
      statistics_.psnr = std::numeric_limits<double>::infinity();
      return statistics_;
    }
    const double channels = static_cast<double>(statistics_.pixels) * 4.0;
    statistics_.mean_difference = sum_ / channels;
    statistics_.rmse = std::sqrt(sum_of_squares_ / channels);
    statistics_.psnr = statistics_.rmse == 0 ? std::numeric_limits<double>::infinity()
                                             : 20.0 * std::log10(255.0 / statistics_.rmse);
    statistics_.within_fraction = static_cast<double>(statistics_.within_tolerance) / statistics_.pixels;
    return statistics_;
  }

 private:
  int tolerance_;
  double sum_ = 0, sum_of_squares_ = 0;
  ShadingStatistics statistics_;
};

// 1 where both sides cover the pixel.
std::vector<uint8_t> both_covered(const Framebuffer& glint, const Framebuffer& reference) {
  std::vector<uint8_t> both(glint.covered.size());
  for (size_t p = 0; p < both.size(); ++p) both[p] = glint.covered[p] && reference.covered[p];
  return both;
}

bool interior(const std::vector<uint8_t>& both, int width, int height, int x, int y) {
  if (x < 1 || y < 1 || x + 1 >= width || y + 1 >= height) return false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (!both[static_cast<size_t>(y + dy) * width + (x + dx)]) return false;
  return true;
}

// The ordered integer image of a float: adjacent floats map to adjacent
// integers, and -0 to the same integer as +0.
int64_t ordered_bits(float value) {
  int32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits >= 0 ? int64_t{bits} : -(int64_t{bits} & 0x7fffffff);
}

}  // namespace

FrameComparison compare_frames(const Framebuffer& glint, const Framebuffer& reference, int tolerance) {
  check_frame(glint, "glint");
  check_frame(reference, "reference");
  if (glint.width != reference.width || glint.height != reference.height)
    throw std::invalid_argument("the frames differ in size: " + std::to_string(glint.width) + "x" +
                                std::to_string(glint.height) + " against " + std::to_string(reference.width) + "x" +
                                std::to_string(reference.height));
  FrameComparison result;
  result.width = glint.width;
  result.height = glint.height;
  result.shading.tolerance = tolerance;
  const std::vector<uint8_t> glint_bytes = glint.rgba8();
  const std::vector<uint8_t> reference_bytes = reference.rgba8();
  const std::vector<uint8_t> both = both_covered(glint, reference);

  CoverageComparison& coverage = result.coverage;
  ShadingAccumulator all(tolerance), away_from_edges(tolerance);
  for (int y = 0; y < glint.height; ++y) {
    for (int x = 0; x < glint.width; ++x) {
      const size_t p = static_cast<size_t>(y) * glint.width + x;
      const bool in_glint = glint.covered[p] != 0, in_reference = reference.covered[p] != 0;
      coverage.covered_glint += in_glint;
      coverage.covered_reference += in_reference;
      if (in_glint || in_reference) ++coverage.covered_either;
      if (in_glint != in_reference) {
        (in_glint ? coverage.only_glint : coverage.only_reference) += 1;
        coverage.mismatch_box.add(x, y);
        continue;
      }
      if (!in_glint) continue;
      ++coverage.covered_both;
      all.add(x, y, &glint_bytes[p * 4], &reference_bytes[p * 4]);
      if (interior(both, glint.width, glint.height, x, y))
        away_from_edges.add(x, y, &glint_bytes[p * 4], &reference_bytes[p * 4]);
    }
  }
  if (coverage.covered_either > 0)
    coverage.mismatch_fraction =
        static_cast<double>(coverage.only_glint + coverage.only_reference) / coverage.covered_either;
  result.shading.both = all.finish();
  result.shading.interior = away_from_edges.finish();
  return result;
}

std::vector<uint8_t> heat_map(const Framebuffer& glint, const Framebuffer& reference, int gain) {
  check_frame(glint, "glint");
  check_frame(reference, "reference");
  if (glint.width != reference.width || glint.height != reference.height)
    throw std::invalid_argument("the frames differ in size");
  const std::vector<uint8_t> glint_bytes = glint.rgba8();
  const std::vector<uint8_t> reference_bytes = reference.rgba8();
  std::vector<uint8_t> image(glint_bytes.size(), 0);
  for (size_t p = 0; p < glint.covered.size(); ++p) {
    uint8_t* out = &image[p * 4];
    out[3] = 255;
    const bool in_glint = glint.covered[p] != 0, in_reference = reference.covered[p] != 0;
    if (in_glint != in_reference) {
      out[0] = 255, out[1] = 0, out[2] = 255;
      continue;
    }
    if (!in_glint) continue;
    int largest = 0;
    for (int channel = 0; channel < 4; ++channel)
      largest = std::max(largest, std::abs(int{glint_bytes[p * 4 + channel]} - int{reference_bytes[p * 4 + channel]}));
    if (largest == 0) {
      out[0] = out[1] = out[2] = 40;
      continue;
    }
    // Four equal legs: blue, blue to green, green to yellow, yellow to red.
    const double t = std::min(1.0, static_cast<double>(largest) * gain / 255.0);
    const double leg = t * 4.0;
    double r = 0, g = 0, b = 0;
    if (leg < 1) {
      b = 0.4 + 0.6 * leg;
    } else if (leg < 2) {
      b = 2 - leg, g = leg - 1;
    } else if (leg < 3) {
      g = 1, r = leg - 2;
    } else {
      r = 1, g = 4 - leg;
    }
    out[0] = static_cast<uint8_t>(std::lround(r * 255));
    out[1] = static_cast<uint8_t>(std::lround(g * 255));
    out[2] = static_cast<uint8_t>(std::lround(b * 255));
  }
  return image;
}

uint64_t ulp_distance(float a, float b) {
  constexpr uint64_t kLargest = std::numeric_limits<uint64_t>::max();
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0 : kLargest;
  if (std::isinf(a) || std::isinf(b)) return a == b ? 0 : kLargest;
  const int64_t difference = ordered_bits(a) - ordered_bits(b);
  return static_cast<uint64_t>(difference < 0 ? -difference : difference);
}

VertexComparison compare_vertex_outputs(const VertexOutputTable& glint, const VertexOutputTable& reference,
                                        const std::vector<uint8_t>& compared) {
  VertexComparison result;
  const uint32_t vertex_count = std::min(glint.vertex_count, reference.vertex_count);
  auto table_holds = [](const VertexOutputTable& table, uint32_t vertex) {
    return (static_cast<size_t>(vertex) + 1) * table.floats_per_vertex <= table.values.size();
  };
  std::vector<uint32_t> vertices;
  for (uint32_t vertex = 0; vertex < vertex_count; ++vertex) {
    if (!compared.empty() && (vertex >= compared.size() || !compared[vertex])) continue;
    if (!table_holds(glint, vertex) || !table_holds(reference, vertex)) continue;
    vertices.push_back(vertex);
  }
  result.vertices = static_cast<uint32_t>(vertices.size());

  for (size_t i = 0; i < reference.names.size(); ++i) {
    const std::string& name = reference.names[i];
    const int glint_offset = glint.offset_of(name);
    size_t glint_index = 0;
    while (glint_index < glint.names.size() && glint.names[glint_index] != name) ++glint_index;
    if (glint_offset < 0 || glint.sizes[glint_index] != reference.sizes[i]) {
      result.only_reference.push_back(name);
      continue;
    }
    VertexOutputDifference difference;
    difference.name = name;
    difference.components = reference.sizes[i];
    difference.vertices = result.vertices;
    bool first = true;
    for (uint32_t vertex : vertices) {
      const float* ours = glint.vertex(vertex) + glint_offset;
      const float* theirs = reference.vertex(vertex) + reference.offsets[i];
      for (uint32_t c = 0; c < difference.components; ++c) {
        // NaN against a number is infinitely far; NaN against NaN agrees.
        double absolute = std::fabs(double{ours[c]} - double{theirs[c]});
        if (std::isnan(ours[c]) || std::isnan(theirs[c]))
          absolute = std::isnan(ours[c]) && std::isnan(theirs[c]) ? 0.0 : std::numeric_limits<double>::infinity();
        else if (std::isinf(ours[c]) && ours[c] == theirs[c])
          absolute = 0.0;
        if (first || absolute > difference.max_absolute) {
          difference.max_absolute = absolute;
          difference.absolute_vertex = vertex;
          difference.absolute_component = c;
          difference.glint_value = ours[c];
          difference.reference_value = theirs[c];
        }
        const uint64_t ulp = ulp_distance(ours[c], theirs[c]);
        if (first || ulp > difference.max_ulp) {
          difference.max_ulp = ulp;
          difference.ulp_vertex = vertex;
          difference.ulp_component = c;
        }
        first = false;
      }
    }
    result.outputs.push_back(difference);
  }
  for (const std::string& name : glint.names)
    if (reference.offset_of(name) < 0) result.only_glint.push_back(name);
  return result;
}

bool within_thresholds(const FrameComparison& comparison, const DiffThresholds& thresholds) {
  return comparison.shading.interior.within_fraction >= thresholds.min_interior_within &&
         comparison.coverage.mismatch_fraction <= thresholds.max_coverage_mismatch;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : (values[middle - 1] + values[middle]) / 2.0;
}

}  // namespace glint
