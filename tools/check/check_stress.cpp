// Building the stress cases with runtime's scene API: each is a copy of the
// scene with its materials' uniforms, matrices, camera or geometry changed.
#include "tools/check/check_stress.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>

#include "runtime/threejs/geometry.h"
#include "runtime/threejs/uniforms.h"

namespace glint {

namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The student's own uniforms of a mesh's programs, first stage that declares each.
std::vector<const Variable*> student_uniforms(const MeshPrograms& programs) {
  std::vector<const Variable*> uniforms;
  for (const Program* program : {programs.vertex, programs.fragment}) {
    if (program == nullptr) continue;
    for (const Variable& uniform : program->uniforms) {
      if (uniform.from_prelude) continue;
      const bool known = std::any_of(uniforms.begin(), uniforms.end(),
                                     [&](const Variable* seen) { return seen->name == uniform.name; });
      if (!known) uniforms.push_back(&uniform);
    }
  }
  return uniforms;
}

bool is_light_uniform(const Variable& uniform) {
  return lower(uniform.name).find("light") != std::string::npos && uniform.type.base == Type::Base::Float &&
         !uniform.type.is_matrix() && !uniform.type.is_array() && uniform.type.vector_size >= 3;
}

bool is_shininess_uniform(const Variable& uniform) {
  const std::string name = lower(uniform.name);
  const bool scalar = uniform.type.base == Type::Base::Float && uniform.type.vector_size == 1 &&
                      !uniform.type.is_matrix() && !uniform.type.is_array();
  return scalar && (name.find("shin") != std::string::npos || name.find("exponent") != std::string::npos ||
                    name.find("gloss") != std::string::npos || name.find("power") != std::string::npos ||
                    name.find("rough") != std::string::npos || name == "n" || name == "m");
}

nlohmann::json vector_value(const glm::dvec3& value, int size) {
  nlohmann::json array = {value.x, value.y, value.z};
  if (size == 4) array.push_back(1.0);
  return nlohmann::json{{"value", array}};
}

// Gives every mesh its own copy of its material, so a case can change uniforms.
void own_materials(Scene& scene) {
  for (Mesh& mesh : scene.meshes) {
    if (mesh.material) mesh.material = std::make_shared<Material>(*mesh.material);
  }
}

Material& material_of(Mesh& mesh) { return const_cast<Material&>(*mesh.material); }

glm::dvec3 first_vertex(const Mesh& mesh, const char* attribute) {
  const VertexAttribute* values = mesh.geometry ? mesh.geometry->find(attribute) : nullptr;
  if (values == nullptr || values->data.size() < 3 || values->item_size < 3) return glm::dvec3(0.0);
  return glm::dvec3(values->data[0], values->data[1], values->data[2]);
}

void set_world(Mesh& mesh, const glm::dmat4& world) {
  mesh.world_exact = world;
  mesh.world = glm::mat4(world);
}

std::shared_ptr<Geometry> triangle_geometry(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                            const std::string& type) {
  auto geometry = std::make_shared<Geometry>();
  geometry->type = type;
  geometry->uuid = "stress-" + type;
  geometry->vertex_count = static_cast<uint32_t>(positions.size());
  VertexAttribute position{"position", 3, {}}, normal{"normal", 3, {}}, uv{"uv", 2, {}}, color{"color", 3, {}};
  for (size_t i = 0; i < positions.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      position.data.push_back(positions[i][c]);
      normal.data.push_back(normals[i][c]);
      color.data.push_back(1.0f);
    }
    uv.data.push_back(0.5f);
    uv.data.push_back(0.5f);
  }
  geometry->attributes = {position, normal, uv, color};
  return geometry;
}

// A mesh in front of the camera, drawn with mesh 0's material and programs.
void add_mesh(StressCase& stress, std::shared_ptr<Geometry> geometry, const glm::dmat4& world) {
  Mesh mesh = stress.scene.meshes.front();
  mesh.name = geometry->type;
  mesh.geometry = geometry;
  set_world(mesh, world);
  stress.scene.geometries.push_back(geometry);
  stress.scene.meshes.push_back(mesh);
  stress.programs.push_back(stress.programs.front());
}

