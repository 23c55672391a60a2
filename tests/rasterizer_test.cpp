// Triangle setup and rasterization: the fill convention, snapping, facing,
// quads and plane equations, without running any shader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "runtime/pipeline/line_setup.h"
#include "runtime/pipeline/point_setup.h"
#include "runtime/pipeline/rasterizer.h"
#include "runtime/pipeline/triangle_setup.h"

namespace glint {
namespace {

// Counts how often each GL window pixel is covered, and checks each quad;
// with `spans`, it takes rows' spans as the fragment stage does.
class CountingSink : public QuadSink {
 public:
  CountingSink(int width, int height, bool spans = false)
      : width_(width), height_(height), spans_(spans), hits_(width * height, 0) {}

  bool takes_spans() const override { return spans_; }
  void span(int row, int first_column, int last_column) override {
    EXPECT_LE(first_column, last_column) << "an empty span was emitted";
    const int y = height_ - 1 - row;
    for (int x = first_column; x <= last_column; ++x) {
      ASSERT_TRUE(x >= 0 && x < width_ && y >= 0 && y < height_) << "covered pixel outside: " << x << "," << y;
      ++hits_[y * width_ + x];
    }
  }

  void quad(const Quad& quad) override {
    ++quads_;
    EXPECT_NE(quad.coverage, 0) << "a quad without covered pixels was emitted";
    for (int lane = 0; lane < 4; ++lane) {
      if ((quad.coverage & (1u << lane)) == 0) continue;
      const int x = quad_lane_x(quad, lane), y = quad_lane_y(quad, lane);
      ASSERT_TRUE(x >= 0 && x < width_ && y >= 0 && y < height_) << "covered pixel outside: " << x << "," << y;
      ++hits_[y * width_ + x];
    }
  }
  int hits(int x, int y) const { return hits_[y * width_ + x]; }
  int total() const {
    int sum = 0;
    for (int h : hits_) sum += h;
    return sum;
  }
  int quads() const { return quads_; }

 private:
  int width_, height_;
  bool spans_;
  std::vector<int> hits_;
  int quads_ = 0;
};

// A window vertex from GL window coordinates (y up).
WindowVertex gl_window(float x, float y, int height, float z = 0.5f) {
  WindowVertex vertex;
  vertex.x = x;
  vertex.y = static_cast<float>(height) - y;
  vertex.z = z;
  vertex.inverse_w = 1.0f;
  return vertex;
}

const FaceState kNoCulling{false, false};

// Sets up and rasterizes one triangle; returns its setup outcome.
SetupOutcome draw(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c, int width, int height,
                  CountingSink& sink, const FaceState& faces = kNoCulling, SetupTriangle* out = nullptr) {
  TriangleSetup setup(width, height, 0);
  SetupTriangle triangle;
  const SetupOutcome outcome = setup.setup(a, b, c, faces, triangle);
  if (outcome == SetupOutcome::Drawn) rasterize_triangle(triangle, height, PixelRegion{0, width - 1, 0, height - 1}, sink);
  if (out != nullptr) *out = triangle;
  return outcome;
}

TEST(Rasterizer, TwoTrianglesSharingTheDiagonalCoverEveryPixelOnce) {
  for (const auto& size : {glm::ivec2(37, 23), glm::ivec2(16, 16), glm::ivec2(1, 1), glm::ivec2(5, 64)}) {
    const int width = size.x, height = size.y;
    Viewport viewport{width, height};
    const WindowVertex corners[4] = {
        viewport.to_window({-1, -1, 0, 1}, true), viewport.to_window({1, -1, 0, 1}, true),
        viewport.to_window({1, 1, 0, 1}, true), viewport.to_window({-1, 1, 0, 1}, true)};
    CountingSink sink(width, height);
    EXPECT_EQ(draw(corners[0], corners[1], corners[2], width, height, sink), SetupOutcome::Drawn);
    EXPECT_EQ(draw(corners[0], corners[2], corners[3], width, height, sink), SetupOutcome::Drawn);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) ASSERT_EQ(sink.hits(x, y), 1) << width << "x" << height << " at " << x << "," << y;
    }
  }
}

