// Quad walk over a triangle's bounding box with incremental edge functions.
#include "runtime/rasterizer.h"

#include <algorithm>
#include <bit>

namespace glint {

uint64_t rasterize_triangle(const SetupTriangle& triangle, int framebuffer_height, const PixelRegion& region,
                            QuadSink& sink) {
  const int first_column = std::max(triangle.first_column, region.first_column);
  const int last_column = std::min(triangle.last_column, region.last_column);
  const int first_row = std::max(triangle.first_row, region.first_row);
  const int last_row = std::min(triangle.last_row, region.last_row);
  if (first_column > last_column || first_row > last_row) return 0;

  uint64_t covered_pixels = 0;
  const int quad_first_column = first_column & ~1;
  const int quad_first_row = first_row & ~1;
  for (int top_row = quad_first_row; top_row <= last_row; top_row += 2) {
    // Edge values at the quad row's upper-left pixel, stepped along x.
    int64_t row_start[3];
    for (int e = 0; e < 3; ++e) row_start[e] = triangle.edges[e].at(quad_first_column, top_row);
    for (int column = quad_first_column; column <= last_column; column += 2) {
      const int offset = column - quad_first_column;
      // Pixel order in rows: (column, top_row) (column+1, top_row)
      // (column, top_row+1) (column+1, top_row+1).
      uint8_t inside_rows = 0x0f;
      for (int e = 0; e < 3; ++e) {
        const EdgeFunction& edge = triangle.edges[e];
        const int64_t upper_left = row_start[e] - edge.step_x * offset;
        const int64_t upper_right = upper_left - edge.step_x;
        const int64_t lower_left = upper_left + edge.step_y;
        const int64_t lower_right = lower_left - edge.step_x;
        const uint8_t inside = static_cast<uint8_t>((upper_left > 0 ? 1 : 0) | (upper_right > 0 ? 2 : 0) |
                                                    (lower_left > 0 ? 4 : 0) | (lower_right > 0 ? 8 : 0));
        inside_rows &= inside;
        if (inside_rows == 0) break;
      }
      if (inside_rows == 0) continue;
      // The scissor: the region (the framebuffer or a tile) bounds coverage.
      for (int pixel = 0; pixel < 4; ++pixel) {
        const int x = column + (pixel & 1);
        const int row = top_row + (pixel >> 1);
        if (x < first_column || x > last_column || row < first_row || row > last_row) {
          inside_rows &= static_cast<uint8_t>(~(1u << pixel));
        }
      }
      if (inside_rows == 0) continue;
      // To GL lanes: the lower GL row (lanes 0, 1) is the quad's lower row
      // on screen, which is row top_row + 1 counted from the top.
      Quad quad;
      quad.x = column;
      quad.y = framebuffer_height - 2 - top_row;
      quad.coverage = static_cast<uint8_t>(((inside_rows >> 2) & 0x3) | ((inside_rows & 0x3) << 2));
      covered_pixels += static_cast<uint64_t>(std::popcount(static_cast<unsigned>(quad.coverage)));
      sink.quad(quad);
    }
  }
  return covered_pixels;
}

}  // namespace glint
