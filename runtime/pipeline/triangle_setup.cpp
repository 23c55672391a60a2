// Triangle setup, following llvmpipe's lp_setup_tri.c and lp_state_setup.c.
#include "runtime/pipeline/triangle_setup.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace glint {

namespace {

// llvmpipe's pixel_offset for half_pixel_center = 1 (GL's pixel centres).
constexpr float kPixelOffset = 0.5f;

// The fixed-point position of a triangle, as llvmpipe's fixed_position.
struct FixedTriangle {
  int64_t x[3], y[3];
  int64_t area() const { return (x[0] - x[1]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[0] - y[1]); }
};

PlaneEquation make_plane(float a0, float a1, float a2, const WindowVertex* v[3], float dx01, float dy01,
                         float dx20, float dy20, float inverse_area) {
  PlaneEquation plane;
  const float da01 = a0 - a1;
  const float da20 = a2 - a0;
  if (std::isfinite(inverse_area)) {
    plane.dadx = (da01 * dy20 - dy01 * da20) * inverse_area;
    plane.dady = (da20 * dx01 - dx20 * da01) * inverse_area;
  }
  const float x0 = v[0]->x - kPixelOffset;
  const float y0 = v[0]->y - kPixelOffset;
  plane.a0 = a0 - (plane.dadx * x0 + plane.dady * y0);
  return plane;
}

}  // namespace

int32_t snap_to_subpixel(float window_coordinate) {
  const float scaled = (window_coordinate - kPixelOffset) * static_cast<float>(kSubpixelOne);
  // Clamped so that a wild coordinate cannot overflow the edge arithmetic;
  // clipping keeps real ones within a pixel of the framebuffer.
  const float limited = std::clamp(scaled, -1073741824.0f, 1073741824.0f);
  return static_cast<int32_t>(std::nearbyint(limited));
}

FaceState face_state(Side side, bool mirrored_world) {
  FaceState faces;
  faces.cull_back = side != Side::Double;
  faces.front_face_clockwise = (side == Side::Back) != mirrored_world;
  return faces;
}

TriangleSetup::TriangleSetup(int width, int height, uint32_t varying_components)
    : width_(width), height_(height), components_(varying_components) {}

// Setup runs once per triangle; the x86-64-v3 clones round and fuse with
// single instructions (roundss, vfmadd) instead of libm calls, with the
// same results.
__attribute__((target_clones("arch=x86-64-v3", "default")))
SetupOutcome TriangleSetup::setup(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2,
                                  const FaceState& faces, SetupTriangle& triangle) const {
  const WindowVertex* v[3] = {&v0, &v1, &v2};
  FixedTriangle fixed;
  for (int i = 0; i < 3; ++i) {
    fixed.x[i] = snap_to_subpixel(v[i]->x);
    fixed.y[i] = snap_to_subpixel(v[i]->y);
  }
  const int64_t area = fixed.area();
  // Zero area after snapping: llvmpipe draws nothing (GL ES 2.0 §3.5.1).
  if (area == 0) return SetupOutcome::Degenerate;

  // llvmpipe's area, (x0-x1)(y2-y0) - (x2-x0)(y0-y1) over y-down rows, is
  // positive exactly when the triangle is counter-clockwise in GL's y-up
  // window coordinates.
  const bool counter_clockwise = area > 0;
  triangle.front_facing = counter_clockwise != faces.front_face_clockwise;
  if (faces.cull_back && !triangle.front_facing) return SetupOutcome::Culled;

  // llvmpipe rasterizes only positive-area triangles, swapping v0 and v1.
  if (area < 0) {
    std::swap(v[0], v[1]);
    std::swap(fixed.x[0], fixed.x[1]);
    std::swap(fixed.y[0], fixed.y[1]);
  }

  // Bounding box in pixels; llvmpipe's rounding for its bottom-edge rule.
  const int64_t min_x = std::min({fixed.x[0], fixed.x[1], fixed.x[2]});
  const int64_t max_x = std::max({fixed.x[0], fixed.x[1], fixed.x[2]});
  const int64_t min_y = std::min({fixed.y[0], fixed.y[1], fixed.y[2]});
  const int64_t max_y = std::max({fixed.y[0], fixed.y[1], fixed.y[2]});
  const int64_t first_column = min_x >> kSubpixelBits;
  const int64_t last_column = (max_x - 1) >> kSubpixelBits;
  const int64_t first_row = (min_y + 1) >> kSubpixelBits;
  const int64_t last_row = max_y >> kSubpixelBits;
  triangle.first_column = static_cast<int>(std::max<int64_t>(first_column, 0));
  triangle.last_column = static_cast<int>(std::min<int64_t>(last_column, width_ - 1));
  triangle.first_row = static_cast<int>(std::max<int64_t>(first_row, 0));
  triangle.last_row = static_cast<int>(std::min<int64_t>(last_row, height_ - 1));
  if (triangle.first_column > triangle.last_column || triangle.first_row > triangle.last_row) {
    return SetupOutcome::Outside;
  }

  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const int64_t dcdx = fixed.y[i] - fixed.y[j];
    const int64_t dcdy = fixed.x[i] - fixed.x[j];
    EdgeFunction& edge = triangle.edges[i];
    edge.c = dcdx * fixed.x[i] - dcdy * fixed.y[i];
    // The fill convention: a pixel centre exactly on an edge belongs to the
    // triangle when the edge is a left edge, or a horizontal edge at the
    // bottom of the rows (llvmpipe's bottom_edge_rule, which Mesa's state
    // tracker sets for y-flipped window framebuffers). In GL's y-up window
    // coordinates that is: left edges and bottom edges are in.
    if (dcdx < 0 || (dcdx == 0 && dcdy < 0)) edge.c += 1;
    edge.step_x = dcdx * kSubpixelOne;
    edge.step_y = dcdy * kSubpixelOne;
  }

  const float dx01 = v[0]->x - v[1]->x;
  const float dy01 = v[0]->y - v[1]->y;
  const float dx20 = v[2]->x - v[0]->x;
  const float dy20 = v[2]->y - v[0]->y;
  const float inverse_area = 1.0f / (dx01 * dy20 - dx20 * dy01);
  triangle.depth = make_plane(v[0]->z, v[1]->z, v[2]->z, v, dx01, dy01, dx20, dy20, inverse_area);
  triangle.inverse_w =
      make_plane(v[0]->inverse_w, v[1]->inverse_w, v[2]->inverse_w, v, dx01, dy01, dx20, dy20, inverse_area);
  triangle.varyings.resize(components_);
  for (uint32_t c = 0; c < components_; ++c) {
    // Perspective correction: interpolate varying / w, divide by 1/w later.
    triangle.varyings[c] = make_plane(v[0]->varyings[c] * v[0]->inverse_w, v[1]->varyings[c] * v[1]->inverse_w,
                                      v[2]->varyings[c] * v[2]->inverse_w, v, dx01, dy01, dx20, dy20, inverse_area);
  }
  return SetupOutcome::Drawn;
}

}  // namespace glint
