// Frame and vertex-output comparison on small hand-made frames and tables.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "runtime/compare.h"

namespace glint {
namespace {

// A width x height frame, nothing covered, black.
Framebuffer blank(int width, int height) {
  Framebuffer frame;
  frame.width = width;
  frame.height = height;
  frame.color.assign(static_cast<size_t>(width) * height * 4, 0.0f);
  for (size_t p = 0; p < frame.color.size(); p += 4) frame.color[p + 3] = 1.0f;
  frame.depth.assign(static_cast<size_t>(width) * height, 1.0f);
  frame.covered.assign(static_cast<size_t>(width) * height, 0);
  return frame;
}

// Covers the rectangle [x0, x1] x [y0, y1] with one 8-bit colour.
void fill(Framebuffer& frame, int x0, int y0, int x1, int y1, int red, int green, int blue) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const size_t p = static_cast<size_t>(y) * frame.width + x;
      frame.covered[p] = 1;
      frame.color[p * 4 + 0] = red / 255.0f;
      frame.color[p * 4 + 1] = green / 255.0f;
      frame.color[p * 4 + 2] = blue / 255.0f;
    }
}

void set_red(Framebuffer& frame, int x, int y, int red) {
  frame.color[(static_cast<size_t>(y) * frame.width + x) * 4] = red / 255.0f;
}

TEST(Compare, IdenticalFramesAgreeEverywhere) {
  Framebuffer a = blank(8, 8);
  fill(a, 1, 1, 6, 6, 200, 100, 50);
  FrameComparison result = compare_frames(a, a);
  EXPECT_EQ(result.coverage.covered_both, 36u);
  EXPECT_EQ(result.coverage.covered_either, 36u);
  EXPECT_EQ(result.coverage.only_glint + result.coverage.only_reference, 0u);
  EXPECT_TRUE(result.coverage.mismatch_box.empty());
  EXPECT_EQ(result.coverage.mismatch_fraction, 0.0);
  EXPECT_EQ(result.shading.both.pixels, 36u);
  EXPECT_EQ(result.shading.both.max_difference, 0);
  EXPECT_EQ(result.shading.both.rmse, 0.0);
  EXPECT_TRUE(std::isinf(result.shading.both.psnr));
  EXPECT_EQ(result.shading.both.within_fraction, 1.0);
  // Interior: the 4x4 block whose 3x3 neighbourhoods stay inside the square.
  EXPECT_EQ(result.shading.interior.pixels, 16u);
  EXPECT_TRUE(within_thresholds(result, DiffThresholds{}));
}

TEST(Compare, CoverageMismatchCountsBoxAndFraction) {
  Framebuffer glint = blank(10, 10), reference = blank(10, 10);
  fill(glint, 0, 0, 4, 4, 255, 255, 255);      // 25 pixels
  fill(reference, 0, 0, 4, 3, 255, 255, 255);  // 20: row 4 only in glint
  fill(reference, 9, 9, 9, 9, 255, 255, 255);  // one only in the reference
  FrameComparison result = compare_frames(glint, reference);
  EXPECT_EQ(result.coverage.covered_glint, 25u);
  EXPECT_EQ(result.coverage.covered_reference, 21u);
  EXPECT_EQ(result.coverage.only_glint, 5u);
  EXPECT_EQ(result.coverage.only_reference, 1u);
  EXPECT_EQ(result.coverage.covered_either, 26u);
  EXPECT_EQ(result.coverage.covered_both, 20u);
  EXPECT_DOUBLE_EQ(result.coverage.mismatch_fraction, 6.0 / 26.0);
  EXPECT_EQ(result.coverage.mismatch_box.min_x, 0);
  EXPECT_EQ(result.coverage.mismatch_box.min_y, 4);
  EXPECT_EQ(result.coverage.mismatch_box.max_x, 9);
  EXPECT_EQ(result.coverage.mismatch_box.max_y, 9);
  EXPECT_FALSE(within_thresholds(result, DiffThresholds{}));
}

