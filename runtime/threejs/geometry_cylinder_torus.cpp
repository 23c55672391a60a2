// CylinderBufferGeometry (and ConeBufferGeometry, its radiusTop = 0 case)
// and TorusBufferGeometry (r92).
#include <cmath>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

void push3(std::vector<float>& values, double x, double y, double z) {
  values.insert(values.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
}

struct CylinderLayout {
  double radius_top, radius_bottom, height, radial_segments, height_segments;
  bool open_ended;
  double theta_start, theta_length;
};

void generate_torso(GeneratedBuffers& buffers, const CylinderLayout& c) {
  const double half_height = c.height / 2;
  const double slope = (c.radius_bottom - c.radius_top) / c.height;
  std::vector<std::vector<uint32_t>> rows;
  for (double y = 0; y <= c.height_segments; ++y) {
    std::vector<uint32_t> row;
    const double v = y / c.height_segments;
    const double radius = v * (c.radius_bottom - c.radius_top) + c.radius_top;
    for (double x = 0; x <= c.radial_segments; ++x) {
      const double u = x / c.radial_segments;
      const double theta = u * c.theta_length + c.theta_start;
      const double sin_theta = std::sin(theta);
      const double cos_theta = std::cos(theta);
      push3(buffers.positions, radius * sin_theta, -v * c.height + half_height, radius * cos_theta);
      const glm::dvec3 normal = three_normalize(glm::dvec3(sin_theta, slope, cos_theta));
      push3(buffers.normals, normal.x, normal.y, normal.z);
      buffers.uvs.push_back(static_cast<float>(u));
      buffers.uvs.push_back(static_cast<float>(1 - v));
      row.push_back(buffers.vertex_count() - 1);
    }
    rows.push_back(std::move(row));
  }
  const uint32_t group_start = static_cast<uint32_t>(buffers.index.size());
  // r92 walks around the cylinder first and down its height second.
  for (uint32_t x = 0; x < c.radial_segments; ++x) {
    for (uint32_t y = 0; y < c.height_segments; ++y) {
      const uint32_t a = rows[y][x], b = rows[y + 1][x], cc = rows[y + 1][x + 1], d = rows[y][x + 1];
      buffers.index.insert(buffers.index.end(), {a, b, d, b, cc, d});
    }
  }
  buffers.groups.push_back({group_start, static_cast<uint32_t>(buffers.index.size()) - group_start, 0});
}

void generate_cap(GeneratedBuffers& buffers, const CylinderLayout& c, bool top) {
  const double half_height = c.height / 2;
  const double radius = top ? c.radius_top : c.radius_bottom;
  const double sign = top ? 1 : -1;
  // One centre vertex per segment, because each cap triangle needs its own uv.
  const uint32_t center_start = buffers.vertex_count();
  for (double x = 1; x <= c.radial_segments; ++x) {
    push3(buffers.positions, 0, half_height * sign, 0);
    push3(buffers.normals, 0, sign, 0);
    buffers.uvs.insert(buffers.uvs.end(), {0.5f, 0.5f});
  }
  const uint32_t center_end = buffers.vertex_count();
  for (double x = 0; x <= c.radial_segments; ++x) {
    const double u = x / c.radial_segments;
    const double theta = u * c.theta_length + c.theta_start;
    const double cos_theta = std::cos(theta);
    const double sin_theta = std::sin(theta);
    push3(buffers.positions, radius * sin_theta, half_height * sign, radius * cos_theta);
    push3(buffers.normals, 0, sign, 0);
    buffers.uvs.push_back(static_cast<float>((cos_theta * 0.5) + 0.5));
    buffers.uvs.push_back(static_cast<float>((sin_theta * 0.5 * sign) + 0.5));
  }
  const uint32_t group_start = static_cast<uint32_t>(buffers.index.size());
  for (uint32_t x = 0; x < c.radial_segments; ++x) {
    const uint32_t center = center_start + x;
    const uint32_t i = center_end + x;
    if (top) {
      buffers.index.insert(buffers.index.end(), {i, i + 1, center});
    } else {
      buffers.index.insert(buffers.index.end(), {i + 1, i, center});
    }
  }
  buffers.groups.push_back(
      {group_start, static_cast<uint32_t>(buffers.index.size()) - group_start, top ? 1 : 2});
}

}  // namespace

GeneratedBuffers cylinder_buffers(const CylinderParameters& parameters, const std::string& what) {
  CylinderLayout layout;
  layout.radius_top = defined_or(parameters.radius_top, 1);
  layout.radius_bottom = defined_or(parameters.radius_bottom, 1);
  layout.height = or_default(parameters.height, 1);
  layout.radial_segments = floor_or_default(parameters.radial_segments, 8);
  layout.height_segments = floor_or_default(parameters.height_segments, 1);
  layout.open_ended = parameters.open_ended == 1;
  layout.theta_start = defined_or(parameters.theta_start, 0.0);
  layout.theta_length = defined_or(parameters.theta_length, M_PI * 2);

  GeneratedBuffers buffers;
  if (layout.radial_segments < 1 || layout.height_segments < 1) return buffers;
  check_vertex_budget((layout.radial_segments + 1) * (layout.height_segments + 3) + 2 * layout.radial_segments, what);
  generate_torso(buffers, layout);
  if (!layout.open_ended) {
    if (layout.radius_top > 0) generate_cap(buffers, layout, true);
    if (layout.radius_bottom > 0) generate_cap(buffers, layout, false);
  }
  return buffers;
}

GeneratedBuffers torus_buffers(const TorusParameters& parameters, const std::string& what) {
  const double radius = or_default(parameters.radius, 1);
  const double tube = or_default(parameters.tube, 0.4);
  const double radial_segments = floor_or_default(parameters.radial_segments, 8);
  const double tubular_segments = floor_or_default(parameters.tubular_segments, 6);
  const double arc = or_default(parameters.arc, M_PI * 2);
  GeneratedBuffers buffers;
  if (radial_segments < 1 || tubular_segments < 1) return buffers;
  check_vertex_budget((radial_segments + 1) * (tubular_segments + 1), what);

  for (double j = 0; j <= radial_segments; ++j) {
    for (double i = 0; i <= tubular_segments; ++i) {
      const double u = i / tubular_segments * arc;
      const double v = j / radial_segments * M_PI * 2;
      const glm::dvec3 vertex((radius + tube * std::cos(v)) * std::cos(u), (radius + tube * std::cos(v)) * std::sin(u),
                              tube * std::sin(v));
      push3(buffers.positions, vertex.x, vertex.y, vertex.z);
      // The normal points away from the tube's centre circle, which lies in z = 0.
      const glm::dvec3 center(radius * std::cos(u), radius * std::sin(u), 0.0);
      const glm::dvec3 normal = three_normalize(vertex - center);
      push3(buffers.normals, normal.x, normal.y, normal.z);
      buffers.uvs.push_back(static_cast<float>(i / tubular_segments));
      buffers.uvs.push_back(static_cast<float>(j / radial_segments));
    }
  }
  const uint32_t row = static_cast<uint32_t>(tubular_segments) + 1;
  for (uint32_t j = 1; j <= radial_segments; ++j) {
    for (uint32_t i = 1; i <= tubular_segments; ++i) {
      const uint32_t a = row * j + i - 1;
      const uint32_t b = row * (j - 1) + i - 1;
      const uint32_t c = row * (j - 1) + i;
      const uint32_t d = row * j + i;
      buffers.index.insert(buffers.index.end(), {a, b, d, b, c, d});
    }
  }
  return buffers;
}

}  // namespace glint