TEST(Rasterizer, FansThroughPixelCentresCoverEveryPixelOnce) {
  // Interior points on pixel centres, half pixels and random places make
  // edges run exactly through sample points, where only the fill
  // convention decides.
  const int width = 29, height = 18;
  std::mt19937 random(12345);
  std::uniform_real_distribution<float> unit(0.05f, 0.95f);
  std::vector<glm::vec2> centres = {{10.5f, 7.5f}, {10.0f, 7.0f}, {14.5f, 9.0f}, {3.5f, 15.5f}};
  for (int i = 0; i < 20; ++i) centres.push_back({unit(random) * width, unit(random) * height});
  for (const glm::vec2& centre : centres) {
    const glm::vec2 corners[4] = {{0, 0}, {float(width), 0}, {float(width), float(height)}, {0, float(height)}};
    CountingSink sink(width, height);
    for (int k = 0; k < 4; ++k) {
      const glm::vec2& a = corners[k];
      const glm::vec2& b = corners[(k + 1) % 4];
      draw(gl_window(centre.x, centre.y, height), gl_window(a.x, a.y, height), gl_window(b.x, b.y, height), width,
           height, sink);
    }
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        ASSERT_EQ(sink.hits(x, y), 1) << "centre " << centre.x << "," << centre.y << " pixel " << x << "," << y;
      }
    }
  }
}

TEST(Rasterizer, HalfPixelRectangleKeepsLeftAndBottomEdges) {
  // Edges at x = 2.5, 7.5 and y = 3.5, 9.5 pass through pixel centres. Mesa
  // (llvmpipe with bottom_edge_rule for a y-flipped window framebuffer)
  // keeps the left and the bottom edge in GL window coordinates.
  const int width = 16, height = 16;
  for (bool clockwise : {false, true}) {
    CountingSink sink(width, height);
    const WindowVertex p00 = gl_window(2.5f, 3.5f, height), p10 = gl_window(7.5f, 3.5f, height);
    const WindowVertex p11 = gl_window(7.5f, 9.5f, height), p01 = gl_window(2.5f, 9.5f, height);
    if (clockwise) {
      draw(p00, p11, p10, width, height, sink);
      draw(p00, p01, p11, width, height, sink);
    } else {
      draw(p00, p10, p11, width, height, sink);
      draw(p00, p11, p01, width, height, sink);
    }
    EXPECT_EQ(sink.total(), 5 * 6);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const bool expected = x >= 2 && x <= 6 && y >= 3 && y <= 8;
        ASSERT_EQ(sink.hits(x, y), expected ? 1 : 0) << "pixel " << x << "," << y << (clockwise ? " (cw)" : "");
      }
    }
  }
}