TEST(Compare, ShadingStatisticsAndWorstPixel) {
  Framebuffer glint = blank(6, 6), reference = blank(6, 6);
  fill(glint, 0, 0, 5, 5, 100, 100, 100);
  fill(reference, 0, 0, 5, 5, 100, 100, 100);
  set_red(reference, 1, 2, 102);  // 2 levels: within the default tolerance
  set_red(reference, 4, 3, 97);   // 3 levels: outside, and the worst
  FrameComparison result = compare_frames(glint, reference);
  const ShadingStatistics& both = result.shading.both;
  EXPECT_EQ(both.pixels, 36u);
  EXPECT_EQ(both.max_difference, 3);
  EXPECT_EQ(both.worst_x, 4);
  EXPECT_EQ(both.worst_y, 3);
  EXPECT_EQ(both.worst_glint.rgba[0], 100);
  EXPECT_EQ(both.worst_reference.rgba[0], 97);
  EXPECT_EQ(both.above_1, 2u);
  EXPECT_EQ(both.above_2, 1u);
  EXPECT_EQ(both.within_tolerance, 35u);
  EXPECT_DOUBLE_EQ(both.mean_difference, 5.0 / (36 * 4));
  EXPECT_DOUBLE_EQ(both.rmse, std::sqrt(13.0 / (36 * 4)));
  EXPECT_DOUBLE_EQ(both.psnr, 20.0 * std::log10(255.0 / both.rmse));
  // Interior pixels are x, y in 1..4: both changed pixels are among the 16.
  EXPECT_EQ(result.shading.interior.pixels, 16u);
  EXPECT_EQ(result.shading.interior.within_tolerance, 15u);
  EXPECT_FALSE(within_thresholds(result, DiffThresholds{}));
  DiffThresholds loose;
  loose.min_interior_within = 0.9;
  EXPECT_TRUE(within_thresholds(result, loose));
  // A wider tolerance lets the 3-level pixel agree.
  EXPECT_EQ(compare_frames(glint, reference, 3).shading.interior.within_fraction, 1.0);
}

TEST(Compare, EdgePixelsAreNotInterior) {
  Framebuffer glint = blank(7, 7), reference = blank(7, 7);
  fill(glint, 1, 1, 5, 5, 50, 50, 50);
  fill(reference, 1, 1, 5, 5, 50, 50, 50);
  set_red(reference, 1, 3, 150);  // on the square's edge
  FrameComparison result = compare_frames(glint, reference);
  EXPECT_EQ(result.shading.both.max_difference, 100);
  EXPECT_EQ(result.shading.interior.pixels, 9u);
  EXPECT_EQ(result.shading.interior.max_difference, 0);
  EXPECT_EQ(result.shading.interior.within_fraction, 1.0);
  // One side's missing pixel takes the interior status of its neighbours.
  reference.covered[3 * 7 + 3] = 0;
  FrameComparison holed = compare_frames(glint, reference);
  EXPECT_EQ(holed.shading.interior.pixels, 0u);
  EXPECT_EQ(holed.coverage.only_glint, 1u);
}

TEST(Compare, QuantizesBeforeComparing) {
  Framebuffer glint = blank(1, 1), reference = blank(1, 1);
  fill(glint, 0, 0, 0, 0, 0, 0, 0);
  fill(reference, 0, 0, 0, 0, 0, 0, 0);
  glint.color[0] = 10.4f / 255.0f;  // rounds to level 10
  reference.color[0] = 10.0f / 255.0f;
  EXPECT_EQ(compare_frames(glint, reference).shading.both.max_difference, 0);
  glint.color[0] = 10.6f / 255.0f;  // rounds to level 11
  EXPECT_EQ(compare_frames(glint, reference).shading.both.max_difference, 1);
}

