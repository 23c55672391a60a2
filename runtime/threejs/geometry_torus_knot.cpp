// TorusKnotBufferGeometry (r92): a (p, q) torus knot extruded along the curve.
#include <cmath>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

glm::dvec3 position_on_curve(double u, double p, double q, double radius) {
  const double cu = std::cos(u);
  const double su = std::sin(u);
  const double qu_over_p = q / p * u;
  const double cs = std::cos(qu_over_p);
  return glm::dvec3(radius * (2 + cs) * 0.5 * cu, radius * (2 + cs) * su * 0.5,
                    radius * std::sin(qu_over_p) * 0.5);
}

}  // namespace

GeneratedBuffers torus_knot_buffers(const TorusKnotParameters& parameters, const std::string& what) {
  const double radius = or_default(parameters.radius, 1);
  const double tube = or_default(parameters.tube, 0.4);
  const double tubular_segments = floor_or_default(parameters.tubular_segments, 64);
  const double radial_segments = floor_or_default(parameters.radial_segments, 8);
  const double p = or_default(parameters.p, 2);
  const double q = or_default(parameters.q, 3);
  GeneratedBuffers buffers;
  // Negative counts leave r92's loops empty.
  if (tubular_segments < 1 || radial_segments < 1) return buffers;
  check_vertex_budget((tubular_segments + 1) * (radial_segments + 1), what);

  for (double i = 0; i <= tubular_segments; ++i) {
    const double u = i / tubular_segments * p * M_PI * 2;
    // P1 is on the curve, P2 a little ahead; together they span the frame the tube is extruded in.
    const glm::dvec3 p1 = position_on_curve(u, p, q, radius);
    const glm::dvec3 p2 = position_on_curve(u + 0.01, p, q, radius);
    const glm::dvec3 tangent = p2 - p1;
    glm::dvec3 normal = p2 + p1;
    glm::dvec3 binormal = three_cross(tangent, normal);
    normal = three_cross(binormal, tangent);
    binormal = three_normalize(binormal);
    normal = three_normalize(normal);

    for (double j = 0; j <= radial_segments; ++j) {
      const double v = j / radial_segments * M_PI * 2;
      const double cx = -tube * std::cos(v);
      const double cy = tube * std::sin(v);
      const glm::dvec3 vertex(p1.x + (cx * normal.x + cy * binormal.x), p1.y + (cx * normal.y + cy * binormal.y),
                              p1.z + (cx * normal.z + cy * binormal.z));
      buffers.positions.insert(buffers.positions.end(),
                               {static_cast<float>(vertex.x), static_cast<float>(vertex.y),
                                static_cast<float>(vertex.z)});
      const glm::dvec3 vertex_normal = three_normalize(vertex - p1);
      buffers.normals.insert(buffers.normals.end(),
                             {static_cast<float>(vertex_normal.x), static_cast<float>(vertex_normal.y),
                              static_cast<float>(vertex_normal.z)});
      buffers.uvs.push_back(static_cast<float>(i / tubular_segments));
      buffers.uvs.push_back(static_cast<float>(j / radial_segments));
    }
  }

  const uint32_t row = static_cast<uint32_t>(radial_segments) + 1;
  for (uint32_t j = 1; j <= tubular_segments; ++j) {
    for (uint32_t i = 1; i <= radial_segments; ++i) {
      const uint32_t a = row * (j - 1) + (i - 1);
      const uint32_t b = row * j + (i - 1);
      const uint32_t c = row * j + i;
      const uint32_t d = row * (j - 1) + i;
      buffers.index.insert(buffers.index.end(), {a, b, d, b, c, d});
    }
  }
  return buffers;
}

}  // namespace glint
