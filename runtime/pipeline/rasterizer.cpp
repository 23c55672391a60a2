// Quad walk over a triangle's rows, each row's covered span solved from the edge functions.
#include "runtime/pipeline/rasterizer.h"

#include <algorithm>
#include <bit>

namespace glint {

namespace {

// Pixels covered by each 4-bit coverage mask.
constexpr uint8_t kCoveredCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

// Floor and ceiling of a / b for b > 0, exact in integers.
int64_t floor_divide(int64_t a, int64_t b) {
  const int64_t quotient = a / b;
  return (a % b != 0 && a < 0) ? quotient - 1 : quotient;
}
int64_t ceil_divide(int64_t a, int64_t b) { return -floor_divide(-a, b); }

// The columns [first, last] of one pixel row inside all three edges and the
// region; first > last when none is. Solving each edge for x keeps the
// test exact: c - step_x x + step_y row > 0 holds for x < (c + step_y row) /
// step_x when step_x > 0, and for x > … when it is negative.
struct RowSpan {
  int first = 0, last = -1;
  bool empty() const { return first > last; }
  bool contains(int x) const { return x >= first && x <= last; }
};

// Columns tested one by one at most, where that costs less than the three
// divisions of solving the edges.
constexpr int kTestedColumns = 8;

RowSpan row_span(const SetupTriangle& triangle, int row, int first_column, int last_column) {
  if (last_column - first_column < kTestedColumns) {
    // The same test pixel by pixel: a row of a triangle is one run of
    // columns, so the first and last covered bound it.
    unsigned covered = (1u << (last_column - first_column + 1)) - 1;
    for (const EdgeFunction& edge : triangle.edges) {
      const int64_t at_first = edge.c - edge.step_x * first_column + edge.step_y * row;
      for (int k = 0; k <= last_column - first_column; ++k) {
        if (at_first - edge.step_x * k <= 0) covered &= ~(1u << k);
      }
    }
    if (covered == 0) return RowSpan{};
    return RowSpan{first_column + std::countr_zero(covered), first_column + 31 - std::countl_zero(covered)};
  }
  int64_t low = first_column, high = last_column;
  for (const EdgeFunction& edge : triangle.edges) {
    const int64_t at_zero = edge.c + edge.step_y * row;  // the edge's value at x = 0
    if (edge.step_x > 0) {
      high = std::min(high, floor_divide(at_zero - 1, edge.step_x));
    } else if (edge.step_x < 0) {
      low = std::max(low, ceil_divide(1 - at_zero, -edge.step_x));
    } else if (at_zero <= 0) {
      return RowSpan{};
    }
    if (low > high) return RowSpan{};
  }
  return RowSpan{static_cast<int>(low), static_cast<int>(high)};
}

}  // namespace

uint64_t rasterize_triangle(const SetupTriangle& triangle, int framebuffer_height, const PixelRegion& region,
                            QuadSink& sink) {
  // The scissor: the region (the framebuffer or a tile) bounds coverage.
  const int first_column = std::max(triangle.first_column, region.first_column);
  const int last_column = std::min(triangle.last_column, region.last_column);
  const int first_row = std::max(triangle.first_row, region.first_row);
  const int last_row = std::min(triangle.last_row, region.last_row);
  if (first_column > last_column || first_row > last_row) return 0;

  uint64_t covered_pixels = 0;
  if (sink.takes_spans()) {
    for (int row = first_row; row <= last_row; ++row) {
      const RowSpan span = row_span(triangle, row, first_column, last_column);
      if (span.empty()) continue;
      covered_pixels += static_cast<uint64_t>(span.last - span.first + 1);
      sink.span(row, span.first, span.last);
    }
    return covered_pixels;
  }
  for (int top_row = first_row & ~1; top_row <= last_row; top_row += 2) {
    const RowSpan upper = top_row >= first_row ? row_span(triangle, top_row, first_column, last_column) : RowSpan{};
    const RowSpan lower =
        top_row + 1 <= last_row ? row_span(triangle, top_row + 1, first_column, last_column) : RowSpan{};
    if (upper.empty() && lower.empty()) continue;
    const int from = upper.empty() ? lower.first : lower.empty() ? upper.first : std::min(upper.first, lower.first);
    const int to = upper.empty() ? lower.last : lower.empty() ? upper.last : std::max(upper.last, lower.last);
    for (int column = from & ~1; column <= to; column += 2) {
      // GL lanes: the lower GL row (lanes 0, 1) is the quad's lower row on
      // screen, which is row top_row + 1 counted from the top.
      Quad quad;
      quad.x = column;
      quad.y = framebuffer_height - 2 - top_row;
      quad.coverage = static_cast<uint8_t>((lower.contains(column) ? 1 : 0) | (lower.contains(column + 1) ? 2 : 0) |
                                           (upper.contains(column) ? 4 : 0) | (upper.contains(column + 1) ? 8 : 0));
      if (quad.coverage == 0) continue;
      covered_pixels += kCoveredCount[quad.coverage];
      sink.quad(quad);
    }
  }
  return covered_pixels;
}

uint64_t rasterize_primitive(const SetupPrimitive& primitive, int framebuffer_height, const PixelRegion& region,
                             QuadSink& sink) {
  const int first_column = std::max(primitive.first_column, region.first_column);
  const int last_column = std::min(primitive.last_column, region.last_column);
  const int first_row = std::max(primitive.first_row, region.first_row);
  const int last_row = std::min(primitive.last_row, region.last_row);
  if (first_column > last_column || first_row > last_row) return 0;

  uint64_t covered_pixels = 0;
  // Quads aligned to even columns and to even rows from the top, as
  // rasterize_triangle's, so derivatives pair the same pixels.
  for (int top_row = first_row & ~1; top_row <= last_row; top_row += 2) {
    for (int column = first_column & ~1; column <= last_column; column += 2) {
      // Pixel order in rows: (column, top_row) (column+1, top_row)
      // (column, top_row+1) (column+1, top_row+1).
      uint8_t inside_rows = 0;
      for (int pixel = 0; pixel < 4; ++pixel) {
        const int x = column + (pixel & 1);
        const int row = top_row + (pixel >> 1);
        if (x < first_column || x > last_column || row < first_row || row > last_row) continue;
        bool inside = true;
        for (const EdgeFunction& edge : primitive.edges) inside = inside && edge.at(x, row) > 0;
        if (inside) inside_rows |= static_cast<uint8_t>(1u << pixel);
      }
      if (inside_rows == 0) continue;
      // To GL lanes: lanes 0 and 1 are the quad's lower row on screen.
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
