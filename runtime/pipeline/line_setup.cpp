// Line setup as llvmpipe's lp_setup_line.c does it for non-rectangular
// (aliased, one pixel wide) lines.
#include "runtime/pipeline/line_setup.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include <utility>

namespace glint {

namespace {

constexpr float kPixelOffset = 0.5f;

float fraction(float value) { return value - std::floor(value); }

bool non_negative(float value) { return value >= 0.0f; }

// llvmpipe's linear_coef: a plane through the two ends' values, sloped
// along the line only ("the preferred wide-lines formula"), in float
// arithmetic without fused multiply-adds, as its C code is compiled.
PlaneEquation line_plane(float a1, float a2, const WindowVertex& v1, float dx, float dy, float inverse_area) {
  PlaneEquation plane;
  const float da21 = a1 - a2;
  plane.dadx = da21 * dx * inverse_area;
  plane.dady = da21 * dy * inverse_area;
  plane.a0 = a1 - (plane.dadx * (v1.x - kPixelOffset) + plane.dady * (v1.y - kPixelOffset));
  return plane;
}

}  // namespace

bool setup_line(const WindowVertex& v1_in, const WindowVertex& v2_in, int width, int height,
                uint32_t varying_components, SetupPrimitive& line) {
  const WindowVertex* v1 = &v1_in;
  const WindowVertex* v2 = &v2_in;
  const float dx = v1->x - v2->x;
  const float dy = v1->y - v2->y;
  const float area = dx * dx + dy * dy;
  if (area == 0.0f || !std::isfinite(area)) return false;
  const float inverse_area = 1.0f / area;
  float slope_dx = dx, slope_dy = dy;

  // The diamond-exit rule: a line covers a pixel when it leaves the
  // pixel's diamond, so each end is moved by up to half a pixel along the
  // major axis to include or exclude the end pixel, then the line is drawn
  // as a one-pixel-wide parallelogram with the triangle fill convention.
  float x1diff = v1->x - std::floor(v1->x) - 0.5f;
  float y1diff = v1->y - std::floor(v1->y) - 0.5f;
  float x2diff = v2->x - std::floor(v2->x) - 0.5f;
  float y2diff = v2->y - std::floor(v2->y) - 0.5f;
  const int32_t half_width = static_cast<int32_t>(kSubpixelOne) / 2;
  float x_offset = 0, y_offset = 0, x_offset_end = 0, y_offset_end = 0;
  int64_t x[4], y[4];

  if (std::fabs(dx) >= std::fabs(dy)) {
    const float dydx = dy / dx;
    if (y2diff == -0.5f && dy < 0.0f) y2diff = 0.5f;
    bool draw_start, draw_end;
    if (std::fabs(x1diff) + std::fabs(y1diff) < 0.5f) {
      draw_start = true;
    } else if (non_negative(x1diff) == non_negative(-dx)) {
      draw_start = false;
    } else if (non_negative(-y1diff) != non_negative(dy)) {
      draw_start = true;
    } else {
      const float crossing = fraction(v1->y) + x1diff * dydx;
      draw_start = crossing < 1.0f && crossing > 0.0f;
    }
    if (std::fabs(x2diff) + std::fabs(y2diff) < 0.5f) {
      draw_end = false;
    } else if (non_negative(x2diff) != non_negative(-dx)) {
      draw_end = false;
    } else if (non_negative(-y2diff) == non_negative(dy)) {
      draw_end = true;
    } else {
      const float crossing = fraction(v2->y) + x2diff * dydx;
      draw_end = crossing < 1.0f && crossing > 0.0f;
    }
    slope_dx = dx * (1.0f + dydx * dydx);
    slope_dy = 0.0f;
    if (dx < 0.0f) {
      std::swap(v1, v2);
      if ((x1diff <= 0.0f) != draw_start) {
        x_offset_end = -x1diff - 0.5f;
        y_offset_end = x_offset_end * dydx;
      }
      if ((x2diff > 0.0f) != draw_end) {
        x_offset = -x2diff - 0.5f;
        y_offset = x_offset * dydx;
      }
    } else {
      if ((x1diff > 0.0f) != draw_start) {
        x_offset = -x1diff + 0.5f;
        y_offset = x_offset * dydx;
      }
      if ((x2diff <= 0.0f) != draw_end) {
        x_offset_end = -x2diff + 0.5f;
        y_offset_end = x_offset_end * dydx;
      }
    }
    x[0] = round_to_subpixel(v1->x + x_offset - kPixelOffset);
    x[1] = round_to_subpixel(v2->x + x_offset_end - kPixelOffset);
    x[2] = x[1];
    x[3] = x[0];
    y[0] = int64_t{round_to_subpixel(v1->y + y_offset - kPixelOffset)} - half_width;
    y[1] = int64_t{round_to_subpixel(v2->y + y_offset_end - kPixelOffset)} - half_width;
    y[2] = y[1] + 2 * half_width;
    y[3] = y[0] + 2 * half_width;
  } else {
    const float dxdy = dx / dy;
    if (x2diff == -0.5f && dx < 0.0f) x2diff = 0.5f;
    bool draw_start, draw_end;
    if (std::fabs(x1diff) + std::fabs(y1diff) < 0.5f) {
      draw_start = true;
    } else if (non_negative(-y1diff) == non_negative(dy)) {
      draw_start = false;
    } else if (non_negative(x1diff) != non_negative(-dx)) {
      draw_start = true;
    } else {
      const float crossing = fraction(v1->x) + y1diff * dxdy;
      draw_start = crossing < 1.0f && crossing > 0.0f;
    }
    if (std::fabs(x2diff) + std::fabs(y2diff) < 0.5f) {
      draw_end = false;
    } else if (non_negative(-y2diff) != non_negative(dy)) {
      draw_end = false;
    } else if (non_negative(x2diff) == non_negative(-dx)) {
      draw_end = true;
    } else {
      const float crossing = fraction(v2->x) + y2diff * dxdy;
      draw_end = crossing < 1.0f && crossing >= 0.0f;
    }
    slope_dx = 0.0f;
    slope_dy = dy * (1.0f + dxdy * dxdy);
    // Window framebuffers use the bottom-edge rule (see setup.h).
    if (dy > 0.0f) {
      std::swap(v1, v2);
      if ((y1diff >= 0.0f) != draw_start) {
        y_offset_end = -y1diff + 0.5f;
        x_offset_end = y_offset_end * dxdy;
      }
      if ((y2diff < 0.0f) != draw_end) {
        y_offset = -y2diff + 0.5f;
        x_offset = y_offset * dxdy;
      }
    } else {
      if ((y1diff < 0.0f) != draw_start) {
        y_offset = -y1diff - 0.5f;
        x_offset = y_offset * dxdy;
      }
      if ((y2diff >= 0.0f) != draw_end) {
        y_offset_end = -y2diff - 0.5f;
        x_offset_end = y_offset_end * dxdy;
      }
    }
    x[0] = int64_t{round_to_subpixel(v1->x + x_offset - kPixelOffset)} - half_width;
    x[1] = int64_t{round_to_subpixel(v2->x + x_offset_end - kPixelOffset)} - half_width;
    x[2] = x[1] + 2 * half_width;
    x[3] = x[0] + 2 * half_width;
    y[0] = round_to_subpixel(v1->y + y_offset - kPixelOffset);
    y[1] = round_to_subpixel(v2->y + y_offset_end - kPixelOffset);
    y[2] = y[1];
    y[3] = y[0];
  }

  // llvmpipe's bounding box with the bottom-edge rule's adjustment.
  const int64_t min_x = std::min({x[0], x[1], x[2], x[3]}), max_x = std::max({x[0], x[1], x[2], x[3]});
  const int64_t min_y = std::min({y[0], y[1], y[2], y[3]}), max_y = std::max({y[0], y[1], y[2], y[3]});
  const int64_t first_column = (min_x + kSubpixelOne - 1) >> kSubpixelBits;
  const int64_t last_column = ((max_x + kSubpixelOne - 1) >> kSubpixelBits) - 1;
  const int64_t first_row = (min_y + kSubpixelOne) >> kSubpixelBits;
  const int64_t last_row = ((max_y + kSubpixelOne) >> kSubpixelBits) - 1;
  line.first_column = static_cast<int>(std::max<int64_t>(first_column, 0));
  line.last_column = static_cast<int>(std::min<int64_t>(last_column, width - 1));
  line.first_row = static_cast<int>(std::max<int64_t>(first_row, 0));
  line.last_row = static_cast<int>(std::min<int64_t>(last_row, height - 1));
  if (line.first_column > line.last_column || line.first_row > line.last_row) return false;

  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const int64_t dcdx = y[i] - y[j];
    const int64_t dcdy = x[i] - x[j];
    EdgeFunction& edge = line.edges[i];
    edge.c = dcdx * x[i] - dcdy * y[i];
    // The triangle fill convention: left edges, and bottom edges in GL's
    // y-up sense, are in.
    if (dcdx < 0 || (dcdx == 0 && dcdy < 0)) edge.c += 1;
    edge.step_x = dcdx * kSubpixelOne;
    edge.step_y = dcdy * kSubpixelOne;
  }

  // Plane equations from the ends as submitted (llvmpipe keeps its
  // coefficient inputs in the original order when it swaps the ends).
  SetupTriangle& attributes = line.attributes;
  attributes.front_facing = true;
  attributes.depth = line_plane(v1_in.z, v2_in.z, v1_in, slope_dx, slope_dy, inverse_area);
  attributes.inverse_w = line_plane(v1_in.inverse_w, v2_in.inverse_w, v1_in, slope_dx, slope_dy, inverse_area);
  attributes.varyings.resize(varying_components);
  for (uint32_t c = 0; c < varying_components; ++c) {
    attributes.varyings[c] = line_plane(v1_in.varyings[c] * v1_in.inverse_w, v2_in.varyings[c] * v2_in.inverse_w,
                                        v1_in, slope_dx, slope_dy, inverse_area);
  }
  return true;
}

}  // namespace glint
