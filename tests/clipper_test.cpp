// The clipper: trivial accept and reject, near-plane cuts, interpolation of
// varyings at new vertices, and consistency along shared edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <glm/glm.hpp>

#include "runtime/pipeline/clipper.h"

namespace glint {
namespace {

// A varying that is a linear function of clip space, so that clip-space
// linear interpolation must reproduce it at every new vertex.
float linear_varying(const glm::vec4& p) { return 2.0f * p.x - 0.5f * p.y + 3.0f * p.z + 0.25f * p.w; }

struct Triangle {
  glm::vec4 positions[3];
  float varyings[3][2];
  ClipVertex vertices[3];

  Triangle(glm::vec4 a, glm::vec4 b, glm::vec4 c) {
    positions[0] = a;
    positions[1] = b;
    positions[2] = c;
    for (int i = 0; i < 3; ++i) {
      varyings[i][0] = linear_varying(positions[i]);
      varyings[i][1] = 7.0f;
      vertices[i].position = positions[i];
      vertices[i].varyings = varyings[i];
    }
  }
};

void expect_inside_view_volume(const ClipVertex& vertex) {
  const glm::vec4& p = vertex.position;
  const float slack = 1e-5f * std::max(1.0f, std::fabs(p.w));
  EXPECT_GE(p.w + p.x, -slack);
  EXPECT_GE(p.w - p.x, -slack);
  EXPECT_GE(p.w + p.y, -slack);
  EXPECT_GE(p.w - p.y, -slack);
  EXPECT_GE(p.w + p.z, -slack);
  EXPECT_GE(p.w - p.z, -slack);
  EXPECT_GT(p.w, 0.0f);
}

TEST(Clipper, TriangleInsideIsPassedThrough) {
  Triangle triangle({-0.5f, -0.5f, 0, 1}, {0.5f, -0.5f, 0, 1}, {0, 0.5f, 0.5f, 1});
  Clipper clipper(2);
  ClipVertex polygon[kMaxClipVertices];
  int count = 0;
  EXPECT_EQ(clipper.clip_triangle(triangle.vertices, polygon, count), ClipOutcome::Inside);
  ASSERT_EQ(count, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(polygon[i].position, triangle.positions[i]);
    EXPECT_EQ(polygon[i].varyings, triangle.varyings[i]);
    EXPECT_FALSE(polygon[i].generated);
  }
}

TEST(Clipper, TriangleOutsideOnePlaneIsRejected) {
  Clipper clipper(2);
  ClipVertex polygon[kMaxClipVertices];
  int count = -1;
  Triangle right({2, 0, 0, 1}, {3, 1, 0, 1}, {2.5f, -1, 0, 1});
  EXPECT_EQ(clipper.clip_triangle(right.vertices, polygon, count), ClipOutcome::Outside);
  EXPECT_EQ(count, 0);
  Triangle behind({0, 0, -2, 1}, {0.5f, 0, -3, 1}, {0, 0.5f, -2, 1});
  EXPECT_EQ(clipper.clip_triangle(behind.vertices, polygon, count), ClipOutcome::Outside);
  Triangle not_a_number({NAN, 0, 0, 1}, {NAN, 1, 0, 1}, {NAN, -1, 0, 1});
  EXPECT_EQ(clipper.clip_triangle(not_a_number.vertices, polygon, count), ClipOutcome::Outside);
}

TEST(Clipper, TriangleCrossingTheNearPlaneIsCutNotDropped) {
  // One vertex behind the near plane (z < -w): the cut leaves a quadrilateral.
  Triangle triangle({-0.5f, -0.5f, 0.5f, 1}, {0.5f, -0.5f, 0.5f, 1}, {0, 0.5f, -3.0f, 1});
  Clipper clipper(2);
  ClipVertex polygon[kMaxClipVertices];
  int count = 0;
  ASSERT_EQ(clipper.clip_triangle(triangle.vertices, polygon, count), ClipOutcome::Clipped);
  ASSERT_EQ(count, 4);
  int generated = 0;
  for (int i = 0; i < count; ++i) {
    expect_inside_view_volume(polygon[i]);
    EXPECT_NEAR(polygon[i].varyings[0], linear_varying(polygon[i].position), 1e-5f);
    EXPECT_FLOAT_EQ(polygon[i].varyings[1], 7.0f);
    if (polygon[i].generated) {
      ++generated;
      EXPECT_NEAR(polygon[i].position.z, -polygon[i].position.w, 1e-6f) << "a new vertex lies on the near plane";
    }
  }
  EXPECT_EQ(generated, 2);
  // The winding is kept: the polygon's signed area in NDC has the input's sign.
  float area = 0;
  for (int i = 0; i < count; ++i) {
    const glm::vec4& a = polygon[i].position;
    const glm::vec4& b = polygon[(i + 1) % count].position;
    area += (a.x / a.w) * (b.y / b.w) - (b.x / b.w) * (a.y / a.w);
  }
  EXPECT_GT(area, 0.0f);
}

TEST(Clipper, VertexBehindTheEyeIsCut) {
  // A perspective w: one vertex has w < 0 (behind the camera).
  Triangle triangle({-1, -1, 1.8f, 2}, {1, -1, 1.8f, 2}, {0, 1, -3.0f, -1});
  Clipper clipper(2);
  ClipVertex polygon[kMaxClipVertices];
  int count = 0;
  ASSERT_EQ(clipper.clip_triangle(triangle.vertices, polygon, count), ClipOutcome::Clipped);
  ASSERT_GE(count, 3);
  for (int i = 0; i < count; ++i) {
    expect_inside_view_volume(polygon[i]);
    EXPECT_NEAR(polygon[i].varyings[0], linear_varying(polygon[i].position), 1e-4f);
  }
}

TEST(Clipper, SharedEdgeIsCutAtTheSamePointFromBothSides) {
  // Two triangles share the edge (a, b), walked in opposite directions.
  const glm::vec4 a(-0.3f, 0.2f, 0.4f, 1), b(0.1f, -0.4f, -2.7f, 1);
  Triangle first(a, b, {0.9f, 0.9f, 0.1f, 1});
  Triangle second(b, a, {-0.9f, -0.8f, 0.2f, 1});
  Clipper clipper(2);
  ClipVertex polygon[kMaxClipVertices];
  int count = 0;
  ASSERT_EQ(clipper.clip_triangle(first.vertices, polygon, count), ClipOutcome::Clipped);
  std::vector<glm::vec4> first_cuts;
  for (int i = 0; i < count; ++i) if (polygon[i].generated) first_cuts.push_back(polygon[i].position);
  ASSERT_EQ(clipper.clip_triangle(second.vertices, polygon, count), ClipOutcome::Clipped);
  int shared = 0;
  for (int i = 0; i < count; ++i) {
    if (!polygon[i].generated) continue;
    for (const glm::vec4& cut : first_cuts) {
      if (std::memcmp(&cut, &polygon[i].position, sizeof cut) == 0) ++shared;
    }
  }
  EXPECT_EQ(shared, 1) << "the cut on the shared edge must be bit-identical";
}

TEST(Clipper, RandomTrianglesStayInsideEveryPlane) {
  std::mt19937 random(99);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f);
  std::uniform_real_distribution<float> w(-1.0f, 3.0f);
  Clipper clipper(2);
  ClipVertex polygon[kMaxClipVertices];
  int clipped = 0;
  for (int n = 0; n < 2000; ++n) {
    glm::vec4 p[3];
    for (glm::vec4& v : p) v = {coordinate(random), coordinate(random), coordinate(random), w(random)};
    Triangle triangle(p[0], p[1], p[2]);
    int count = 0;
    const ClipOutcome outcome = clipper.clip_triangle(triangle.vertices, polygon, count);
    if (outcome == ClipOutcome::Outside) continue;
    if (outcome == ClipOutcome::Clipped) ++clipped;
    ASSERT_GE(count, 3);
    ASSERT_LE(count, kMaxClipVertices);
    for (int i = 0; i < count; ++i) {
      expect_inside_view_volume(polygon[i]);
      EXPECT_NEAR(polygon[i].varyings[0], linear_varying(polygon[i].position),
                  1e-3f * (1.0f + std::fabs(polygon[i].varyings[0])));
    }
  }
  EXPECT_GT(clipped, 100);
}

TEST(Clipper, OutcodeNamesThePlanes) {
  EXPECT_EQ(clip_outcode({0, 0, 0, 1}), 0u);
  EXPECT_EQ(clip_outcode({2, 0, 0, 1}), uint32_t{kClipRight});
  EXPECT_EQ(clip_outcode({0, -2, 0, 1}), uint32_t{kClipBottom});
  EXPECT_EQ(clip_outcode({0, 0, -2, 1}), uint32_t{kClipNear});
  EXPECT_EQ(clip_outcode({0, 0, 2, 1}), uint32_t{kClipFar});
  EXPECT_NE(clip_outcode({0, 0, 0, 0}) & kClipMinimumW, 0u);
}

}  // namespace
}  // namespace glint
