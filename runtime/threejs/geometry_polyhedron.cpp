// PolyhedronBufferGeometry (r92) and the platonic solids built on it. The
// result is non-indexed: every face is subdivided, pushed onto the sphere of
// the given radius, and given spherical uvs with r92's seam corrections.
#include <algorithm>
#include <cmath>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

// Vector3.lerp(v, alpha): x += (v.x - x) * alpha.
glm::dvec3 lerp(const glm::dvec3& from, const glm::dvec3& to, double alpha) {
  return glm::dvec3(from.x + (to.x - from.x) * alpha, from.y + (to.y - from.y) * alpha,
                    from.z + (to.z - from.z) * alpha);
}

// Angle around the y axis, counter-clockwise seen from above.
double azimuth(const glm::dvec3& vector) { return std::atan2(vector.z, -vector.x); }

// Angle above the xz plane.
double inclination(const glm::dvec3& vector) {
  return std::atan2(-vector.y, std::sqrt((vector.x * vector.x) + (vector.z * vector.z)));
}

void subdivide_face(std::vector<double>& vertices, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                    double detail) {
  const double columns = std::pow(2, detail);
  std::vector<std::vector<glm::dvec3>> grid;
  for (double i = 0; i <= columns; ++i) {
    const glm::dvec3 aj = lerp(a, c, i / columns);
    const glm::dvec3 bj = lerp(b, c, i / columns);
    const double rows = columns - i;
    std::vector<glm::dvec3> row;
    for (double j = 0; j <= rows; ++j) {
      if (j == 0 && i == columns) {
        row.push_back(aj);
      } else {
        row.push_back(lerp(aj, bj, j / rows));
      }
    }
    grid.push_back(std::move(row));
  }
  auto push = [&](const glm::dvec3& vertex) { vertices.insert(vertices.end(), {vertex.x, vertex.y, vertex.z}); };
  for (size_t i = 0; i < columns; ++i) {
    for (size_t j = 0; j < 2 * (columns - i) - 1; ++j) {
      const size_t k = j / 2;
      if (j % 2 == 0) {
        push(grid[i][k + 1]);
        push(grid[i + 1][k]);
        push(grid[i][k]);
      } else {
        push(grid[i][k + 1]);
        push(grid[i + 1][k + 1]);
        push(grid[i + 1][k]);
      }
    }
  }
}

void correct_uv(std::vector<double>& uvs, size_t stride, const glm::dvec3& vector, double face_azimuth) {
  if (face_azimuth < 0 && uvs[stride] == 1) uvs[stride] = uvs[stride] - 1;
  if (vector.x == 0 && vector.z == 0) uvs[stride] = face_azimuth / 2 / M_PI + 0.5;
}

}  // namespace

