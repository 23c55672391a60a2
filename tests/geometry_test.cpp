// The r92 geometry generators and the legacy Geometry conversion, checked
// against values worked out here from three.js's formulas.
#include <cmath>

#include <gtest/gtest.h>

#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {
namespace {

glm::vec3 vertex3(const std::vector<float>& data, size_t vertex) {
  return glm::vec3(data[3 * vertex], data[3 * vertex + 1], data[3 * vertex + 2]);
}
glm::vec2 vertex2(const std::vector<float>& data, size_t vertex) {
  return glm::vec2(data[2 * vertex], data[2 * vertex + 1]);
}

void expect_near3(const glm::vec3& actual, const glm::dvec3& expected, double tolerance = 1e-6) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

Geometry legacy_of(const GeneratedBuffers& buffers) {
  LegacyGeometry legacy = legacy_from_buffers(buffers);
  merge_vertices(legacy);
  return legacy_triangle_geometry(legacy);
}

// The (p, q) torus knot curve of r92, written out independently.
glm::dvec3 knot_curve(double u, double p, double q, double radius) {
  const double r = radius * (2 + std::cos(q / p * u)) * 0.5;
  return glm::dvec3(r * std::cos(u), r * std::sin(u), radius * std::sin(q / p * u) * 0.5);
}

TEST(TorusKnot, FirstRingFollowsTheCurveFrame) {
  const double radius = 1, tube = 0.3;
  const GeneratedBuffers knot = torus_knot_buffers({radius, tube, 100, 20, absent(), absent()}, "knot");
  EXPECT_EQ(knot.vertex_count(), 101u * 21u);
  EXPECT_EQ(knot.index.size(), 100u * 20u * 6u);

  // At u = 0 the frame is built from the curve point and one 0.01 further on.
  const glm::dvec3 p1 = knot_curve(0, 2, 3, radius);
  const glm::dvec3 p2 = knot_curve(0.01, 2, 3, radius);
  const glm::dvec3 tangent = p2 - p1;
  const glm::dvec3 binormal = glm::normalize(glm::cross(tangent, p2 + p1));
  const glm::dvec3 normal = glm::normalize(glm::cross(glm::cross(tangent, p2 + p1), tangent));
  for (int j : {0, 5, 20}) {
    const double v = j / 20.0 * 2 * M_PI;
    const glm::dvec3 expected = p1 - tube * std::cos(v) * normal + tube * std::sin(v) * binormal;
    expect_near3(vertex3(knot.positions, j), expected);
    expect_near3(vertex3(knot.normals, j), glm::normalize(expected - p1));
    EXPECT_EQ(vertex2(knot.uvs, j), glm::vec2(0.0f, j / 20.0f));
  }
  // The first vertex of ring 0 sits at radius 1.5 - tube on the x axis side.
  EXPECT_NEAR(knot.positions[0], 1.5 - tube * normal.x, 1e-6);
  // r92's quad order: (a, b, d), (b, c, d) with rings of radialSegments + 1.
  EXPECT_EQ(std::vector<uint32_t>(knot.index.begin(), knot.index.begin() + 6),
            (std::vector<uint32_t>{0, 21, 1, 21, 22, 1}));
}

TEST(TorusKnot, DefaultsAreR92s) {
  // r92 (after "standardize default values"): radius 1, tube 0.4, 64 x 8, p 2, q 3.
  const GeneratedBuffers knot =
      torus_knot_buffers({absent(), absent(), absent(), absent(), absent(), absent()}, "knot");
  EXPECT_EQ(knot.vertex_count(), 65u * 9u);
  const glm::dvec3 p1 = knot_curve(0, 2, 3, 1);
  EXPECT_NEAR(glm::length(glm::dvec3(vertex3(knot.positions, 0)) - p1), 0.4, 1e-6);
}

TEST(TorusKnot, LegacyFormIsNonIndexedWithMergedPositions) {
  const GeneratedBuffers buffers = torus_knot_buffers({1, 0.3, 100, 20, absent(), absent()}, "knot");
  const Geometry legacy = legacy_of(buffers);
  EXPECT_TRUE(legacy.index.empty());
  EXPECT_EQ(legacy.vertex_count, 100u * 20u * 2u * 3u);
  ASSERT_NE(legacy.find("position"), nullptr);
  ASSERT_NE(legacy.find("normal"), nullptr);
  ASSERT_NE(legacy.find("uv"), nullptr);
  const VertexAttribute& color = *legacy.find("color");
  for (float component : color.data) ASSERT_EQ(component, 1.0f);
  EXPECT_EQ(color.data.size(), legacy.vertex_count * 3u);

  const auto& position = legacy.find("position")->data;
  const auto& normal = legacy.find("normal")->data;
  const auto& uv = legacy.find("uv")->data;
  // Face 0 is buffer triangle (0, 21, 1), drawn in that order.
  EXPECT_EQ(vertex3(position, 0), vertex3(buffers.positions, 0));
  EXPECT_EQ(vertex3(position, 1), vertex3(buffers.positions, 21));
  EXPECT_EQ(vertex3(position, 2), vertex3(buffers.positions, 1));
  EXPECT_EQ(vertex2(uv, 1), vertex2(buffers.uvs, 21));

  // The last quad column closes the knot: ring 100 merges into ring 0 and
  // takes ring 0's position, while normals and uvs stay the face's own.
  const size_t last_face = (99 * 20) * 2;  // j = 100, i = 1: (a, b, d) with b on ring 100
  const size_t ring100 = 100 * 21;
  EXPECT_EQ(vertex3(position, last_face * 3 + 1), vertex3(buffers.positions, 0));
  EXPECT_EQ(vertex3(normal, last_face * 3 + 1), vertex3(buffers.normals, ring100));
  EXPECT_EQ(vertex2(uv, last_face * 3 + 1), glm::vec2(1.0f, 0.0f));
}

TEST(TorusKnot, BufferFormKeepsItsIndexAndNoColor) {
  const Geometry geometry = buffer_geometry(torus_knot_buffers({1, 0.3, 8, 4, absent(), absent()}, "knot"));
  EXPECT_EQ(geometry.vertex_count, 9u * 5u);
  EXPECT_EQ(geometry.index.size(), 8u * 4u * 6u);
  EXPECT_EQ(geometry.find("color"), nullptr);
  EXPECT_EQ(geometry.find("uv")->item_size, 2);
}

TEST(Sphere, VerticesUvsAndPoleTriangles) {
  const double radius = 0.8;
  const GeneratedBuffers sphere = sphere_buffers({radius, 8, 6, absent(), absent(), absent(), absent()}, "sphere");
  EXPECT_EQ(sphere.vertex_count(), 9u * 7u);
  // The pole rows lose one triangle per quad: 8 * 6 * 2 - 2 * 8.
  EXPECT_EQ(sphere.index.size(), (8u * 6u * 2u - 16u) * 3u);
  // Vertex 0 is the north pole: (-r cos 0 sin 0, r cos 0, r sin 0 sin 0).
  EXPECT_EQ(vertex3(sphere.positions, 0), glm::vec3(0.0f, 0.8f, 0.0f));
  EXPECT_EQ(vertex3(sphere.normals, 0), glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(vertex2(sphere.uvs, 0), glm::vec2(0.0f, 1.0f));
  // Row 1, column 2: theta = pi / 6, phi = pi / 2.
  const double theta = M_PI / 6, phi = M_PI / 2;
  const glm::dvec3 expected(-radius * std::cos(phi) * std::sin(theta), radius * std::cos(theta),
                            radius * std::sin(phi) * std::sin(theta));
  expect_near3(vertex3(sphere.positions, 9 + 2), expected);
  expect_near3(vertex3(sphere.normals, 9 + 2), expected / radius);
  EXPECT_FLOAT_EQ(sphere.uvs[2 * 11], 0.25f);
  EXPECT_FLOAT_EQ(sphere.uvs[2 * 11 + 1], static_cast<float>(1 - 1.0 / 6));
  // The first triangle is (b, c, d) of the first quad: the top one is degenerate.
  EXPECT_EQ(std::vector<uint32_t>(sphere.index.begin(), sphere.index.begin() + 3), (std::vector<uint32_t>{0, 9, 10}));
  // The second row has both: (a, b, d) = (10, 9, 19), then (b, c, d) = (9, 18, 19).
  const size_t second_row = 8 * 3;
  EXPECT_EQ(std::vector<uint32_t>(sphere.index.begin() + second_row, sphere.index.begin() + second_row + 6),
            (std::vector<uint32_t>{10, 9, 19, 9, 18, 19}));
}

TEST(Sphere, DefaultsAndMinimums) {
  EXPECT_EQ(sphere_buffers({absent(), absent(), absent(), absent(), absent(), absent(), absent()}, "s").vertex_count(),
            9u * 7u);
  // widthSegments is at least 3 and heightSegments at least 2.
  EXPECT_EQ(sphere_buffers({1, 1, 1, absent(), absent(), absent(), absent()}, "s").vertex_count(), 4u * 3u);
}

TEST(Box, FacesGroupsAndFirstVertex) {
  const double width = 1, height = 2, depth = 3;
  const GeneratedBuffers box = box_buffers({width, height, depth, 2, 3, 1}, "box");
  // Faces: +-x use depth x height segments (1 x 3), +-y width x depth (2 x 1), +-z width x height (2 x 3).
  EXPECT_EQ(box.vertex_count(), 2u * (2 * 4 + 3 * 2 + 3 * 4));
  ASSERT_EQ(box.groups.size(), 6u);
  for (int face = 0; face < 6; ++face) EXPECT_EQ(box.groups[face].material_index, face);
  EXPECT_EQ(box.groups[0].count, 1u * 3u * 6u);
  // The +x face starts at its (u, v) = (-depth/2, -height/2) corner, flipped by udir = vdir = -1.
  EXPECT_EQ(vertex3(box.positions, 0), glm::vec3(width / 2, height / 2, depth / 2));
  EXPECT_EQ(vertex3(box.normals, 0), glm::vec3(1, 0, 0));
  EXPECT_EQ(vertex2(box.uvs, 0), glm::vec2(0, 1));
  // The -z face's normal points down -z.
  EXPECT_EQ(vertex3(box.normals, box.vertex_count() - 1), glm::vec3(0, 0, -1));

  // Legacy: every triangle drawn, 12 quads' worth for 1 x 1 x 1.
  const Geometry legacy = legacy_of(box_buffers({1, 1, 1, 1, 1, 1}, "box"));
  EXPECT_EQ(legacy.vertex_count, 36u);
}

TEST(Plane, GridOrder) {
  const GeneratedBuffers plane = plane_buffers({1.6, 1.0, 4, 2}, "plane");
  EXPECT_EQ(plane.vertex_count(), 5u * 3u);
  EXPECT_EQ(vertex3(plane.positions, 0), glm::vec3(-0.8f, 0.5f, 0.0f));
  EXPECT_EQ(vertex3(plane.positions, 14), glm::vec3(0.8f, -0.5f, 0.0f));
  EXPECT_EQ(vertex3(plane.normals, 7), glm::vec3(0, 0, 1));
  EXPECT_EQ(vertex2(plane.uvs, 14), glm::vec2(1, 0));
  EXPECT_EQ(std::vector<uint32_t>(plane.index.begin(), plane.index.begin() + 6),
            (std::vector<uint32_t>{0, 5, 1, 5, 6, 1}));
}

TEST(Cylinder, TorsoCapsAndSlopedNormals) {
  const double top = 0.5, bottom = 1, height = 2;
  const GeneratedBuffers cylinder = cylinder_buffers({top, bottom, height, 7, 3, -1, absent(), absent()}, "cylinder");
  EXPECT_EQ(cylinder.vertex_count(), 8u * 4u + 2u * (7u + 8u));
  ASSERT_EQ(cylinder.groups.size(), 3u);
  EXPECT_EQ(cylinder.groups[1].material_index, 1);
  EXPECT_EQ(cylinder.groups[2].material_index, 2);
  // Torso vertex 0: theta = 0, top row: (0, h/2, radiusTop), normal (0, slope, 1) normalized.
  EXPECT_EQ(vertex3(cylinder.positions, 0), glm::vec3(0.0f, 1.0f, 0.5f));
  const double slope = (bottom - top) / height;
  expect_near3(vertex3(cylinder.normals, 0), glm::normalize(glm::dvec3(0, slope, 1)));
  // r92 walks around first: the first quad is (row0[0], row1[0], row0[1]).
  EXPECT_EQ(std::vector<uint32_t>(cylinder.index.begin(), cylinder.index.begin() + 3),
            (std::vector<uint32_t>{0, 8, 1}));
  // The first top-cap vertex is a centre copy.
  EXPECT_EQ(vertex3(cylinder.positions, 32), glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(vertex2(cylinder.uvs, 32), glm::vec2(0.5f, 0.5f));

  EXPECT_EQ(cylinder_buffers({top, bottom, height, 7, 3, 1, absent(), absent()}, "open").vertex_count(), 8u * 4u);
}

TEST(Cylinder, ConeLegacyDropsDegenerateFacesAndTheirUvs) {
  // A cone's apex row collapses to one vertex, so each apex quad's (a, b, d)
  // triangle becomes degenerate and mergeVertices removes it with its uvs.
  const GeneratedBuffers cone = cylinder_buffers({0, 1, 2, 7, 3, -1, absent(), absent()}, "cone");
  const Geometry legacy = legacy_of(cone);
  EXPECT_EQ(legacy.vertex_count, (7u * 3u * 2u - 7u + 7u) * 3u);
  // Face 0 is now the original face 1: (b, c, d) = (row1[0], row1[1], row0[1]).
  const auto& uv = legacy.find("uv")->data;
  EXPECT_EQ(vertex2(uv, 0), vertex2(cone.uvs, 8));
  EXPECT_EQ(vertex2(uv, 1), vertex2(cone.uvs, 9));
  EXPECT_EQ(vertex2(uv, 2), vertex2(cone.uvs, 1));
  EXPECT_FLOAT_EQ(uv[1], static_cast<float>(1 - 1.0 / 3));
}

TEST(Torus, FirstVertexAndNormal) {
  const GeneratedBuffers torus = torus_buffers({1, 0.4, 8, 12, absent()}, "torus");
  EXPECT_EQ(torus.vertex_count(), 9u * 13u);
  EXPECT_EQ(vertex3(torus.positions, 0), glm::vec3(1.4f, 0.0f, 0.0f));
  EXPECT_EQ(vertex3(torus.normals, 0), glm::vec3(1.0f, 0.0f, 0.0f));
  // Vertex (j = 2, i = 0): v = pi / 2, so it sits on top of the tube.
  expect_near3(vertex3(torus.positions, 2 * 13), glm::dvec3(1.0, 0.0, 0.4));
  expect_near3(vertex3(torus.normals, 2 * 13), glm::dvec3(0.0, 0.0, 1.0));
  EXPECT_EQ(std::vector<uint32_t>(torus.index.begin(), torus.index.begin() + 6),
            (std::vector<uint32_t>{13, 0, 14, 0, 1, 14}));
}

TEST(Polyhedron, IcosahedronOnTheSphere) {
  const double radius = 1.5;
  const GeneratedBuffers ico = polyhedron_buffers(icosahedron_parameters(radius, 0), "ico");
  EXPECT_EQ(ico.vertex_count(), 60u);
  EXPECT_TRUE(ico.index.empty());
  for (uint32_t v = 0; v < ico.vertex_count(); ++v) {
    EXPECT_NEAR(glm::length(vertex3(ico.positions, v)), radius, 1e-6);
    EXPECT_NEAR(glm::length(vertex3(ico.normals, v)), 1.0, 1e-6);
  }
  // Face 0 is (0, 11, 5), pushed as (v[0][1], v[1][0], v[0][0]) = (11, 5, 0) at detail 0.
  const double t = (1 + std::sqrt(5.0)) / 2;
  const double scale = radius / std::sqrt(1 + t * t);
  expect_near3(vertex3(ico.positions, 0), glm::dvec3(-t, 0, 1) * scale);
  expect_near3(vertex3(ico.positions, 1), glm::dvec3(0, 1, t) * scale);
  expect_near3(vertex3(ico.positions, 2), glm::dvec3(-1, t, 0) * scale);
  // Each detail level splits every face into four.
  EXPECT_EQ(polyhedron_buffers(icosahedron_parameters(1, 2), "ico").vertex_count(), 60u * 16u);
  EXPECT_EQ(legacy_of(polyhedron_buffers(icosahedron_parameters(1, 1), "ico")).vertex_count, 60u * 4u);
}

TEST(Budget, AbsurdSegmentCountsAreRefused) {
  EXPECT_THROW(torus_knot_buffers({1, 0.3, 1e9, 1e9, absent(), absent()}, "knot"), SceneError);
  EXPECT_THROW(sphere_buffers({1, 1e5, 1e5, absent(), absent(), absent(), absent()}, "sphere"), SceneError);
  EXPECT_THROW(polyhedron_buffers(icosahedron_parameters(1, 20), "ico"), SceneError);
  EXPECT_THROW(plane_buffers({1, 1, 1e7, 1e7}, "plane"), SceneError);
  // Negative counts leave r92's loops empty rather than failing.
  EXPECT_EQ(torus_knot_buffers({1, 0.3, -5, 8, absent(), absent()}, "knot").vertex_count(), 0u);
}

TEST(Math, InverseAndNormalMatrixOfAScaledTransform) {
  const glm::dmat4 scaled = three_compose(glm::dvec3(1, 2, 3), glm::dvec4(0, 0, 0, 1), glm::dvec3(2, 4, 0.5));
  const glm::dmat4 inverse = three_inverse(scaled);
  const glm::dmat4 product = three_multiply(scaled, inverse);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(product[c][r], c == r ? 1.0 : 0.0, 1e-12);
  }
  const glm::dmat3 normal = three_normal_matrix(scaled);
  EXPECT_DOUBLE_EQ(normal[0][0], 0.5);
  EXPECT_DOUBLE_EQ(normal[1][1], 0.25);
  EXPECT_DOUBLE_EQ(normal[2][2], 2.0);
  EXPECT_EQ(three_inverse(glm::dmat4(0.0)), glm::dmat4(1.0));
}

}  // namespace
}  // namespace glint
