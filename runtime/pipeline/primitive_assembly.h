// Primitive assembly (GL ES 2.0 §2.6.1): which of a geometry's vertices
// make each point, line segment or triangle a mesh draws, numbered as the
// draw numbers its primitives.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/scene.h"

namespace glint {

// The vertex numbers of every point or line segment of `kind`, in order:
// each point, each pair, each strip step and the loop's closing segment;
// `per_primitive` is set to 1 or 2. Empty for triangles.
std::vector<uint32_t> point_and_line_vertices(const Geometry& geometry, PrimitiveKind kind, uint32_t& per_primitive);

// The vertices of primitive `primitive` of a mesh drawn as `kind`: three
// for a triangle, two for a line segment, one for a point.
std::vector<uint32_t> primitive_vertices(const Geometry& geometry, PrimitiveKind kind, uint32_t primitive);

// "triangle", "line segment" or "point".
const char* primitive_name(PrimitiveKind kind);

}  // namespace glint