GeneratedBuffers polyhedron_buffers(const PolyhedronParameters& parameters, const std::string& what) {
  const double radius = or_default(parameters.radius, 1);
  // r92 uses 2^detail columns even for a fractional detail, and then reads
  // past its grid; glint rounds detail down instead. A negative detail gives
  // no faces, as in r92.
  const double detail = std::floor(or_default(parameters.detail, 0));
  if (detail < 0) return GeneratedBuffers{};
  const size_t face_count = parameters.indices.size() / 3;
  check_vertex_budget(static_cast<double>(face_count) * 3 * std::pow(4, detail), what);

  std::vector<double> vertices;
  auto vertex_at = [&](double index) -> glm::dvec3 {
    const double stride = index * 3;
    if (!(stride >= 0 && stride + 2 < parameters.vertices.size())) {
      throw SceneError(what + ": face index " + std::to_string(static_cast<long long>(index)) +
                       " is outside the vertex list");
    }
    const size_t s = static_cast<size_t>(stride);
    return glm::dvec3(parameters.vertices[s], parameters.vertices[s + 1], parameters.vertices[s + 2]);
  };
  for (size_t i = 0; i + 2 < parameters.indices.size(); i += 3) {
    subdivide_face(vertices, vertex_at(parameters.indices[i]), vertex_at(parameters.indices[i + 1]),
                   vertex_at(parameters.indices[i + 2]), detail);
  }
  for (size_t i = 0; i < vertices.size(); i += 3) {
    glm::dvec3 vertex = three_normalize(glm::dvec3(vertices[i], vertices[i + 1], vertices[i + 2]));
    vertices[i] = vertex.x * radius;
    vertices[i + 1] = vertex.y * radius;
    vertices[i + 2] = vertex.z * radius;
  }

  std::vector<double> uvs;
  for (size_t i = 0; i < vertices.size(); i += 3) {
    const glm::dvec3 vertex(vertices[i], vertices[i + 1], vertices[i + 2]);
    const double u = azimuth(vertex) / 2 / M_PI + 0.5;
    const double v = inclination(vertex) / M_PI + 0.5;
    uvs.push_back(u);
    uvs.push_back(1 - v);
  }
  // correctUVs: vertices on the seam or at a pole take their face's azimuth.
  for (size_t i = 0, j = 0; i + 8 < vertices.size(); i += 9, j += 6) {
    const glm::dvec3 a(vertices[i], vertices[i + 1], vertices[i + 2]);
    const glm::dvec3 b(vertices[i + 3], vertices[i + 4], vertices[i + 5]);
    const glm::dvec3 c(vertices[i + 6], vertices[i + 7], vertices[i + 8]);
    const glm::dvec3 sum = a + b + c;
    const glm::dvec3 centroid(sum.x * (1.0 / 3), sum.y * (1.0 / 3), sum.z * (1.0 / 3));
    const double face_azimuth = azimuth(centroid);
    correct_uv(uvs, j + 0, a, face_azimuth);
    correct_uv(uvs, j + 2, b, face_azimuth);
    correct_uv(uvs, j + 4, c, face_azimuth);
  }
  // correctSeam: a face straddling u = 0 / 1 moves its small u values up by one.
  for (size_t i = 0; i + 5 < uvs.size(); i += 6) {
    const double x0 = uvs[i], x1 = uvs[i + 2], x2 = uvs[i + 4];
    const double max = std::max({x0, x1, x2});
    const double min = std::min({x0, x1, x2});
    if (max > 0.9 && min < 0.1) {
      if (x0 < 0.2) uvs[i] += 1;
      if (x1 < 0.2) uvs[i + 2] += 1;
      if (x2 < 0.2) uvs[i + 4] += 1;
    }
  }

  GeneratedBuffers buffers;
  for (double value : vertices) buffers.positions.push_back(static_cast<float>(value));
  for (double value : uvs) buffers.uvs.push_back(static_cast<float>(value));
  // The normals start as a float32 copy of the positions and are then
  // normalized (BufferGeometry.normalizeNormals) from those float32 values.
  for (size_t i = 0; i < buffers.positions.size(); i += 3) {
    const glm::dvec3 normal = three_normalize(
        glm::dvec3(buffers.positions[i], buffers.positions[i + 1], buffers.positions[i + 2]));
    buffers.normals.insert(buffers.normals.end(), {static_cast<float>(normal.x), static_cast<float>(normal.y),
                                                   static_cast<float>(normal.z)});
  }
  return buffers;
}

PolyhedronParameters icosahedron_parameters(double radius, double detail) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  PolyhedronParameters parameters;
  parameters.vertices = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                         0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
  parameters.indices = {0, 11, 5, 0, 5, 1,  0, 1, 7,  0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                        4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3,
                        6, 8,  3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  parameters.radius = radius;
  parameters.detail = detail;
  return parameters;
}

PolyhedronParameters octahedron_parameters(double radius, double detail) {
  PolyhedronParameters parameters;
  parameters.vertices = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  parameters.indices = {0, 2, 4, 0, 4, 3, 0, 3, 5, 0, 5, 2, 1, 2, 5, 1, 5, 3, 1, 3, 4, 1, 4, 2};
  parameters.radius = radius;
  parameters.detail = detail;
  return parameters;
}

PolyhedronParameters tetrahedron_parameters(double radius, double detail) {
  PolyhedronParameters parameters;
  parameters.vertices = {1, 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1};
  parameters.indices = {2, 1, 0, 0, 3, 2, 1, 3, 0, 2, 3, 1};
  parameters.radius = radius;
  parameters.detail = detail;
  return parameters;
}

}  // namespace glint
