// Rasterizer: walks a set-up triangle, point or line in 2×2 quads and
// reports which of each quad's pixels the fill convention covers.
#pragma once

#include <cstdint>

#include "runtime/pipeline/triangle_setup.h"

namespace glint {

// One 2×2 quad in GL window coordinates (y up, row 0 at the bottom). Its
// lanes are (x,y) (x+1,y) (x,y+1) (x+1,y+1), so y+1 is the row above and
// dFdy is positive upwards, as in GL.
struct Quad {
  int x = 0, y = 0;
  uint8_t coverage = 0;  // bit i: lane i's pixel centre is inside the triangle
};

// The pixels of lane `lane` of `quad`.
inline int quad_lane_x(const Quad& quad, int lane) { return quad.x + (lane & 1); }
inline int quad_lane_y(const Quad& quad, int lane) { return quad.y + (lane >> 1); }

// Receives quads in rasterization order.
class QuadSink {
 public:
  virtual ~QuadSink() = default;
  virtual void quad(const Quad& quad) = 0;
  // A sink that needs no quads (nothing reads a neighbour) may take whole
  // rows instead: span() then gets each row's covered columns, in rows
  // top to bottom, and quad() is not called.
  virtual bool takes_spans() const { return false; }
  // Pixels [first_column, last_column] of `row` (y-down) are covered.
  virtual void span(int row, int first_column, int last_column) {}
};

// A rectangle of pixels in y-down rows, inclusive; a tile, or the whole
// framebuffer (the scissor).
struct PixelRegion {
  int first_column = 0, last_column = -1;
  int first_row = 0, last_row = -1;
};

// Emits every quad of `triangle` inside `region` with at least one covered
// pixel. Quads are aligned to even rows counted from the top, as llvmpipe's
// are, so that derivatives pair the same rows as llvmpipe on any height.
// Coverage is tested with exact 64-bit integer edge functions at the pixel
// centres. Returns the number of covered pixels.
uint64_t rasterize_triangle(const SetupTriangle& triangle, int framebuffer_height, const PixelRegion& region,
                            QuadSink& sink);

// A point or line after setup: four edge functions (inside when all are
// positive at a pixel centre), the pixel bounds, and the plane equations
// the fragment stage interpolates (in `attributes`; its edges are unused).
struct SetupPrimitive {
  EdgeFunction edges[4];
  int first_column = 0, last_column = -1;  // inclusive, inside the framebuffer
  int first_row = 0, last_row = -1;        // rows, y-down
  SetupTriangle attributes;
};

// Emits every quad of `primitive` inside `region` with a covered pixel, in
// the quad order and lane layout of rasterize_triangle. Returns the number
// of covered pixels.
uint64_t rasterize_primitive(const SetupPrimitive& primitive, int framebuffer_height, const PixelRegion& region,
                             QuadSink& sink);

}  // namespace glint
