// three.js r92's frustum culling (WebGLRenderer.projectObject): an object
// whose geometry's bounding sphere lies outside the camera's frustum is not
// drawn at all, unless it sets frustumCulled to false.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "runtime/scene.h"

namespace glint {

// _projScreenMatrix: camera.projectionMatrix × camera.matrixWorldInverse, in double.
glm::dmat4 three_screen_matrix(const Camera& camera);

// BufferGeometry.computeBoundingSphere over a 'position' attribute's stored
// values (itemSize per vertex, read with getX/getY/getZ as r92 does).
BoundingSphere three_attribute_bounding_sphere(const std::vector<double>& array, int item_size);
// Geometry.computeBoundingSphere: Sphere.setFromPoints over the vertices.
BoundingSphere three_points_bounding_sphere(const std::vector<glm::dvec3>& points);

// Whether r92 leaves `mesh` out when drawing through `camera`
// (Frustum.intersectsObject is false). Never for a mesh with frustum_culled
// false or a geometry without a bounding sphere.
bool culled_by_frustum(const Mesh& mesh, const Camera& camera);

}  // namespace glint