TEST(Rasterizer, QuadLanesAreGlWindowPixels) {
  // A tiny triangle around the centre of pixel (5, 6) only.
  const int width = 12, height = 10;
  CountingSink sink(width, height);
  class Recorder : public QuadSink {
   public:
    void quad(const Quad& quad) override { quads.push_back(quad); }
    std::vector<Quad> quads;
  } recorder;
  TriangleSetup setup(width, height, 0);
  SetupTriangle triangle;
  ASSERT_EQ(setup.setup(gl_window(5.2f, 6.2f, height), gl_window(5.8f, 6.2f, height), gl_window(5.5f, 6.9f, height),
                        kNoCulling, triangle),
            SetupOutcome::Drawn);
  EXPECT_EQ(rasterize_triangle(triangle, height, {0, width - 1, 0, height - 1}, recorder), 1u);
  ASSERT_EQ(recorder.quads.size(), 1u);
  EXPECT_EQ(recorder.quads[0].x, 4);
  EXPECT_EQ(recorder.quads[0].y, 6);
  EXPECT_EQ(recorder.quads[0].coverage, 1u << 1);  // lane 1 = (x+1, y)

  // On an odd height, quads pair rows counted from the top, so the bottom
  // GL row is the upper row of a quad whose lower row is y = -1.
  const int odd_height = 7;
  TriangleSetup odd_setup(width, odd_height, 0);
  recorder.quads.clear();
  ASSERT_EQ(odd_setup.setup(gl_window(2.2f, 0.2f, odd_height), gl_window(2.8f, 0.2f, odd_height),
                            gl_window(2.5f, 0.9f, odd_height), kNoCulling, triangle),
            SetupOutcome::Drawn);
  rasterize_triangle(triangle, odd_height, {0, width - 1, 0, odd_height - 1}, recorder);
  ASSERT_EQ(recorder.quads.size(), 1u);
  EXPECT_EQ(recorder.quads[0].y, -1);
  EXPECT_EQ(recorder.quads[0].coverage, 1u << 2);  // lane 2 = (x, y+1) = (2, 0)
}

TEST(Rasterizer, ScissorIsTheFramebuffer) {
  // A triangle reaching far outside covers exactly the pixels inside.
  const int width = 8, height = 6;
  CountingSink sink(width, height);
  draw(gl_window(-50, -50, height), gl_window(100, -50, height), gl_window(-50, 100, height), width, height, sink);
  EXPECT_EQ(sink.total(), width * height);
}

// The rasterizer solves each row's span from the edge functions; here every
// pixel of random triangles, some huge, thin or off screen, and random
// scissor regions is tested against the edge functions directly.
TEST(Rasterizer, CoverageIsExactlyWhereAllEdgeFunctionsArePositive) {
  constexpr int kWidth = 97, kHeight = 83;
  std::mt19937 random(20261216);
  std::uniform_real_distribution<float> near_coordinate(-20.0f, 117.0f);
  std::uniform_real_distribution<float> far_coordinate(-3000.0f, 3000.0f);
  std::uniform_int_distribution<int> column(0, kWidth - 1), row(0, kHeight - 1);
  // Triangles a few pixels wide, as a finely tessellated mesh makes them,
  // whose rows are tested column by column rather than solved.
  std::uniform_real_distribution<float> small_offset(-4.0f, 4.0f);
  TriangleSetup setup(kWidth, kHeight, 0);
  int drawn = 0, small_drawn = 0;
  for (int trial = 0; trial < 4500; ++trial) {
    const bool far = trial % 5 == 0;
    const bool small = trial % 3 == 1 && !far;
    const float centre_x = near_coordinate(random), centre_y = near_coordinate(random);
    WindowVertex corners[3];
    for (WindowVertex& corner : corners) {
      corner.x = small ? centre_x + small_offset(random) : far ? far_coordinate(random) : near_coordinate(random);
      corner.y = small ? centre_y + small_offset(random) : far ? far_coordinate(random) : near_coordinate(random);
      corner.z = 0.5f;
      corner.inverse_w = 1.0f;
    }
    if (trial % 7 == 0) corners[2].y = corners[0].y;  // a horizontal edge
    if (trial % 11 == 0) corners[2].x = corners[1].x;  // a vertical edge
    SetupTriangle triangle;
    if (setup.setup(corners[0], corners[1], corners[2], kNoCulling, triangle) != SetupOutcome::Drawn) continue;
    ++drawn;
    small_drawn += small ? 1 : 0;
    int left = column(random), right = column(random), top = row(random), bottom = row(random);
    if (trial % 2 == 0) left = 0, right = kWidth - 1, top = 0, bottom = kHeight - 1;
    if (left > right) std::swap(left, right);
    if (top > bottom) std::swap(top, bottom);
    const PixelRegion region{left, right, top, bottom};
    // As quads, and as the spans of rows the fragment stage takes.
    for (const bool spans : {false, true}) {
      CountingSink sink(kWidth, kHeight, spans);
      const uint64_t covered = rasterize_triangle(triangle, kHeight, region, sink);
      uint64_t expected_total = 0;
      for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
          const int pixel_row = kHeight - 1 - y;
          bool inside = x >= std::max(left, triangle.first_column) && x <= std::min(right, triangle.last_column) &&
                        pixel_row >= std::max(top, triangle.first_row) &&
                        pixel_row <= std::min(bottom, triangle.last_row);
          for (const EdgeFunction& edge : triangle.edges) inside = inside && edge.at(x, pixel_row) > 0;
          expected_total += inside ? 1 : 0;
          ASSERT_EQ(sink.hits(x, y), inside ? 1 : 0)
              << "trial " << trial << (spans ? " spans" : " quads") << " pixel " << x << "," << y;
        }
      }
      EXPECT_EQ(covered, expected_total) << "trial " << trial;
    }
  }
  EXPECT_GT(drawn, 1000);
  EXPECT_GT(small_drawn, 300);
}

