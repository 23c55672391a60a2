// Building the stress cases with runtime's scene API: each is a copy of the
// scene with its materials' uniforms, matrices, camera or geometry changed.
#include "tools/scene/stress_cases.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>

#include "runtime/threejs/geometry.h"
#include "runtime/threejs/uniforms.h"
#include "tools/scene/scene_input.h"
#include "tools/scene/lowercase.h"

namespace glint {

namespace {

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
  return ascii_lowercase(uniform.name).find("light") != std::string::npos && uniform.type.base == Type::Base::Float &&
         !uniform.type.is_matrix() && !uniform.type.is_array() && uniform.type.vector_size >= 3;
}

bool is_shininess_uniform(const Variable& uniform) {
  const std::string name = ascii_lowercase(uniform.name);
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
    // In the tangent plane of a vertex, far off: N.L -> 0 there and on much of the mesh.
    glm::dvec3 tangent = glm::cross(view_normal, glm::dvec3(0.0, 0.0, 1.0));
    if (glm::length(tangent) < 1e-6) tangent = glm::cross(view_normal, glm::dvec3(0.0, 1.0, 0.0));
    if (glm::length(tangent) > 0.0) tangent = glm::normalize(tangent);
    with_light("light-grazing", "the light uniform far off in a vertex's tangent plane (grazing incidence, N.L -> 0)",
               view_point + 100.0 * tangent);
    with_light("light-denormal", "the light uniform at denormal coordinates (1e-40)", glm::dvec3(1e-40, 1e-40, 1e-40));
  } else {
    notes.push_back("--stress: no vec3/vec4 uniform named like 'light'; the light cases are left out");
  }