TEST(Compare, RejectsFramesOfDifferentSizes) {
  EXPECT_THROW(compare_frames(blank(4, 4), blank(4, 5)), std::invalid_argument);
  Framebuffer broken = blank(4, 4);
  broken.covered.pop_back();
  EXPECT_THROW(compare_frames(broken, blank(4, 4)), std::invalid_argument);
  EXPECT_THROW(heat_map(blank(2, 2), blank(3, 2)), std::invalid_argument);
}

TEST(Compare, HeatMapColours) {
  Framebuffer glint = blank(4, 1), reference = blank(4, 1);
  fill(glint, 0, 0, 2, 0, 100, 100, 100);
  fill(reference, 0, 0, 1, 0, 100, 100, 100);
  fill(reference, 3, 0, 3, 0, 100, 100, 100);
  set_red(reference, 1, 0, 108);  // 8 levels x 32 saturates the ramp: red
  std::vector<uint8_t> image = heat_map(glint, reference);
  ASSERT_EQ(image.size(), 16u);
  // Identical: dark grey. Saturated: red. One side only: magenta, both ways.
  EXPECT_EQ(image[0], image[1]);
  EXPECT_GT(image[0], 0);
  EXPECT_LT(image[0], 100);
  EXPECT_EQ(image[4], 255);
  EXPECT_EQ(image[5], 0);
  EXPECT_EQ(image[6], 0);
  for (int pixel : {2, 3}) {
    EXPECT_EQ(image[pixel * 4 + 0], 255) << pixel;
    EXPECT_EQ(image[pixel * 4 + 1], 0) << pixel;
    EXPECT_EQ(image[pixel * 4 + 2], 255) << pixel;
  }
  for (int pixel = 0; pixel < 4; ++pixel) EXPECT_EQ(image[pixel * 4 + 3], 255);
  // A one-level difference is on the cool end: more blue than red.
  set_red(reference, 1, 0, 101);
  image = heat_map(glint, reference);
  EXPECT_GT(image[6], image[4]);
}