TEST(Setup, SnapRoundsToNearestEvenSubpixel) {
  // After the half-pixel offset, 1/512 is half a sub-pixel step.
  EXPECT_EQ(snap_to_subpixel(0.5f), 0);
  EXPECT_EQ(snap_to_subpixel(0.5f + 1.0f / 512.0f), 0);
  EXPECT_EQ(snap_to_subpixel(0.5f + 3.0f / 512.0f), 2);
  EXPECT_EQ(snap_to_subpixel(1.5f), 256);
  EXPECT_EQ(snap_to_subpixel(0.0f), -128);
}

TEST(Setup, FacingFollowsWindingAndFrontFace) {
  const int width = 10, height = 10;
  const WindowVertex a = gl_window(1, 1, height), b = gl_window(8, 1, height), c = gl_window(1, 8, height);
  CountingSink sink(width, height);
  SetupTriangle triangle;
  // Counter-clockwise in GL window coordinates is front by default.
  ASSERT_EQ(draw(a, b, c, width, height, sink, face_state(Side::Front, false), &triangle), SetupOutcome::Drawn);
  EXPECT_TRUE(triangle.front_facing);
  EXPECT_EQ(draw(a, c, b, width, height, sink, face_state(Side::Front, false)), SetupOutcome::Culled);
  // A mirrored world matrix makes clockwise the front (three.js frontFaceCW).
  EXPECT_EQ(draw(a, b, c, width, height, sink, face_state(Side::Front, true)), SetupOutcome::Culled);
  ASSERT_EQ(draw(a, c, b, width, height, sink, face_state(Side::Front, true), &triangle), SetupOutcome::Drawn);
  EXPECT_TRUE(triangle.front_facing);
  // BackSide: three.js sets frontFace CW and culls BACK, so the drawn
  // (clockwise) faces report gl_FrontFacing = true.
  EXPECT_EQ(draw(a, b, c, width, height, sink, face_state(Side::Back, false)), SetupOutcome::Culled);
  ASSERT_EQ(draw(a, c, b, width, height, sink, face_state(Side::Back, false), &triangle), SetupOutcome::Drawn);
  EXPECT_TRUE(triangle.front_facing);
  // DoubleSide draws both; the clockwise one is a back face.
  ASSERT_EQ(draw(a, c, b, width, height, sink, face_state(Side::Double, false), &triangle), SetupOutcome::Drawn);
  EXPECT_FALSE(triangle.front_facing);
}

