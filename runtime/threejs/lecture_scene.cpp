// The lecture's example scene (lecture/README.md), built the way its page
// builds it with three.js r92.
#include "runtime/threejs/geometry.h"
#include "runtime/scene.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

namespace {

// THREE.TorusKnotGeometry( 1, 0.3, 100, 20 ), p = 2, q = 3, as r92 draws it:
// built once, since tessellating and merging it costs more than a small
// frame. Each scene gets its own copy, with a serial of its own.
const Geometry& lecture_knot() {
  static const Geometry knot = [] {
    LegacyGeometry legacy = legacy_from_buffers(torus_knot_buffers({1, 0.3, 100, 20, absent(), absent()}, "lecture knot"));
    merge_vertices(legacy);
    Geometry geometry = legacy_triangle_geometry(legacy);
    geometry.uuid = "lecture-torus-knot";
    geometry.type = "TorusKnotGeometry";
    return geometry;
  }();
  return knot;
}

}  // namespace

Scene lecture_scene(int frame, const std::string& vertex_shader, const std::string& fragment_shader) {
  Scene scene;
  scene.source = "the lecture scene";
  scene.background = glm::vec3(0.0f);
  // The scene itself sits at the origin; its children's world matrices are
  // multiplied by its identity matrix, as updateMatrixWorld does.
  const glm::dmat4 scene_world(1.0);
  const glm::dvec4 no_rotation(0, 0, 0, 1);

  auto geometry = std::make_shared<Geometry>(lecture_knot());
  scene.geometries.push_back(geometry);

  auto material = std::make_shared<Material>();
  material->uuid = "lecture-shader-material";
  material->type = "ShaderMaterial";
  material->vertex_colors = true;
  material->vertex_shader = vertex_shader;
  material->fragment_shader = fragment_shader;
  material->uniforms = nlohmann::json::parse(R"({"light_position": {"type": "v3", "value": {"x": 5, "y": 5, "z": 5}}})");
  scene.materials.push_back(material);

  // THREE.PerspectiveCamera( 45, 1, 1, 1000 ) at (0, 0, 5).
  Camera camera;
  camera.uuid = "lecture-camera";
  CameraParameters parameters;
  parameters.fov = 45;
  parameters.aspect = 1;
  parameters.near = 1;
  parameters.far = 1000;
  set_camera_projection(camera, parameters);
  camera.world_exact = three_multiply(scene_world, three_compose(glm::dvec3(0, 0, 5), no_rotation, glm::dvec3(1.0)));
  camera.world = glm::mat4(camera.world_exact);
  scene.cameras.push_back(camera);

  Light light;
  light.uuid = "lecture-point-light";
  light.type = "PointLight";
  light.world = glm::mat4(three_multiply(scene_world, three_compose(glm::dvec3(5, 5, 5), no_rotation, glm::dvec3(1.0))));
  scene.lights.push_back(light);

  // Each frame the page adds 0.01 to rotation.x and rotation.y; the
  // quaternion comes from the Euler angles (order XYZ) and the matrix from
  // compose(), as Object3D.updateMatrix does.
  const double angle = 0.01 * frame;
  Mesh mesh;
  mesh.uuid = "lecture-torus-knot-mesh";
  mesh.name = "torus_knot";
  mesh.geometry = geometry;
  mesh.material = material;
  mesh.world_exact = three_multiply(
      scene_world, three_compose(glm::dvec3(0.0), three_quaternion_from_euler(glm::dvec3(angle, angle, 0), "XYZ"),
                                 glm::dvec3(1.0)));
  mesh.world = glm::mat4(mesh.world_exact);
  scene.meshes.push_back(mesh);
  return scene;
}

namespace {

// Geometry generators in r92 are legacy Geometry: merged, then drawn non-indexed.
std::shared_ptr<Geometry> varied_geometry(const LectureVariation& variation, const std::string& source_name) {
  GeneratedBuffers buffers;
  if (variation.geometry == "sphere") {
    buffers = sphere_buffers(
        {1, variation.width_segments, variation.height_segments, absent(), absent(), absent(), absent()}, source_name);
  } else {
    buffers = torus_knot_buffers(
        {1, 0.3, variation.tubular_segments, variation.radial_segments, absent(), absent()}, source_name);
  }
  LegacyGeometry legacy = legacy_from_buffers(buffers);
  merge_vertices(legacy);
  auto geometry = std::make_shared<Geometry>(legacy_triangle_geometry(legacy));
  geometry->uuid = "lecture-varied-geometry";
  geometry->type = variation.geometry == "sphere" ? "SphereGeometry" : "TorusKnotGeometry";
  return geometry;
}

nlohmann::json vector_uniform(glm::vec3 value) {
  return {{"type", "v3"}, {"value", {{"x", value.x}, {"y", value.y}, {"z", value.z}}}};
}

}  // namespace

void vary_lecture_scene(Scene& scene, const LectureVariation& variation, const std::string& source_name) {
  const LectureVariation lecture;
  if (variation.geometry != lecture.geometry || variation.tubular_segments != lecture.tubular_segments ||
      variation.radial_segments != lecture.radial_segments) {
    auto geometry = varied_geometry(variation, source_name);
    scene.geometries = {geometry};
    for (Mesh& mesh : scene.meshes) mesh.geometry = geometry;
  }
  for (auto& material : scene.materials) {
    material->uniforms["light_position"] = vector_uniform(variation.light_position);
    if (variation.camera_position) {
      material->uniforms["camera_position"] = vector_uniform(*variation.camera_position);
      material->uniforms["eye_position"] = vector_uniform(*variation.camera_position);
    }
  }
  for (Light& light : scene.lights) light.world[3] = glm::vec4(variation.light_position, 1.0f);
  if (!variation.camera_position) return;
  for (Camera& camera : scene.cameras) {
    camera.world_exact =
        three_compose(glm::dvec3(*variation.camera_position), glm::dvec4(0, 0, 0, 1), glm::dvec3(1.0));
    camera.world = glm::mat4(camera.world_exact);
  }
}

}  // namespace glint
