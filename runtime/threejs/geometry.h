// three.js r92's geometry, reproduced operation for operation: the
// *BufferGeometry generators, the legacy Geometry built from them
// (fromBufferGeometry + mergeVertices), the renderer's conversion of that
// Geometry back to drawable buffers (DirectGeometry), and the float64
// matrix math three.js does on JS numbers. Values are computed in double,
// in the same order as the JavaScript, and rounded to float32 only where
// three.js stores them in a Float32Array, so results match the browser's bits.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "runtime/scene.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

// Refuse geometry that would take more vertices than this (a typo such as
// 1e9 segments must fail with a message, not exhaust memory).
constexpr double kMaxGeneratedVertices = 4.0e6;

// A BufferGeometry as a generator leaves it: float32 attributes, an index
// (empty when the geometry is non-indexed) and r92's groups.
struct GeneratedBuffers {
  struct Group {
    uint32_t start = 0, count = 0;
    int material_index = 0;
  };
  std::vector<float> positions;  // 3 per vertex
  std::vector<float> normals;    // 3 per vertex
  std::vector<float> uvs;        // 2 per vertex
  std::vector<uint32_t> index;
  std::vector<Group> groups;
  uint32_t vertex_count() const { return static_cast<uint32_t>(positions.size() / 3); }
};

// Constructor arguments as ObjectLoader passes them. Absent JSON fields stay
// NaN here and take r92's defaults inside the generator ("x || default").
struct TorusKnotParameters {
  double radius, tube, tubular_segments, radial_segments, p, q;
};
struct SphereParameters {
  double radius, width_segments, height_segments, phi_start, phi_length, theta_start, theta_length;
};
struct BoxParameters {
  double width, height, depth, width_segments, height_segments, depth_segments;
};
struct PlaneParameters {
  double width, height, width_segments, height_segments;
};
struct CylinderParameters {
  double radius_top, radius_bottom, height, radial_segments, height_segments;
  int open_ended;  // -1 absent, 0 false, 1 true
  double theta_start, theta_length;
};
struct TorusParameters {
  double radius, tube, radial_segments, tubular_segments, arc;
};
struct PolyhedronParameters {
  std::vector<double> vertices;
  std::vector<double> indices;
  double radius, detail;
};

// A parameter that was absent from the JSON.
double absent();
bool is_absent(double value);
// JavaScript's `value || fallback` for a number (absent, 0 and NaN fall back).
double or_default(double value, double fallback);
// `Math.floor( value ) || fallback`.
double floor_or_default(double value, double fallback);
// `value !== undefined ? value : fallback`.
double defined_or(double value, double fallback);
// Throws SceneError naming `what` when `count` vertices are too many.
void check_vertex_budget(double count, const std::string& what);

// Each throws SceneError (naming `what`) when the parameters would produce
// more than kMaxGeneratedVertices vertices.
GeneratedBuffers torus_knot_buffers(const TorusKnotParameters& parameters, const std::string& what);
GeneratedBuffers sphere_buffers(const SphereParameters& parameters, const std::string& what);
GeneratedBuffers box_buffers(const BoxParameters& parameters, const std::string& what);
GeneratedBuffers plane_buffers(const PlaneParameters& parameters, const std::string& what);
GeneratedBuffers cylinder_buffers(const CylinderParameters& parameters, const std::string& what);
GeneratedBuffers torus_buffers(const TorusParameters& parameters, const std::string& what);
GeneratedBuffers polyhedron_buffers(const PolyhedronParameters& parameters, const std::string& what);
PolyhedronParameters icosahedron_parameters(double radius, double detail);
PolyhedronParameters octahedron_parameters(double radius, double detail);
PolyhedronParameters tetrahedron_parameters(double radius, double detail);

// r92's legacy Geometry: shared vertices and faces that carry their own
// vertex normals and uvs.
// The corners' normals and uvs are held in place, not each in a vector of
// its own: a finely tessellated knot has a million faces.
struct LegacyFace {
  uint32_t a = 0, b = 0, c = 0;
  glm::dvec3 normal{0.0};          // face.normal (computeFaceNormals)
  std::array<glm::dvec3, 3> vertex_normals{};  // meaningful when has_vertex_normals
  bool has_vertex_normals = false;
  int material_index = 0;
};
struct LegacyGeometry {
  std::vector<glm::dvec3> vertices;
  std::vector<LegacyFace> faces;
  std::vector<std::array<glm::dvec2, 3>> face_vertex_uvs;  // faceVertexUvs[0]: one per face, or empty
};