TEST(Setup, ZeroAreaAfterSnappingIsDropped) {
  const int width = 10, height = 10;
  CountingSink sink(width, height);
  EXPECT_EQ(draw(gl_window(1, 1, height), gl_window(5, 5, height), gl_window(9, 9, height), width, height, sink),
            SetupOutcome::Degenerate);
  // Distinct in float, equal on the 1/256 grid.
  EXPECT_EQ(draw(gl_window(1, 1, height), gl_window(8, 1.0005f, height), gl_window(8, 1, height), width, height, sink),
            SetupOutcome::Degenerate);
  EXPECT_EQ(sink.total(), 0);
}

TEST(Setup, PlaneEquationsSamplePixelCentres) {
  // Depth rises by 0.01 per pixel to the right and 0.02 per pixel upwards.
  const int width = 20, height = 20;
  auto depth_at = [](float x, float y) { return 0.1f + 0.01f * x + 0.02f * y; };
  const glm::vec2 p[3] = {{1.0f, 2.0f}, {18.0f, 3.0f}, {4.0f, 17.0f}};
  WindowVertex v[3];
  float varying_values[3][2];
  for (int i = 0; i < 3; ++i) {
    v[i] = gl_window(p[i].x, p[i].y, height, depth_at(p[i].x, p[i].y));
    // A perspective weight: the varying / w planes must still give back the
    // varying exactly where it is linear in 1/w-weighted space.
    v[i].inverse_w = 0.5f + 0.1f * static_cast<float>(i);
    varying_values[i][0] = 3.0f;
    varying_values[i][1] = static_cast<float>(i);
    v[i].varyings = varying_values[i];
  }
  TriangleSetup setup(width, height, 2);
  SetupTriangle triangle;
  ASSERT_EQ(setup.setup(v[0], v[1], v[2], kNoCulling, triangle), SetupOutcome::Drawn);
  ASSERT_EQ(triangle.varyings.size(), 2u);
  for (int y = 3; y < 10; ++y) {
    for (int x = 3; x < 10; ++x) {
      const int row = height - 1 - y;
      EXPECT_NEAR(triangle.depth.at(x, row), depth_at(x + 0.5f, y + 0.5f), 1e-5f) << x << "," << y;
      // A constant varying stays constant after the perspective divide.
      const float inverse_w = triangle.inverse_w.at(x, row);
      EXPECT_NEAR(triangle.varyings[0].at(x, row) / inverse_w, 3.0f, 1e-5f);
    }
  }
  // The second varying is perspective-correct: with screen-space
  // barycentrics l, it is sum(l a / w) / sum(l / w).
  for (const glm::ivec2 pixel : {glm::ivec2(4, 5), glm::ivec2(8, 8), glm::ivec2(12, 4)}) {
    const glm::vec2 centre(pixel.x + 0.5f, pixel.y + 0.5f);
    const float area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
    const float l1 = ((centre.x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (centre.y - p[0].y)) / area;
    const float l2 = ((p[1].x - p[0].x) * (centre.y - p[0].y) - (centre.x - p[0].x) * (p[1].y - p[0].y)) / area;
    const float l[3] = {1.0f - l1 - l2, l1, l2};
    float numerator = 0, denominator = 0;
    for (int i = 0; i < 3; ++i) {
      numerator += l[i] * varying_values[i][1] * v[i].inverse_w;
      denominator += l[i] * v[i].inverse_w;
    }
    const int row = height - 1 - pixel.y;
    EXPECT_NEAR(triangle.varyings[1].at(pixel.x, row) / triangle.inverse_w.at(pixel.x, row), numerator / denominator,
                1e-5f)
        << pixel.x << "," << pixel.y;
    EXPECT_NEAR(triangle.inverse_w.at(pixel.x, row), denominator, 1e-6f);
  }
}

// ---- Points and lines (runtime/pipeline/point_setup.h, line_setup.h) ----

// Rasterizes a set-up point or line into `sink` over the whole framebuffer.
void draw_primitive(const SetupPrimitive& primitive, int width, int height, CountingSink& sink) {
  rasterize_primitive(primitive, height, PixelRegion{0, width - 1, 0, height - 1}, sink);
}

// The pixels whose centres lie in the half-open square of side `side`
// centred on (x, y) (GL window coordinates): [left, right) × (bottom, top]
// in GL's y-up terms becomes llvmpipe's left/bottom-inclusive rule.
int expected_square_pixels(float x, float y, float side, int width, int height, std::vector<int>& inside) {
  inside.assign(width * height, 0);
  int count = 0;
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const float cx = px + 0.5f, cy = py + 0.5f;
      const bool in = cx >= x - side / 2 && cx < x + side / 2 && cy >= y - side / 2 && cy < y + side / 2;
      inside[py * width + px] = in ? 1 : 0;
      count += in ? 1 : 0;
    }
  }
  return count;
}

