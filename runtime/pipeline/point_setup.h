// Point setup as llvmpipe's lp_setup_point.c does it for sprite points
// (GL_POINT_SPRITE on, as WebGL always draws): a point is a square with
// four edge functions, rasterized as triangles are.
#pragma once

#include <cstdint>

#include "interp/program.h"
#include "runtime/pipeline/rasterizer.h"
#include "runtime/pipeline/triangle_setup.h"

namespace glint {

// GL ES 2.0 §3.3: gl_PointSize is clamped to the implementation's range;
// llvmpipe's LP_MAX_POINT_WIDTH is its upper end, and below one pixel a
// point still covers a pixel-sized square.
constexpr float kMaxPointSize = 255.0f;

// Sets up a point of `point_size` pixels at `vertex`. Its varyings are
// constant over the square. When `point_coord_offset` is not kNoRegister,
// two extra planes at that component offset of `attributes.varyings` carry
// gl_PointCoord (GLES 2.0 §3.3: origin at the upper left, t downwards),
// premultiplied by 1/w as llvmpipe's perspective inputs are. Returns false
// when the point covers no pixel of the framebuffer.
bool setup_point(const WindowVertex& vertex, float point_size, int width, int height, uint32_t varying_components,
                 uint32_t point_coord_offset, SetupPrimitive& point);

}  // namespace glint