TEST(Compare, UlpDistance) {
  EXPECT_EQ(ulp_distance(1.0f, 1.0f), 0u);
  EXPECT_EQ(ulp_distance(0.0f, -0.0f), 0u);
  EXPECT_EQ(ulp_distance(1.0f, std::nextafter(1.0f, 2.0f)), 1u);
  EXPECT_EQ(ulp_distance(std::nextafter(1.0f, 2.0f), 1.0f), 1u);
  const float tiny = std::numeric_limits<float>::denorm_min();
  EXPECT_EQ(ulp_distance(tiny, -tiny), 2u);
  EXPECT_EQ(ulp_distance(1.0f, 2.0f), 1u << 23);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(ulp_distance(nan, nan), 0u);
  EXPECT_EQ(ulp_distance(nan, 1.0f), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(ulp_distance(inf, inf), 0u);
  EXPECT_EQ(ulp_distance(inf, 1.0f), std::numeric_limits<uint64_t>::max());
}

VertexOutputTable table(std::vector<std::string> names, std::vector<uint32_t> sizes, uint32_t vertices,
                             std::vector<float> values) {
  VertexOutputTable outputs;
  outputs.names = std::move(names);
  outputs.sizes = std::move(sizes);
  for (uint32_t size : outputs.sizes) {
    outputs.offsets.push_back(outputs.floats_per_vertex);
    outputs.floats_per_vertex += size;
  }
  outputs.vertex_count = vertices;
  outputs.values = std::move(values);
  return outputs;
}

TEST(Compare, VertexOutputsMatchedByNameWhateverTheOrder) {
  // glint holds v then gl_Position; the driver gl_Position then v.
  VertexOutputTable glint = table({"v", "gl_Position"}, {2, 4}, 3,
                                       {0.5f, 0.25f, 0, 0, 0, 1,  //
                                        1.0f, 2.0f, 1, 1, 0, 1,   //
                                        3.0f, 4.0f, 2, 2, 0, 1});
  VertexOutputTable reference = table({"gl_Position", "v", "extra"}, {4, 2, 1}, 3,
                                           {0, 0, 0, 1, 0.5f, 0.25f, 9,  //
                                            1, 1, 0, 1, 1.0f, 2.5f, 9,   //
                                            2, 2, 0.001f, 1, 3.0f, 4.0f, 9});
  VertexComparison result = compare_vertex_outputs(glint, reference);
  EXPECT_EQ(result.vertices, 3u);
  ASSERT_EQ(result.outputs.size(), 2u);
  const VertexOutputDifference& position = result.outputs[0];
  EXPECT_EQ(position.name, "gl_Position");
  EXPECT_EQ(position.components, 4u);
  EXPECT_NEAR(position.max_absolute, 0.001, 1e-9);
  EXPECT_EQ(position.absolute_vertex, 2u);
  EXPECT_EQ(position.absolute_component, 2u);
  EXPECT_EQ(position.ulp_vertex, 2u);
  EXPECT_EQ(position.ulp_component, 2u);
  EXPECT_EQ(position.max_ulp, ulp_distance(0.0f, 0.001f));
  const VertexOutputDifference& v = result.outputs[1];
  EXPECT_EQ(v.name, "v");
  EXPECT_DOUBLE_EQ(v.max_absolute, 0.5);
  EXPECT_EQ(v.absolute_vertex, 1u);
  EXPECT_EQ(v.absolute_component, 1u);
  EXPECT_EQ(v.glint_value, 2.0f);
  EXPECT_EQ(v.reference_value, 2.5f);
  EXPECT_EQ(v.max_ulp, ulp_distance(2.0f, 2.5f));
  ASSERT_EQ(result.only_reference.size(), 1u);
  EXPECT_EQ(result.only_reference[0], "extra");
  EXPECT_TRUE(result.only_glint.empty());
}

TEST(Compare, VertexOutputsSkipVerticesNotCompared) {
  VertexOutputTable glint = table({"gl_Position"}, {4}, 2, {0, 0, 0, 1, 0, 0, 0, 0});
  VertexOutputTable reference = table({"gl_Position"}, {4}, 2, {0, 0, 0, 1, 5, 5, 5, 5});
  EXPECT_DOUBLE_EQ(compare_vertex_outputs(glint, reference).outputs[0].max_absolute, 5.0);
  VertexComparison only_first = compare_vertex_outputs(glint, reference, {1, 0});
  EXPECT_EQ(only_first.vertices, 1u);
  EXPECT_EQ(only_first.outputs[0].max_absolute, 0.0);
  EXPECT_EQ(only_first.outputs[0].max_ulp, 0u);
  // A size mismatch is reported rather than compared component by component.
  VertexOutputTable short_glint = table({"gl_Position"}, {3}, 2, {0, 0, 0, 0, 0, 0});
  VertexComparison mismatched = compare_vertex_outputs(short_glint, reference);
  EXPECT_TRUE(mismatched.outputs.empty());
  ASSERT_EQ(mismatched.only_reference.size(), 1u);
}

TEST(Compare, NanAgainstANumberIsTheLargestDifference) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  VertexOutputTable glint = table({"v"}, {1}, 2, {1.0f, nan});
  VertexOutputTable reference = table({"v"}, {1}, 2, {1.0f, 3.0f});
  VertexComparison result = compare_vertex_outputs(glint, reference);
  ASSERT_EQ(result.outputs.size(), 1u);
  EXPECT_TRUE(std::isinf(result.outputs[0].max_absolute));
  EXPECT_EQ(result.outputs[0].absolute_vertex, 1u);
  EXPECT_EQ(result.outputs[0].max_ulp, std::numeric_limits<uint64_t>::max());
}

TEST(Compare, Median) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({3.0}), 3.0);
  EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(median({4.0, 1.0, 2.0, 8.0}), 3.0);
}

}  // namespace
}  // namespace glint