TEST(PointRasterizer, SquaresOfSeveralSizesCoverThePixelCentresInside) {
  const int width = 40, height = 40;
  // Sizes and centres whose edges stay off the 1/256 grid's rounding ties.
  for (float size : {1.0f, 2.5f, 7.0f, 16.0f, 3.0f}) {
    for (float offset : {0.0f, 0.25f, 0.5f, 0.625f}) {
      const float x = 20.0f + offset, y = 17.0f + offset / 2;
      SetupPrimitive point;
      ASSERT_TRUE(setup_point(gl_window(x, y, height), size, width, height, 0, kNoRegister, point));
      CountingSink sink(width, height);
      draw_primitive(point, width, height, sink);
      std::vector<int> inside;
      const int expected = expected_square_pixels(x, y, size, width, height, inside);
      EXPECT_EQ(sink.total(), expected) << "size " << size << " at " << x << "," << y;
      for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px)
          ASSERT_EQ(sink.hits(px, py), inside[py * width + px]) << "size " << size << " pixel " << px << "," << py;
    }
  }
}

TEST(PointRasterizer, SizeIsClampedToOnePixelAndTheMaximum) {
  const int width = 300, height = 300;
  for (float size : {0.0f, 0.3f, -4.0f, std::nanf("")}) {
    SetupPrimitive point;
    ASSERT_TRUE(setup_point(gl_window(10.5f, 10.5f, height), size, width, height, 0, kNoRegister, point));
    CountingSink sink(width, height);
    draw_primitive(point, width, height, sink);
    EXPECT_EQ(sink.total(), 1) << "size " << size;
    EXPECT_EQ(sink.hits(10, 10), 1);
  }
  SetupPrimitive huge;
  ASSERT_TRUE(setup_point(gl_window(150.0f, 150.0f, height), 1000.0f, width, height, 0, kNoRegister, huge));
  CountingSink sink(width, height);
  draw_primitive(huge, width, height, sink);
  EXPECT_EQ(sink.total(), 255 * 255);
}

TEST(PointRasterizer, PointCoordRunsFromTheUpperLeftCorner) {
  const int width = 16, height = 16;
  // An 8-pixel point centred on a pixel corner: pixels 4..11 in x and y.
  WindowVertex vertex = gl_window(8.0f, 8.0f, height);
  vertex.inverse_w = 0.25f;  // the planes carry 1/w; dividing it out must give the plain coordinate
  SetupPrimitive point;
  ASSERT_TRUE(setup_point(vertex, 8.0f, width, height, 0, 0, point));
  ASSERT_EQ(point.attributes.varyings.size(), 2u);
  const auto coord = [&](int x, int gl_y, int component) {
    const int row = height - 1 - gl_y;
    return point.attributes.varyings[component].at(x, row) / point.attributes.inverse_w.at(x, row);
  };
  // GLES 2.0 §3.3: s = 1/2 + (x_f + 1/2 - x_w) / size, t = 1/2 - (y_f + 1/2 - y_w) / size.
  for (int x = 4; x < 12; ++x) {
    for (int y = 4; y < 12; ++y) {
      EXPECT_NEAR(coord(x, y, 0), 0.5f + (x + 0.5f - 8.0f) / 8.0f, 1e-6f) << x << "," << y;
      EXPECT_NEAR(coord(x, y, 1), 0.5f - (y + 0.5f - 8.0f) / 8.0f, 1e-6f) << x << "," << y;
    }
  }
  // The top-left pixel (GL y = 11) reads (1/16, 1/16).
  EXPECT_NEAR(coord(4, 11, 0), 1.0f / 16, 1e-6f);
  EXPECT_NEAR(coord(4, 11, 1), 1.0f / 16, 1e-6f);
}

