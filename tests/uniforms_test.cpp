// Uniform values: every JSON form r92 writes, read by the declared GLSL
// type, and the built-ins computed from the scene.
#include <gtest/gtest.h>

#include "runtime/threejs/geometry.h"
#include "runtime/threejs/uniforms.h"

namespace glint {
namespace {

using nlohmann::json;

Type scalar(Type::Base base) {
  Type type;
  type.base = base;
  return type;
}
Type vector(Type::Base base, int size) {
  Type type = scalar(base);
  type.vector_size = static_cast<uint8_t>(size);
  return type;
}
Type matrix(int size) {
  Type type = vector(Type::Base::Float, size);
  type.matrix_columns = static_cast<uint8_t>(size);
  return type;
}
Type array_of(Type element, uint32_t size) {
  element.array_size = size;
  return element;
}
Type light_struct() {
  Type type;
  type.base = Type::Base::Struct;
  type.struct_name = "Light";
  type.fields.push_back({"position", vector(Type::Base::Float, 3)});
  type.fields.push_back({"intensity", scalar(Type::Base::Float)});
  type.fields.push_back({"on", scalar(Type::Base::Bool)});
  return type;
}

std::vector<float> floats(const json& value, const Type& type) {
  std::vector<Scalar> out;
  std::string reason;
  EXPECT_TRUE(read_uniform_value(value, type, out, reason)) << value.dump() << ": " << reason;
  std::vector<float> result;
  for (const Scalar& s : out) result.push_back(s.f);
  return result;
}

std::vector<int32_t> ints(const json& value, const Type& type) {
  std::vector<Scalar> out;
  std::string reason;
  EXPECT_TRUE(read_uniform_value(value, type, out, reason)) << value.dump() << ": " << reason;
  std::vector<int32_t> result;
  for (const Scalar& s : out) result.push_back(s.i);
  return result;
}

// The reason a value cannot be read, checking that the output is all zeros.
std::string failure(const json& value, const Type& type) {
  std::vector<Scalar> out;
  std::string reason;
  EXPECT_FALSE(read_uniform_value(value, type, out, reason)) << value.dump();
  EXPECT_EQ(out.size(), type.register_count());
  for (const Scalar& s : out) EXPECT_EQ(s.u, 0u);
  EXPECT_FALSE(reason.empty());
  return reason;
}

TEST(ReadUniform, Scalars) {
  EXPECT_EQ(floats(json(0.25), scalar(Type::Base::Float)), std::vector<float>{0.25f});
  EXPECT_EQ(floats(json(0.1), scalar(Type::Base::Float)), std::vector<float>{0.1f});
  // GLint takes a JS number truncated toward zero.
  EXPECT_EQ(ints(json(2.7), scalar(Type::Base::Int)), std::vector<int32_t>{2});
  EXPECT_EQ(ints(json(-3.5), scalar(Type::Base::Int)), std::vector<int32_t>{-3});
  EXPECT_EQ(ints(json(true), scalar(Type::Base::Bool)), std::vector<int32_t>{1});
  EXPECT_EQ(ints(json(false), scalar(Type::Base::Bool)), std::vector<int32_t>{0});
  EXPECT_EQ(ints(json(5), scalar(Type::Base::Bool)), std::vector<int32_t>{1});
  failure(json("bright"), scalar(Type::Base::Float));
  failure(json::array({1}), scalar(Type::Base::Float));
}

TEST(ReadUniform, VectorsAndColours) {
  const Type vec2 = vector(Type::Base::Float, 2);
  const Type vec3 = vector(Type::Base::Float, 3);
  const Type vec4 = vector(Type::Base::Float, 4);
  EXPECT_EQ(floats(json::parse(R"({"x": 1, "y": -2})"), vec2), (std::vector<float>{1, -2}));
  EXPECT_EQ(floats(json::parse(R"({"x": 5, "y": 5, "z": 5})"), vec3), (std::vector<float>{5, 5, 5}));
  EXPECT_EQ(floats(json::parse(R"({"r": 1, "g": 0.5, "b": 0})"), vec3), (std::vector<float>{1, 0.5f, 0}));
  EXPECT_EQ(floats(json::parse(R"({"x": 1, "y": 2, "z": 3, "w": 4})"), vec4), (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(floats(json::parse("[0.5, 1.5, 2.5]"), vec3), (std::vector<float>{0.5f, 1.5f, 2.5f}));
  // A colour number, as THREE.Color.getHex writes it: 0xff3333.
  EXPECT_EQ(floats(json(16724787), vec3), (std::vector<float>{1.0f, 0.2f, 0.2f}));
  EXPECT_EQ(floats(json(16777215), vec3), (std::vector<float>{1, 1, 1}));
  EXPECT_NE(failure(json::parse(R"({"x": 1, "y": 2})"), vec3).find("'z'"), std::string::npos);
  EXPECT_NE(failure(json::parse("[1, 2]"), vec3).find("3"), std::string::npos);
  failure(json(7), vec2);
  EXPECT_EQ(ints(json::parse("[1, -2, 3]"), vector(Type::Base::Int, 3)), (std::vector<int32_t>{1, -2, 3}));
  EXPECT_EQ(ints(json::parse("[true, 0]"), vector(Type::Base::Bool, 2)), (std::vector<int32_t>{1, 0}));
}

TEST(ReadUniform, Matrices) {
  EXPECT_EQ(floats(json::parse("[1, 2, 3, 4]"), matrix(2)), (std::vector<float>{1, 2, 3, 4}));
  EXPECT_EQ(floats(json::parse(R"({"elements": [1, 2, 3, 4, 5, 6, 7, 8, 9]})"), matrix(3)),
            (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  const std::vector<float> expected{1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0, 4, 5, 6, 1};
  EXPECT_EQ(floats(json::parse(R"({"elements": [1,0,0,0, 0,2,0,0, 0,0,3,0, 4,5,6,1]})"), matrix(4)), expected);
  EXPECT_EQ(floats(json::parse("[1,0,0,0, 0,2,0,0, 0,0,3,0, 4,5,6,1]"), matrix(4)), expected);
  failure(json::parse("[1, 2, 3]"), matrix(2));
  failure(json::parse(R"({"values": [1, 2, 3, 4]})"), matrix(2));
}

TEST(ReadUniform, Arrays) {
  EXPECT_EQ(floats(json::parse("[1, 2, 3]"), array_of(scalar(Type::Base::Float), 3)), (std::vector<float>{1, 2, 3}));
  const Type vec3s = array_of(vector(Type::Base::Float, 3), 2);
  EXPECT_EQ(floats(json::parse("[1, 2, 3, 4, 5, 6]"), vec3s), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(floats(json::parse(R"([{"x": 1, "y": 2, "z": 3}, {"x": 4, "y": 5, "z": 6}])"), vec3s),
            (std::vector<float>{1, 2, 3, 4, 5, 6}));
  // A shorter array sets the first elements; the rest stay 0, as with uniform3fv.
  EXPECT_EQ(floats(json::parse("[1, 2, 3]"), vec3s), (std::vector<float>{1, 2, 3, 0, 0, 0}));
  failure(json::parse("[1, 2, 3, 4]"), vec3s);
  EXPECT_EQ(ints(json::parse("[4, 5]"), array_of(scalar(Type::Base::Int), 2)), (std::vector<int32_t>{4, 5}));
  EXPECT_EQ(floats(json::parse("[[1, 0, 0, 1], [2, 0, 0, 2]]"), array_of(matrix(2), 2)),
            (std::vector<float>{1, 0, 0, 1, 2, 0, 0, 2}));
}

TEST(ReadUniform, StructsAndArraysOfStructs) {
  const Type light = light_struct();
  std::vector<Scalar> out;
  std::string reason;
  ASSERT_TRUE(read_uniform_value(json::parse(R"({"position": {"x": 1, "y": 2, "z": 3}, "intensity": 0.5, "on": true})"),
                                 light, out, reason))
      << reason;
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[0].f, 1.0f);
  EXPECT_EQ(out[2].f, 3.0f);
  EXPECT_EQ(out[3].f, 0.5f);
  EXPECT_EQ(out[4].i, 1);

  const Type lights = array_of(light, 2);
  ASSERT_TRUE(read_uniform_value(json::parse(R"([{"position": [0, 0, 1], "intensity": 1, "on": false},
                                                  {"position": [0, 0, 2], "intensity": 2, "on": 1}])"),
                                 lights, out, reason))
      << reason;
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(out[2].f, 1.0f);
  EXPECT_EQ(out[4].i, 0);
  EXPECT_EQ(out[7].f, 2.0f);
  EXPECT_EQ(out[8].f, 2.0f);
  EXPECT_EQ(out[9].i, 1);

  // r92 throws when an active member has no value.
  EXPECT_NE(failure(json::parse(R"({"position": [0, 0, 1], "on": true})"), light).find("intensity"),
            std::string::npos);
  failure(json(3), light);
}

TEST(ReadUniform, SamplersStayZero) {
  std::vector<Scalar> out;
  std::string reason;
  EXPECT_TRUE(read_uniform_value(json("TEXTURE-UUID"), scalar(Type::Base::Sampler2D), out, reason));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].u, 0u);
}

Variable uniform(const std::string& name, const Type& type, uint32_t first_register) {
  Variable variable;
  variable.name = name;
  variable.type = type;
  variable.first_register = first_register;
  return variable;
}

Camera camera_at(const glm::dvec3& position) {
  Camera camera;
  CameraParameters parameters;
  parameters.fov = 45;
  parameters.near = 1;
  parameters.far = 1000;
  set_camera_projection(camera, parameters);
  camera.world_exact = three_compose(position, glm::dvec4(0, 0, 0, 1), glm::dvec3(1));
  camera.world = glm::mat4(camera.world_exact);
  return camera;
}

TEST(MeshTransforms, NormalMatrixOfAScaledObject) {
  Mesh mesh;
  mesh.world_exact = three_compose(glm::dvec3(1, 0, 0), glm::dvec4(0, 0, 0, 1), glm::dvec3(2, 1, 0.5));
  mesh.world = glm::mat4(mesh.world_exact);
  const MeshTransforms transforms = mesh_transforms(mesh, camera_at(glm::dvec3(0, 0, 5)));
  // The view only translates, so the normal matrix is the inverse scale.
  EXPECT_FLOAT_EQ(transforms.normal[0][0], 0.5f);
  EXPECT_FLOAT_EQ(transforms.normal[1][1], 1.0f);
  EXPECT_FLOAT_EQ(transforms.normal[2][2], 2.0f);
  EXPECT_FLOAT_EQ(transforms.normal[0][1], 0.0f);
  EXPECT_EQ(transforms.model_view[3], glm::vec4(1, 0, -5, 1));
  EXPECT_EQ(transforms.model_view[0][0], 2.0f);
  EXPECT_EQ(transforms.view[3], glm::vec4(0, 0, -5, 1));
  EXPECT_EQ(transforms.camera_position, glm::vec3(0, 0, 5));
  EXPECT_EQ(transforms.model, mesh.world);
}

TEST(MeshTransforms, HandBuiltMeshesUseTheirFloatMatrix) {
  // A Mesh built without world_exact still gets its own matrix.
  Mesh mesh;
  mesh.world = glm::mat4(1.0f);
  mesh.world[3] = glm::vec4(0, 3, 0, 1);
  const MeshTransforms transforms = mesh_transforms(mesh, camera_at(glm::dvec3(0, 0, 5)));
  EXPECT_EQ(transforms.model_view[3], glm::vec4(0, 3, -5, 1));
}

TEST(ResolveUniforms, BuiltinsMaterialValuesAndWarnings) {
  Program program;
  program.uniforms.push_back(uniform("modelViewMatrix", matrix(4), 0));
  program.uniforms.push_back(uniform("normalMatrix", matrix(3), 16));
  program.uniforms.push_back(uniform("light_position", vector(Type::Base::Float, 3), 25));
  program.uniforms.push_back(uniform("shininess", scalar(Type::Base::Float), 28));
  program.uniforms.push_back(uniform("steps", scalar(Type::Base::Int), 29));
  program.uniforms.push_back(uniform("projectionMatrix", matrix(4), kNoRegister));  // pruned: not read
  program.uniforms.push_back(uniform("cameraPosition", vector(Type::Base::Float, 3), 30));
  program.uniforms.push_back(uniform("toneMappingExposure", scalar(Type::Base::Float), 33));

  Material material;
  material.uniforms = json::parse(R"({"light_position": {"type": "v3", "value": {"x": 5, "y": 6, "z": 7}},
                                      "steps": {"type": "i", "value": 4},
                                      "modelViewMatrix": {"value": {"elements": [9,9,9,9, 9,9,9,9, 9,9,9,9, 9,9,9,9]}}})");
  Mesh mesh;
  const Camera camera = camera_at(glm::dvec3(0, 0, 5));
  const MeshTransforms transforms = mesh_transforms(mesh, camera);
  std::vector<std::string> warnings;
  const std::vector<UniformAssignment> assignments = resolve_uniforms(program, material, transforms, warnings);

  ASSERT_EQ(assignments.size(), 16u + 9u + 3u + 1u + 1u + 3u + 1u);
  auto value_at = [&](uint32_t reg) {
    for (const UniformAssignment& assignment : assignments) {
      if (assignment.reg == reg) return assignment.value;
    }
    ADD_FAILURE() << "register " << reg << " is not assigned";
    return Scalar{};
  };
  // modelViewMatrix is uploaded after the material's uniforms, so the built-in wins.
  EXPECT_EQ(value_at(0).f, 1.0f);
  EXPECT_EQ(value_at(14).f, -5.0f);
  EXPECT_EQ(value_at(16).f, 1.0f);
  EXPECT_EQ(value_at(25).f, 5.0f);
  EXPECT_EQ(value_at(27).f, 7.0f);
  EXPECT_EQ(value_at(28).u, 0u);
  EXPECT_EQ(value_at(29).i, 4);
  EXPECT_EQ(value_at(32).f, 5.0f);
  EXPECT_EQ(value_at(33).f, 1.0f);
  for (const UniformAssignment& assignment : assignments) EXPECT_LT(assignment.reg, 34u);

  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "uniform 'shininess' is not set by the material; it reads 0");
}

TEST(ResolveUniforms, MaterialReplacesTheEarlyBuiltins) {
  // projectionMatrix is uploaded before the material's uniforms; a material value replaces it.
  Program program;
  program.uniforms.push_back(uniform("projectionMatrix", matrix(4), 0));
  program.uniforms.push_back(uniform("modelMatrix", vector(Type::Base::Float, 3), 16));
  Material material;
  material.uniforms = json::parse(R"({"projectionMatrix": {"value": [2,0,0,0, 0,2,0,0, 0,0,2,0, 0,0,0,1]}})");
  std::vector<std::string> warnings;
  const auto assignments =
      resolve_uniforms(program, material, mesh_transforms(Mesh{}, camera_at(glm::dvec3(0))), warnings);
  ASSERT_EQ(assignments.size(), 19u);
  EXPECT_EQ(assignments[0].value.f, 2.0f);
  EXPECT_EQ(assignments[15].value.f, 1.0f);
  // A built-in declared with the wrong type reads 0, with a warning.
  EXPECT_EQ(assignments[16].value.u, 0u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("modelMatrix"), std::string::npos);
  EXPECT_NE(warnings[0].find("mat4"), std::string::npos);
}

TEST(ResolveUniforms, UnreadableValuesWarnAndReadZero) {
  Program program;
  program.uniforms.push_back(uniform("tint", vector(Type::Base::Float, 3), 0));
  program.uniforms.push_back(uniform("bare", scalar(Type::Base::Float), 3));
  Material material;
  material.uniforms = json::parse(R"({"tint": {"value": "red"}, "bare": 0.5})");
  std::vector<std::string> warnings;
  const auto assignments = resolve_uniforms(program, material, MeshTransforms{}, warnings);
  ASSERT_EQ(assignments.size(), 4u);
  for (const UniformAssignment& assignment : assignments) EXPECT_EQ(assignment.value.u, 0u);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("'tint'"), std::string::npos);
  EXPECT_NE(warnings[1].find("'bare'"), std::string::npos);
}

}  // namespace
}  // namespace glint
