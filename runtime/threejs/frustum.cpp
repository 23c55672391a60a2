// three.js r92's frustum culling, operation for operation in double as the
// JavaScript computes it: Frustum.setFromMatrix, Plane.normalize,
// Sphere.applyMatrix4 and Frustum.intersectsSphere, and the bounding spheres
// of BufferGeometry.computeBoundingSphere and Sphere.setFromPoints.
#include "runtime/threejs/frustum.h"

#include <cmath>
#include <limits>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

// Math.max: NaN when either is NaN.
double js_max(double a, double b) { return std::isnan(a) || std::isnan(b) ? std::nan("") : a > b ? a : b; }
double js_min(double a, double b) { return std::isnan(a) || std::isnan(b) ? std::nan("") : a < b ? a : b; }

// Vector3.distanceToSquared.
double distance_squared(const glm::dvec3& a, const glm::dvec3& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

// Box3.getCenter: the origin for an empty box.
glm::dvec3 box_center(const glm::dvec3& min, const glm::dvec3& max) {
  if (max.x < min.x || max.y < min.y || max.z < min.z) return glm::dvec3(0.0);
  return glm::dvec3((min.x + max.x) * 0.5, (min.y + max.y) * 0.5, (min.z + max.z) * 0.5);
}

// Element i of three.js's column-major `elements`.
double element(const glm::dmat4& matrix, int i) { return matrix[i / 4][i % 4]; }

}  // namespace

glm::dmat4 three_screen_matrix(const Camera& camera) {
  const glm::dmat4 world = three_exact_or(camera.world_exact, camera.world);
  const glm::dmat4 projection = three_exact_or(camera.projection_exact, camera.projection);
  return three_multiply(projection, three_inverse(world));
}

BoundingSphere three_attribute_bounding_sphere(const std::vector<double>& array, int item_size) {
  const size_t count = item_size > 0 ? array.size() / item_size : 0;
  // getY and getZ read past a smaller item: undefined, which is NaN in arithmetic.
  const auto get = [&](size_t vertex, int component) {
    const size_t at = vertex * item_size + component;
    return at < array.size() ? array[at] : std::nan("");
  };
  const double infinity = std::numeric_limits<double>::infinity();
  glm::dvec3 min(infinity), max(-infinity);
  for (size_t i = 0; i < count; ++i) {
    for (int c = 0; c < 3; ++c) {
      const double value = get(i, c);
      if (value < min[c]) min[c] = value;
      if (value > max[c]) max[c] = value;
    }
  }
  BoundingSphere sphere;
  sphere.center = box_center(min, max);
  double max_radius_squared = 0;
  for (size_t i = 0; i < count; ++i) {
    max_radius_squared = js_max(max_radius_squared, distance_squared(sphere.center, glm::dvec3(get(i, 0), get(i, 1), get(i, 2))));
  }
  sphere.radius = std::sqrt(max_radius_squared);
  return sphere;
}

BoundingSphere three_points_bounding_sphere(const std::vector<glm::dvec3>& points) {
  const double infinity = std::numeric_limits<double>::infinity();
  glm::dvec3 min(infinity), max(-infinity);
  // Box3.expandByPoint: Vector3.min and max, with Math.min and Math.max.
  for (const glm::dvec3& point : points) {
    for (int c = 0; c < 3; ++c) {
      min[c] = js_min(min[c], point[c]);
      max[c] = js_max(max[c], point[c]);
    }
  }
  BoundingSphere sphere;
  sphere.center = box_center(min, max);
  double max_radius_squared = 0;
  for (const glm::dvec3& point : points) max_radius_squared = js_max(max_radius_squared, distance_squared(sphere.center, point));
  sphere.radius = std::sqrt(max_radius_squared);
  return sphere;
}

bool culled_by_frustum(const Mesh& mesh, const Camera& camera) {
  if (!mesh.frustum_culled || !mesh.geometry || !mesh.geometry->bounding_sphere) return false;
  const BoundingSphere& local = *mesh.geometry->bounding_sphere;

  // Sphere.applyMatrix4( object.matrixWorld ): Vector3.applyMatrix4 (with
  // its divide by w) for the centre, getMaxScaleOnAxis for the radius.
  const glm::dmat4 world = three_exact_or(mesh.world_exact, mesh.world);
  const auto w = [&](int i) { return element(world, i); };
  const glm::dvec3 c = local.center;
  const double inverse_w = 1 / (w(3) * c.x + w(7) * c.y + w(11) * c.z + w(15));
  const glm::dvec3 center((w(0) * c.x + w(4) * c.y + w(8) * c.z + w(12)) * inverse_w,
                          (w(1) * c.x + w(5) * c.y + w(9) * c.z + w(13)) * inverse_w,
                          (w(2) * c.x + w(6) * c.y + w(10) * c.z + w(14)) * inverse_w);
  const double scale_x = w(0) * w(0) + w(1) * w(1) + w(2) * w(2);
  const double scale_y = w(4) * w(4) + w(5) * w(5) + w(6) * w(6);
  const double scale_z = w(8) * w(8) + w(9) * w(9) + w(10) * w(10);
  const double radius = local.radius * std::sqrt(js_max(js_max(scale_x, scale_y), scale_z));

  // Frustum.setFromMatrix: each plane's components from the screen matrix's rows, normalized.
  const glm::dmat4 screen = three_screen_matrix(camera);
  const auto e = [&](int i) { return element(screen, i); };
  const double planes[6][4] = {
      {e(3) - e(0), e(7) - e(4), e(11) - e(8), e(15) - e(12)}, {e(3) + e(0), e(7) + e(4), e(11) + e(8), e(15) + e(12)},
      {e(3) + e(1), e(7) + e(5), e(11) + e(9), e(15) + e(13)}, {e(3) - e(1), e(7) - e(5), e(11) - e(9), e(15) - e(13)},
      {e(3) - e(2), e(7) - e(6), e(11) - e(10), e(15) - e(14)}, {e(3) + e(2), e(7) + e(6), e(11) + e(10), e(15) + e(14)},
  };
  for (const auto& plane : planes) {
    const double inverse_length = 1.0 / std::sqrt(plane[0] * plane[0] + plane[1] * plane[1] + plane[2] * plane[2]);
    const double nx = plane[0] * inverse_length, ny = plane[1] * inverse_length, nz = plane[2] * inverse_length;
    const double constant = plane[3] * inverse_length;
    // Frustum.intersectsSphere: out when the centre is farther than the radius behind one plane.
    const double distance = nx * center.x + ny * center.y + nz * center.z + constant;
    if (distance < -radius) return true;
  }
  return false;
}

}  // namespace glint