TEST(PointRasterizer, VaryingsAreConstantOverThePoint) {
  const int width = 16, height = 16;
  const float varyings[2] = {0.75f, -3.0f};
  WindowVertex vertex = gl_window(8.3f, 7.6f, height, 0.25f);
  vertex.inverse_w = 0.5f;
  vertex.varyings = varyings;
  SetupPrimitive point;
  ASSERT_TRUE(setup_point(vertex, 5.0f, width, height, 2, kNoRegister, point));
  for (int x = 0; x < width; x += 3) {
    for (int row = 0; row < height; row += 3) {
      EXPECT_FLOAT_EQ(point.attributes.depth.at(x, row), 0.25f);
      EXPECT_FLOAT_EQ(point.attributes.varyings[0].at(x, row) / point.attributes.inverse_w.at(x, row), 0.75f);
      EXPECT_FLOAT_EQ(point.attributes.varyings[1].at(x, row) / point.attributes.inverse_w.at(x, row), -3.0f);
    }
  }
}

TEST(PointRasterizer, PointsOffTheFramebufferAreDroppedAndEdgesClipped) {
  const int width = 10, height = 10;
  SetupPrimitive point;
  EXPECT_FALSE(setup_point(gl_window(-5.0f, 5.0f, height), 4.0f, width, height, 0, kNoRegister, point));
  ASSERT_TRUE(setup_point(gl_window(0.0f, 0.0f, height), 4.0f, width, height, 0, kNoRegister, point));
  CountingSink sink(width, height);
  draw_primitive(point, width, height, sink);
  EXPECT_EQ(sink.total(), 4);  // the quarter inside: pixels (0..1, 0..1)
  EXPECT_EQ(sink.hits(1, 1), 1);
}

// Pixels a line covers, drawn from GL window (x1, y1) to (x2, y2).
CountingSink draw_line(float x1, float y1, float x2, float y2, int width, int height, SetupPrimitive* out = nullptr) {
  CountingSink sink(width, height);
  SetupPrimitive line;
  if (setup_line(gl_window(x1, y1, height), gl_window(x2, y2, height), width, height, 0, line)) {
    draw_primitive(line, width, height, sink);
  }
  if (out != nullptr) *out = line;
  return sink;
}

TEST(LineRasterizer, AxisAlignedLinesCoverOnePixelPerColumnOrRow) {
  const int width = 20, height = 20;
  // Through pixel centres from centre to centre: the diamond-exit rule takes
  // the start pixel and leaves the end pixel out.
  CountingSink horizontal = draw_line(2.5f, 5.5f, 12.5f, 5.5f, width, height);
  EXPECT_EQ(horizontal.total(), 10);
  for (int x = 2; x < 12; ++x) EXPECT_EQ(horizontal.hits(x, 5), 1) << x;
  CountingSink vertical = draw_line(7.5f, 15.5f, 7.5f, 3.5f, width, height);
  EXPECT_EQ(vertical.total(), 12);
  for (int y = 4; y <= 15; ++y) EXPECT_EQ(vertical.hits(7, y), 1) << y;
  // Reversed, the same segment still covers one pixel per column.
  CountingSink reversed = draw_line(12.5f, 5.5f, 2.5f, 5.5f, width, height);
  EXPECT_EQ(reversed.total(), 10);
}