  bool has_shininess = false;
  for (const Variable* uniform : uniforms) {
    if (!is_shininess_uniform(*uniform)) continue;
    has_shininess = true;
    // n -> 0 and m -> 0, n = 1 and n >= 1000.
    for (double value : {0.0, 1e-3, 1.0, 1e3, 1e4}) {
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

  const auto with_planes = [&](const std::string& name, const std::string& description, double near, double far) {
    StressCase stress = base(name, description);
    CameraParameters parameters = camera_parameters(camera);
    parameters.far = far;
    parameters.near = near;
    set_camera_projection(stress.camera, parameters);
    cases.push_back(std::move(stress));
  };
  with_planes("near-far-1e6", "camera near plane at far / 1e6", camera.far / 1e6, camera.far);
  with_planes("near-1e-7-far-1e7", "camera near plane at 1e-7 and far plane at 1e7 (a 1e14 ratio)", 1e-7, 1e7);

  // The camera orbiting its target, to views where much of the mesh is seen edge-on.
  const glm::dvec3 eye(camera.world_exact[3]);
  const double orbit_radius = std::max(1.0, glm::length(eye));
  const glm::dvec3 orbit_target = camera_target(camera, orbit_radius);
  const auto with_orbit = [&](const std::string& name, const std::string& description, const glm::dvec3& axis,
                              double degrees) {
    StressCase stress = base(name, description);
    const double half = 0.5 * degrees * M_PI / 180.0;
    const glm::dvec3 unit = glm::normalize(axis);
    const glm::dvec4 rotation(unit * std::sin(half), std::cos(half));
    const glm::dmat4 orbit = three_multiply(
        three_multiply(three_compose(orbit_target, glm::dvec4(0, 0, 0, 1), glm::dvec3(1.0)),
                       three_compose(glm::dvec3(0.0), rotation, glm::dvec3(1.0))),
        three_compose(-orbit_target, glm::dvec4(0, 0, 0, 1), glm::dvec3(1.0)));
    stress.camera.world_exact = three_multiply(orbit, camera.world_exact);
    stress.camera.world = glm::mat4(stress.camera.world_exact);
    cases.push_back(std::move(stress));
  };
  const glm::dvec3 camera_up(camera.world_exact[1]), camera_right(camera.world_exact[0]);
  with_orbit("camera-orbit-80", "the camera orbited 80 degrees about its target, around its up axis", camera_up, 80.0);
  with_orbit("camera-orbit-above", "the camera orbited 89 degrees over its target, looking down", camera_right, -89.0);

  {
    // Few, large triangles: interpolated normals fall well short of unit length between vertices.
    StressCase stress = base("low-tessellation", "the mesh as a torus knot of 12 x 3 segments (interpolated normals "
                                                 "short of unit length)");
    GeneratedBuffers buffers = torus_knot_buffers({1, 0.3, 12, 3, absent(), absent()}, "stress case low-tessellation");
    LegacyGeometry legacy = legacy_from_buffers(buffers);
    merge_vertices(legacy);
    auto geometry = std::make_shared<Geometry>(legacy_triangle_geometry(legacy));
    geometry->uuid = "stress-low-tessellation";
    geometry->type = "TorusKnotGeometry";
    stress.scene.geometries.push_back(geometry);
    for (Mesh& mesh : stress.scene.meshes) mesh.geometry = geometry;
    cases.push_back(std::move(stress));
  }

  const glm::dvec3 target = orbit_target;
  const glm::dmat4 camera_rotation = glm::dmat4(glm::dmat3(camera.world_exact));
  const glm::dmat4 in_front = three_multiply(three_compose(target, glm::dvec4(0, 0, 0, 1), glm::dvec3(1.0)), camera_rotation);
  // A square seen almost edge-on: its normal 0.5 degrees from perpendicular to the view.
  const float tilt = static_cast<float>(0.5 * M_PI / 180.0);
  const glm::vec3 square_normal(0.0f, std::cos(tilt), std::sin(tilt));
  const auto with_grazing_square = [&](StressCase stress) {
    const glm::vec3 u(1.0f, 0.0f, 0.0f), v = glm::cross(square_normal, u);
    std::vector<glm::vec3> positions = {-u - v, u - v, u + v, -u - v, u + v, -u + v};
    add_mesh(stress, triangle_geometry(positions, std::vector<glm::vec3>(6, square_normal), "grazing-square"), in_front);
    cases.push_back(std::move(stress));
  };
  with_grazing_square(base("grazing-view", "a square seen almost edge-on (N.V -> 0)"));
  if (has_light) {
    // Lit from 53.5 degrees on the far side of the normal, so that H is 18
    // degrees from N: the specular lobe is bright where N.V is 0.0087.
    StressCase stress = base("grazing-view-lit", "a square seen almost edge-on (N.V = 0.0087), lit from the far "
                                                 "side of its normal (H 18 degrees from N)");
    const glm::dvec3 center(0.0, 0.0, -orbit_radius), normal(square_normal), eye_direction(0.0, 0.0, 1.0);
    const glm::dvec3 along = glm::normalize(eye_direction - glm::dot(normal, eye_direction) * normal);
    const double angle = 53.5 * M_PI / 180.0;
    const glm::dvec3 light = center + 10.0 * orbit_radius * (std::cos(angle) * normal - std::sin(angle) * along);
    for (Mesh& mesh : stress.scene.meshes) {
      for (const Variable* uniform : uniforms) {
        if (is_light_uniform(*uniform)) material_of(mesh).uniforms[uniform->name] = vector_value(light, uniform->type.vector_size);
      }
    }
    with_grazing_square(std::move(stress));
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

void apply_stress_case(LoadedScene& loaded, const std::string& name) {
  std::vector<std::string> notes;
  std::vector<StressCase> cases = make_stress_cases(loaded.scene, *loaded.camera, loaded.programs, notes);
  for (StressCase& stress : cases) {
    if (stress.name != name) continue;
    // The case's scene keeps the scene's materials alive, which the compiled programs name.
    loaded.scene = std::move(stress.scene);
    loaded.scene.cameras.push_back(stress.camera);
    loaded.camera = &loaded.scene.cameras.back();
    loaded.programs = std::move(stress.programs);
    return;
  }
  std::string names;
  for (const StressCase& stress : cases) names += (names.empty() ? "" : ", ") + stress.name;
  std::string why;
  for (const std::string& note : notes) why += "; " + note;
  throw UsageError("--stress: no stress case '" + name + "' for these shaders; the cases are: " +
                   (names.empty() ? "none" : names) + why);
}

}  // namespace glint