// Geometry.fromBufferGeometry.
LegacyGeometry legacy_from_buffers(const GeneratedBuffers& buffers);
// Geometry.mergeVertices: returns the number of vertices removed.
size_t merge_vertices(LegacyGeometry& geometry);

// What WebGLGeometries draws for a Mesh with a legacy Geometry
// (DirectGeometry.fromGeometry, then BufferGeometry.fromDirectGeometry):
// non-indexed, three vertices per face; `color` is always present.
Geometry legacy_triangle_geometry(const LegacyGeometry& geometry);
// What it draws for Points and Lines (BufferGeometry.setFromObject): the
// vertex list in order.
Geometry legacy_vertex_list_geometry(const LegacyGeometry& geometry);
// An indexed BufferGeometry from generated buffers.
Geometry buffer_geometry(const GeneratedBuffers& buffers);

// ---- reading geometry JSON (geometry_json.cpp) ----

// One entry of the JSON's `geometries`, ready to draw. Legacy Geometry is
// drawn differently by Meshes (triangles) and by Points and Lines (the
// vertex list), so both forms are kept.
struct LoadedGeometry {
  bool legacy = false;
  std::shared_ptr<Geometry> triangles;    // what a Mesh draws
  std::shared_ptr<Geometry> vertex_list;  // what Points and Lines draw (legacy only; else == triangles)
};
// Throws SceneError naming the geometry for anything it cannot read.
LoadedGeometry load_geometry_json(const nlohmann::json& data);

// Field readers that throw SceneError "<what>: '<key>' must be …".
double json_number(const nlohmann::json& object, const char* key, const std::string& what);  // absent() if missing
bool json_bool(const nlohmann::json& object, const char* key, bool fallback, const std::string& what);
std::string json_string(const nlohmann::json& object, const char* key, const std::string& fallback,
                        const std::string& what);
// "TorusKnotGeometry 'name' (uuid)", for messages.
std::string describe_json_entry(const nlohmann::json& object, const std::string& kind);

// ---- three.js's float64 math (Vector3, Matrix3, Matrix4, Quaternion) ----

// Vector3.normalize(): multiplies by 1 / (length || 1).
glm::dvec3 three_normalize(const glm::dvec3& vector);
// Vector3.crossVectors(a, b).
glm::dvec3 three_cross(const glm::dvec3& a, const glm::dvec3& b);

// Matrices are glm column-major, so element i of three.js's `elements` is
// matrix[i / 4][i % 4].
glm::dmat4 three_matrix_from_elements(const double* elements16);
// The float64 matrix when it is what the float32 one was rounded from;
// otherwise (a Mesh or Camera built by hand) the float32 one.
glm::dmat4 three_exact_or(const glm::dmat4& exact, const glm::mat4& rounded);
glm::dmat4 three_multiply(const glm::dmat4& a, const glm::dmat4& b);  // multiplyMatrices(a, b)
glm::dmat4 three_inverse(const glm::dmat4& matrix);                   // getInverse; identity if singular
glm::dmat3 three_normal_matrix(const glm::dmat4& matrix);             // Matrix3.getNormalMatrix
glm::dvec4 three_quaternion_from_euler(const glm::dvec3& angles, const std::string& order);  // (x, y, z, w)
glm::dmat4 three_compose(const glm::dvec3& position, const glm::dvec4& quaternion, const glm::dvec3& scale);
glm::dmat4 three_make_perspective(double left, double right, double top, double bottom, double near, double far);
glm::dmat4 three_make_orthographic(double left, double right, double top, double bottom, double near,
                                   double far);

// ---- cameras (camera.cpp) ----

struct CameraParameters {
  bool perspective = true;
  double fov = 50, aspect = 1, zoom = 1, near = 0.1, far = 2000;
  double left = -1, right = 1, top = 1, bottom = -1;
};
// PerspectiveCamera / OrthographicCamera.updateProjectionMatrix (no view
// offset, filmOffset 0).
glm::dmat4 three_projection(const CameraParameters& camera);
// Fills camera's fields, projection and projection_exact from `parameters`.
void set_camera_projection(Camera& camera, const CameraParameters& parameters);
// The parameters `camera` was made with, to change one (the aspect, the planes) and set again.
CameraParameters camera_parameters(const Camera& camera);

}  // namespace glint
