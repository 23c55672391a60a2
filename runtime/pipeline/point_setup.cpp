// Point setup as llvmpipe's lp_setup_point.c does it for sprite points.
#include "runtime/pipeline/point_setup.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>

namespace glint {

namespace {

// llvmpipe's pixel_offset for GL's pixel centres.
constexpr float kPixelOffset = 0.5f;

PlaneEquation constant_plane(float value) {
  PlaneEquation plane;
  plane.a0 = value;
  return plane;
}

}  // namespace

bool setup_point(const WindowVertex& vertex, float point_size, int width, int height, uint32_t varying_components,
                 uint32_t point_coord_offset, SetupPrimitive& point) {
  const float size = point_size > kMaxPointSize ? kMaxPointSize : point_size;
  // The side in sub-pixels, at least one pixel (a NaN or negative size
  // snaps below that).
  const int32_t side = std::max<int32_t>(static_cast<int32_t>(kSubpixelOne), round_to_subpixel(size));
  const int64_t left = int64_t{round_to_subpixel(vertex.x - kPixelOffset)} - side / 2;
  const int64_t top = int64_t{round_to_subpixel(vertex.y - kPixelOffset)} - side / 2;
  const int64_t right = left + side;
  const int64_t bottom = top + side;

  // Pixel centres on the left and bottom (in GL's y-up sense) sides are in,
  // those on the right and top are out: the fill convention of triangles.
  point.edges[0] = EdgeFunction{1 - left, -kSubpixelOne, 0};
  point.edges[1] = EdgeFunction{right, kSubpixelOne, 0};
  point.edges[2] = EdgeFunction{-top, 0, kSubpixelOne};
  point.edges[3] = EdgeFunction{bottom + 1, 0, -kSubpixelOne};

  // llvmpipe's bounding box, with the bottom-edge rule's adjustment.
  const int64_t first_column = left >> kSubpixelBits;
  const int64_t last_column = ((right + kSubpixelOne - 1) >> kSubpixelBits) - 1;
  const int64_t first_row = (top + 1) >> kSubpixelBits;
  const int64_t last_row = ((bottom + kSubpixelOne) >> kSubpixelBits) - 1;
  point.first_column = static_cast<int>(std::max<int64_t>(first_column, 0));
  point.last_column = static_cast<int>(std::min<int64_t>(last_column, width - 1));
  point.first_row = static_cast<int>(std::max<int64_t>(first_row, 0));
  point.last_row = static_cast<int>(std::min<int64_t>(last_row, height - 1));
  if (point.first_column > point.last_column || point.first_row > point.last_row) return false;

  // Everything is constant over a point; perspective inputs are
  // premultiplied by 1/w, which the fragment stage divides out again, as
  // llvmpipe's point_persp_coeff does.
  SetupTriangle& attributes = point.attributes;
  attributes.front_facing = true;
  attributes.depth = constant_plane(vertex.z);
  attributes.inverse_w = constant_plane(vertex.inverse_w);
  const bool with_point_coord = point_coord_offset != kNoRegister;
  attributes.varyings.resize(with_point_coord ? std::max(varying_components, point_coord_offset + 2)
                                              : varying_components);
  for (uint32_t c = 0; c < varying_components; ++c) {
    attributes.varyings[c] = constant_plane(vertex.varyings[c] * vertex.inverse_w);
  }
  if (with_point_coord) {
    // llvmpipe's texcoord_coef: s and t run from 0 to 1 across the snapped
    // side, t downwards (PIPE_SPRITE_COORD_UPPER_LEFT in y-down rows, which
    // is GLES 2.0 §3.3's upper-left origin). Its a0 is computed in double,
    // from a float product, as the C expression 0.5 - (…) does.
    const float slope = static_cast<float>(kSubpixelOne) / static_cast<float>(side);
    const float x0 = vertex.x - kPixelOffset;
    const float y0 = vertex.y - kPixelOffset;
    PlaneEquation s, t;
    s.dadx = slope;
    s.a0 = static_cast<float>(0.5 - static_cast<double>(slope * x0));
    t.dady = slope;
    t.a0 = static_cast<float>(0.5 - static_cast<double>(slope * y0));
    for (PlaneEquation* plane : {&s, &t}) {
      plane->a0 *= vertex.inverse_w;
      plane->dadx *= vertex.inverse_w;
      plane->dady *= vertex.inverse_w;
    }
    attributes.varyings[point_coord_offset] = s;
    attributes.varyings[point_coord_offset + 1] = t;
  }
  return true;
}

}  // namespace glint