// Where the camera looks, some distance ahead of it.
glm::dvec3 camera_target(const Camera& camera, double distance) {
  const glm::dvec3 eye(camera.world_exact[3]);
  const glm::dvec3 forward = -glm::dvec3(camera.world_exact[2]);
  return eye + distance * glm::normalize(forward);
}

}  // namespace

std::vector<StressCase> make_stress_cases(const Scene& scene, const Camera& camera,
                                          const std::vector<MeshPrograms>& programs, std::vector<std::string>& notes) {
  std::vector<StressCase> cases;
  if (scene.meshes.empty() || programs.empty() || programs.front().vertex == nullptr) {
    notes.push_back("--stress: the scene has no drawable mesh");
    return cases;
  }
  const auto base = [&](const std::string& name, const std::string& description) {
    StressCase stress{name, description, scene, camera, programs};
    own_materials(stress.scene);
    return stress;
  };
  const std::vector<const Variable*> uniforms = student_uniforms(programs.front());
  const Mesh& first_mesh = scene.meshes.front();
  const MeshTransforms transforms = mesh_transforms(first_mesh, camera);
  const glm::dvec3 vertex = first_vertex(first_mesh, "position");
  const glm::dvec3 normal = first_vertex(first_mesh, "normal");
  const glm::dvec3 view_point = glm::dvec3(glm::dmat4(transforms.model_view) * glm::dvec4(vertex, 1.0));
  const glm::dvec3 world_point = glm::dvec3(first_mesh.world_exact * glm::dvec4(vertex, 1.0));
  glm::dvec3 view_normal = glm::dmat3(transforms.normal) * normal;
  if (glm::length(view_normal) > 0.0) view_normal = glm::normalize(view_normal);

  bool has_light = false;
  for (const Variable* uniform : uniforms) has_light = has_light || is_light_uniform(*uniform);
  const auto with_light = [&](const std::string& name, const std::string& description, const glm::dvec3& where) {
    StressCase stress = base(name, description);
    for (Mesh& mesh : stress.scene.meshes) {
      for (const Variable* uniform : uniforms) {
        if (is_light_uniform(*uniform)) material_of(mesh).uniforms[uniform->name] = vector_value(where, uniform->type.vector_size);
      }
    }
    cases.push_back(std::move(stress));
  };
  if (has_light) {
    with_light("light-on-surface", "the light uniform at a vertex of the surface (view space): L = 0 there", view_point);
    with_light("light-on-surface-world", "the light uniform at a vertex of the surface (world space)", world_point);
    with_light("light-at-camera", "the light uniform at the eye (view-space origin): L = V, H = V", glm::dvec3(0.0));
    with_light("light-behind", "the light uniform behind the surface (N.L < 0)", view_point - 100.0 * view_normal);
    with_light("light-denormal", "the light uniform at denormal coordinates (1e-40)", glm::dvec3(1e-40, 1e-40, 1e-40));
  } else {
    notes.push_back("--stress: no vec3/vec4 uniform named like 'light'; the light cases are left out");
  }

  bool has_shininess = false;
  for (const Variable* uniform : uniforms) {
    if (!is_shininess_uniform(*uniform)) continue;
    has_shininess = true;
    for (double value : {0.0, 1.0, 1e3, 1e4}) {
      char name[64];
      std::snprintf(name, sizeof name, "%s=%g", uniform->name.c_str(), value);
      StressCase stress = base(name, "the uniform " + uniform->name + " set to " + name);
      for (Mesh& mesh : stress.scene.meshes) material_of(mesh).uniforms[uniform->name] = nlohmann::json{{"value", value}};
      cases.push_back(std::move(stress));
    }
  }
  if (!has_shininess) notes.push_back("--stress: no float uniform named like 'shininess'; the shininess cases are left out");

  const auto with_model = [&](const std::string& name, const std::string& description, const glm::dvec3& scale) {
    StressCase stress = base(name, description);
    for (Mesh& mesh : stress.scene.meshes) {
      set_world(mesh, mesh.world_exact * three_compose(glm::dvec3(0.0), glm::dvec4(0, 0, 0, 1), scale));
    }
    cases.push_back(std::move(stress));
  };
  with_model("model-scale-1e-6", "model matrix scaled by 1e-6 (near-singular; normalMatrix is huge)", glm::dvec3(1e-6));
  with_model("model-mirrored", "model matrix mirrored in x (determinant < 0)", glm::dvec3(-1.0, 1.0, 1.0));
  with_model("coordinates-1e20", "model matrix scaled by 1e20 (coordinates of 1e20)", glm::dvec3(1e20));
  with_model("coordinates-1e-20", "model matrix scaled by 1e-20 (coordinates of 1e-20)", glm::dvec3(1e-20));

  {
    StressCase stress = base("near-far-1e6", "camera near plane at far / 1e6");
    CameraParameters parameters;
    parameters.perspective = camera.perspective;
    parameters.fov = camera.fov;
    parameters.aspect = camera.aspect;
    parameters.zoom = camera.zoom;
    parameters.far = camera.far;
    parameters.near = camera.far / 1e6;
    parameters.left = camera.left;
    parameters.right = camera.right;
    parameters.top = camera.top;
    parameters.bottom = camera.bottom;
    set_camera_projection(stress.camera, parameters);
    cases.push_back(std::move(stress));
  }

  const double distance = std::max(1.0, glm::length(glm::dvec3(camera.world_exact[3])));
  const glm::dvec3 target = camera_target(camera, distance);
  const glm::dmat4 camera_rotation = glm::dmat4(glm::dmat3(camera.world_exact));
  const glm::dmat4 in_front = three_multiply(three_compose(target, glm::dvec4(0, 0, 0, 1), glm::dvec3(1.0)), camera_rotation);
  {
    // A square seen almost edge-on: its normal 0.5 degrees from perpendicular to the view.
    StressCase stress = base("grazing-view", "a square seen almost edge-on (N.V -> 0)");
    const float tilt = static_cast<float>(0.5 * M_PI / 180.0);
    const glm::vec3 n(0.0f, std::cos(tilt), std::sin(tilt));
    const glm::vec3 u(1.0f, 0.0f, 0.0f), v = glm::cross(n, u);
    std::vector<glm::vec3> positions = {-u - v, u - v, u + v, -u - v, u + v, -u + v};
    add_mesh(stress, triangle_geometry(positions, std::vector<glm::vec3>(6, n), "grazing-square"), in_front);
    cases.push_back(std::move(stress));
  }
  {
    StressCase stress = base("degenerate-triangles", "zero-area and sub-pixel triangles, zero normals");
    const glm::vec3 z(0.0f, 0.0f, 1.0f), zero(0.0f);
    std::vector<glm::vec3> positions = {
        {0, 0, 0}, {0, 0, 0}, {0, 0, 0},               // a point
        {-1, 0, 0}, {0, 0, 0}, {1, 0, 0},              // collinear
        {0, 0, 0}, {1e-4f, 0, 0}, {0, 1e-4f, 0},       // sub-pixel
        {0.3f, 0.3f, 0}, {0.30001f, 0.3f, 0}, {0.3f, 0.30001f, 0},
        {-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0},  // an ordinary triangle with zero normals
    };
    std::vector<glm::vec3> normals(positions.size(), z);
    for (size_t i = 12; i < 15; ++i) normals[i] = zero;
    add_mesh(stress, triangle_geometry(positions, normals, "degenerate-triangles"), in_front);
    cases.push_back(std::move(stress));
  }
  {
    StressCase stress = base("denormal-inputs", "normals and colours of 1e-39 (denormal floats)");
    for (Mesh& mesh : stress.scene.meshes) {
      if (!mesh.geometry) continue;
      auto geometry = std::make_shared<Geometry>(*mesh.geometry);
      for (VertexAttribute& attribute : geometry->attributes) {
        if (attribute.name != "normal" && attribute.name != "color") continue;
        for (float& value : attribute.data) value *= 1e-39f;
      }
      stress.scene.geometries.push_back(geometry);
      mesh.geometry = geometry;
    }
    cases.push_back(std::move(stress));
  }
  return cases;
}

}  // namespace glint
