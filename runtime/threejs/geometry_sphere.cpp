// SphereBufferGeometry (r92). Unlike later releases, r92 gives the pole
// vertices the plain grid uv (no half-segment offset).
#include <algorithm>
#include <cmath>

#include "runtime/threejs/geometry.h"

namespace glint {

GeneratedBuffers sphere_buffers(const SphereParameters& parameters, const std::string& what) {
  const double radius = or_default(parameters.radius, 1);
  const double width_segments = std::max(3.0, floor_or_default(parameters.width_segments, 8));
  const double height_segments = std::max(2.0, floor_or_default(parameters.height_segments, 6));
  const double phi_start = defined_or(parameters.phi_start, 0);
  const double phi_length = defined_or(parameters.phi_length, M_PI * 2);
  const double theta_start = defined_or(parameters.theta_start, 0);
  const double theta_length = defined_or(parameters.theta_length, M_PI);
  const double theta_end = theta_start + theta_length;
  check_vertex_budget((width_segments + 1) * (height_segments + 1), what);

  GeneratedBuffers buffers;
  for (double iy = 0; iy <= height_segments; ++iy) {
    const double v = iy / height_segments;
    for (double ix = 0; ix <= width_segments; ++ix) {
      const double u = ix / width_segments;
      const glm::dvec3 vertex(-radius * std::cos(phi_start + u * phi_length) * std::sin(theta_start + v * theta_length),
                              radius * std::cos(theta_start + v * theta_length),
                              radius * std::sin(phi_start + u * phi_length) * std::sin(theta_start + v * theta_length));
      buffers.positions.insert(buffers.positions.end(), {static_cast<float>(vertex.x), static_cast<float>(vertex.y),
                                                         static_cast<float>(vertex.z)});
      const glm::dvec3 normal = three_normalize(vertex);
      buffers.normals.insert(buffers.normals.end(), {static_cast<float>(normal.x), static_cast<float>(normal.y),
                                                     static_cast<float>(normal.z)});
      buffers.uvs.push_back(static_cast<float>(u));
      buffers.uvs.push_back(static_cast<float>(1 - v));
    }
  }

  const uint32_t row = static_cast<uint32_t>(width_segments) + 1;
  for (uint32_t iy = 0; iy < height_segments; ++iy) {
    for (uint32_t ix = 0; ix < width_segments; ++ix) {
      const uint32_t a = iy * row + ix + 1;
      const uint32_t b = iy * row + ix;
      const uint32_t c = (iy + 1) * row + ix;
      const uint32_t d = (iy + 1) * row + ix + 1;
      // The pole rows would give degenerate triangles; r92 leaves them out.
      if (iy != 0 || theta_start > 0) buffers.index.insert(buffers.index.end(), {a, b, d});
      if (iy != height_segments - 1 || theta_end < M_PI) buffers.index.insert(buffers.index.end(), {b, c, d});
    }
  }
  return buffers;
}

}  // namespace glint