TEST(LineRasterizer, DiagonalAndShallowLinesHaveOnePixelPerMajorStep) {
  const int width = 64, height = 64;
  for (int k = 0; k < 24; ++k) {
    const double angle = k * 3.14159265358979 / 12;
    const float x1 = 32.3f, y1 = 31.7f;
    const float x2 = x1 + static_cast<float>(25 * std::cos(angle)), y2 = y1 + static_cast<float>(25 * std::sin(angle));
    CountingSink sink = draw_line(x1, y1, x2, y2, width, height);
    const bool x_major = std::fabs(x2 - x1) >= std::fabs(y2 - y1);
    // Each column (x-major) or row (y-major) strictly between the ends holds exactly one pixel.
    const int from = static_cast<int>(std::floor(std::min(x_major ? x1 : y1, x_major ? x2 : y2))) + 1;
    const int to = static_cast<int>(std::floor(std::max(x_major ? x1 : y1, x_major ? x2 : y2))) - 1;
    for (int major = from; major <= to; ++major) {
      int count = 0;
      for (int minor = 0; minor < 64; ++minor) count += x_major ? sink.hits(major, minor) : sink.hits(minor, major);
      EXPECT_EQ(count, 1) << "angle step " << k << " at " << major;
    }
    EXPECT_LE(sink.total(), to - from + 3) << "angle step " << k;
  }
}

TEST(LineRasterizer, ExactDiagonalThroughPixelCentres) {
  const int width = 20, height = 20;
  CountingSink sink = draw_line(2.5f, 2.5f, 12.5f, 12.5f, width, height);
  EXPECT_EQ(sink.total(), 10);
  for (int i = 2; i < 12; ++i) EXPECT_EQ(sink.hits(i, i), 1) << i;
}

TEST(LineRasterizer, ConnectedSegmentsShareNoPixel) {
  const int width = 40, height = 40;
  CountingSink first = draw_line(3.2f, 4.9f, 20.6f, 17.3f, width, height);
  CountingSink second = draw_line(20.6f, 17.3f, 35.1f, 9.8f, width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) EXPECT_LE(first.hits(x, y) + second.hits(x, y), 1) << x << "," << y;
}

TEST(LineRasterizer, VaryingsAreInterpolatedPerspectiveCorrectly) {
  const int width = 64, height = 8;
  const float start[1] = {0.0f}, end[1] = {1.0f};
  WindowVertex v1 = gl_window(0.5f, 4.5f, height, 0.0f), v2 = gl_window(60.5f, 4.5f, height, 1.0f);
  v1.inverse_w = 1.0f;  // w = 1 at the start, w = 4 at the end
  v2.inverse_w = 0.25f;
  v1.varyings = start;
  v2.varyings = end;
  SetupPrimitive line;
  ASSERT_TRUE(setup_line(v1, v2, width, height, 1, line));
  const int row = height - 1 - 4;
  for (int x : {0, 15, 30, 45, 59}) {
    // Screen-space fraction, then the perspective-correct value (GL ES 2.0 §3.4.1, (3.3)).
    const float a = (x + 0.5f - 0.5f) / 60.0f;
    const float expected = (a * 0.25f) / ((1 - a) * 1.0f + a * 0.25f);
    const float value = line.attributes.varyings[0].at(x, row) / line.attributes.inverse_w.at(x, row);
    EXPECT_NEAR(value, expected, 1e-5f) << x;
    EXPECT_NEAR(line.attributes.depth.at(x, row), a, 1e-5f) << x;
  }
}

TEST(LineRasterizer, ZeroLengthLinesDrawNothing) {
  SetupPrimitive line;
  EXPECT_FALSE(setup_line(gl_window(3.5f, 3.5f, 8), gl_window(3.5f, 3.5f, 8), 8, 8, 0, line));
}

}  // namespace
}  // namespace glint
