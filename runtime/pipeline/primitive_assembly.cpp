#include "runtime/pipeline/primitive_assembly.h"

namespace glint {

std::vector<uint32_t> point_and_line_vertices(const Geometry& geometry, PrimitiveKind kind, uint32_t& per_primitive) {
  const bool indexed = !geometry.index.empty();
  const size_t count = indexed ? geometry.index.size() : geometry.vertex_count;
  const auto vertex = [&](size_t i) { return indexed ? geometry.index[i] : static_cast<uint32_t>(i); };
  std::vector<uint32_t> vertices;
  per_primitive = kind == PrimitiveKind::Points ? 1 : 2;
  switch (kind) {
    case PrimitiveKind::Points:
      for (size_t i = 0; i < count; ++i) vertices.push_back(vertex(i));
      break;
    case PrimitiveKind::Lines:
      for (size_t i = 0; i + 1 < count; i += 2) {
        vertices.push_back(vertex(i));
        vertices.push_back(vertex(i + 1));
      }
      break;
    case PrimitiveKind::LineStrip:
    case PrimitiveKind::LineLoop:
      for (size_t i = 0; i + 1 < count; ++i) {
        vertices.push_back(vertex(i));
        vertices.push_back(vertex(i + 1));
      }
      if (kind == PrimitiveKind::LineLoop && count >= 2) {
        vertices.push_back(vertex(count - 1));
        vertices.push_back(vertex(0));
      }
      break;
    case PrimitiveKind::Triangles:
      break;
  }
  return vertices;
}

std::vector<uint32_t> primitive_vertices(const Geometry& geometry, PrimitiveKind kind, uint32_t primitive) {
  if (kind == PrimitiveKind::Triangles) {
    std::vector<uint32_t> corners(3);
    for (size_t k = 0; k < 3; ++k) {
      const size_t at = static_cast<size_t>(primitive) * 3 + k;
      corners[k] = geometry.index.empty() ? static_cast<uint32_t>(at) : geometry.index[at];
    }
    return corners;
  }
  uint32_t per_primitive = 1;
  const std::vector<uint32_t> all = point_and_line_vertices(geometry, kind, per_primitive);
  const size_t first = static_cast<size_t>(primitive) * per_primitive;
  if (first + per_primitive > all.size()) return {};
  return std::vector<uint32_t>(all.begin() + static_cast<std::ptrdiff_t>(first),
                               all.begin() + static_cast<std::ptrdiff_t>(first + per_primitive));
}

const char* primitive_name(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::Points: return "point";
    case PrimitiveKind::Lines:
    case PrimitiveKind::LineStrip:
    case PrimitiveKind::LineLoop: return "line segment";
    case PrimitiveKind::Triangles: break;
  }
  return "triangle";
}

}  // namespace glint
