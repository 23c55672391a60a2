// Loading three.js Object Format 4 scenes: the shared example, glint's own
// scenes in tests/data/scenes, the lecture scene, and bad input.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "runtime/scene.h"
#include "runtime/threejs/frustum.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {
namespace {

const std::string kExample = std::string(GLINT_SHARED_DIR) + "/threejs-r92/example_scene_gouraud_lambert.json";
const std::string kOwnScene = std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/cameras_groups_buffers.json";

const Mesh& mesh_named(const Scene& scene, const std::string& name) {
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.name == name) return mesh;
  }
  ADD_FAILURE() << "no mesh named " << name;
  return scene.meshes.front();
}

// The SceneError message for `text`, or "" when it loaded.
std::string error_for(const std::string& text) {
  try {
    load_scene_json(nlohmann::json::parse(text), "test.json");
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

// A minimal scene with one mesh, its geometry and material replaceable.
std::string one_mesh_scene(const std::string& geometry, const std::string& mesh_fields = "") {
  return R"({"metadata": {"type": "Object"}, "geometries": [)" + geometry +
         R"(], "materials": [{"uuid": "MAT", "type": "ShaderMaterial"}],
      "object": {"uuid": "ROOT", "type": "Scene", "children": [
        {"uuid": "MESH-1", "name": "the mesh", "type": "Mesh", "geometry": "GEO", "material": "MAT")" +
         mesh_fields + "}]}}";
}

TEST(SceneExample, LoadsTheLectureTorusKnotScene) {
  const Scene scene = load_scene_file(kExample);
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.cameras.size(), 1u);
  ASSERT_EQ(scene.lights.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  EXPECT_EQ(mesh.geometry->type, "TorusKnotGeometry");
  // Legacy geometry: non-indexed, three vertices for each of 100 * 20 * 2 faces, with white colours.
  EXPECT_TRUE(mesh.geometry->index.empty());
  EXPECT_EQ(mesh.geometry->vertex_count, 12000u);
  const VertexAttribute* color = mesh.geometry->find("color");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->data.size(), 36000u);
  EXPECT_EQ(color->data[0], 1.0f);
  EXPECT_EQ(mesh.material->type, "ShaderMaterial");
  EXPECT_TRUE(mesh.material->vertex_colors);
  EXPECT_FALSE(mesh.material->raw);
  EXPECT_EQ(mesh.material->uniforms["light_position"]["value"]["x"], 5);
  EXPECT_NE(mesh.material->vertex_shader.find("LambertianReflection"), std::string::npos);
  // The mesh's matrix as the file has it (element 0 of the column-major array).
  EXPECT_DOUBLE_EQ(mesh.world_exact[0][0], 0.8253356149096784);
  EXPECT_DOUBLE_EQ(mesh.world_exact[1][0], -2.7755575615628914e-17);
  EXPECT_DOUBLE_EQ(mesh.world_exact[2][1], -0.46601954298361314);

  const Camera& camera = scene.cameras[0];
  EXPECT_TRUE(camera.perspective);
  EXPECT_EQ(camera.fov, 45.0f);
  EXPECT_EQ(camera.world[3][2], 5.0f);
  // PerspectiveCamera(45, 1, 1, 1000): y scale is 1 / tan(22.5°), depth terms from near and far.
  EXPECT_NEAR(camera.projection[1][1], 1.0 / std::tan(22.5 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(camera.projection[2][2], -1001.0 / 999.0, 1e-6);
  EXPECT_NEAR(camera.projection[3][2], -2000.0 / 999.0, 1e-6);
  EXPECT_EQ(camera.projection[2][3], -1.0f);
  EXPECT_EQ(scene.lights[0].type, "PointLight");
  EXPECT_EQ(scene.lights[0].position(), glm::vec3(5.0f));
}

TEST(SceneLecture, MatchesTheBrowsersMatrixAtFrameSixty) {
  // The example file was written by the lecture page at rotation 0.6 = 60 frames:
  // the built scene must reproduce the browser's float64 matrix bit for bit.
  const Scene file = load_scene_file(kExample);
  const Scene built = lecture_scene(60, "void main() {}", "void main() {}");
  ASSERT_EQ(built.meshes.size(), 1u);
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) {
      EXPECT_EQ(built.meshes[0].world_exact[column][row], file.meshes[0].world_exact[column][row])
          << "element " << column * 4 + row;
    }
  }
  EXPECT_EQ(built.meshes[0].material->vertex_shader, "void main() {}");
  EXPECT_TRUE(built.meshes[0].material->vertex_colors);
  EXPECT_EQ(built.meshes[0].material->uniforms["light_position"]["value"]["z"], 5);
  EXPECT_EQ(built.meshes[0].geometry->vertex_count, file.meshes[0].geometry->vertex_count);
  EXPECT_EQ(built.cameras[0].projection, file.cameras[0].projection);
  EXPECT_EQ(built.cameras[0].world, file.cameras[0].world);
}

TEST(SceneLecture, FrameZeroIsUnrotated) {
  const Scene scene = lecture_scene(0, "", "");
  EXPECT_EQ(scene.meshes[0].world, glm::mat4(1.0f));
  EXPECT_EQ(scene.lights[0].position(), glm::vec3(5.0f));
  EXPECT_EQ(scene.background, glm::vec3(0.0f));
}

TEST(SceneLecture, EachSceneHasItsOwnCopyOfTheKnot) {
  // The knot is built once a process; a scene's copy is its own object with
  // its own serial, and changing it reaches no other scene.
  Scene first = lecture_scene(0, "", "");
  const Scene second = lecture_scene(45, "", "");
  ASSERT_EQ(first.geometries.size(), 1u);
  ASSERT_EQ(second.geometries.size(), 1u);
  const Geometry& a = *first.geometries[0];
  const Geometry& b = *second.geometries[0];
  EXPECT_NE(&a, &b);
  EXPECT_NE(a.serial.value(), b.serial.value());
  EXPECT_EQ(a.uuid, "lecture-torus-knot");
  EXPECT_EQ(a.type, "TorusKnotGeometry");
  EXPECT_EQ(a.vertex_count, b.vertex_count);
  ASSERT_NE(a.find("position"), nullptr);
  ASSERT_NE(b.find("position"), nullptr);
  EXPECT_EQ(a.find("position")->data, b.find("position")->data);
  EXPECT_EQ(first.meshes[0].geometry.get(), &a);
  first.geometries[0]->attributes[0].data[0] += 1.0f;
  EXPECT_NE(a.attributes[0].data[0], b.attributes[0].data[0]);
  EXPECT_EQ(lecture_scene(0, "", "").geometries[0]->attributes[0].data, b.attributes[0].data);
}

TEST(SceneOwn, ComposesNestedGroups) {
  const Scene scene = load_scene_file(kOwnScene);
  // T(1,0,0) * S(2) * T(0,1,0): the mesh's origin lands at (1, 2, 0) and it is scaled by 2.
  const Mesh& mesh = mesh_named(scene, "triangles");
  EXPECT_EQ(glm::vec3(mesh.world[3]), glm::vec3(1.0f, 2.0f, 0.0f));
  EXPECT_EQ(mesh.world[0][0], 2.0f);
  EXPECT_EQ(mesh.world[1][1], 2.0f);
  // Points under an unknown object type (Sprite) keep the sprite's matrix.
  const Mesh& points = mesh_named(scene, "points under a sprite");
  EXPECT_EQ(points.primitive, PrimitiveKind::Points);
  EXPECT_EQ(points.world[3][2], 1.0f);
  EXPECT_NEAR(scene.background.r, 0x33 / 255.0, 1e-7);
  EXPECT_NEAR(scene.background.g, 0x66 / 255.0, 1e-7);
  EXPECT_NEAR(scene.background.b, 1.0, 1e-7);
}

TEST(SceneOwn, ReadsBufferGeometryAttributesAndIndex) {
  const Scene scene = load_scene_file(kOwnScene);
  const Geometry& geometry = *mesh_named(scene, "triangles").geometry;
  EXPECT_EQ(geometry.vertex_count, 4u);
  EXPECT_EQ(geometry.index, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3}));
  const VertexAttribute* color = geometry.find("color");
  ASSERT_NE(color, nullptr);
  // Normalized Uint8: c / 255.
  EXPECT_EQ(color->data[0], 1.0f);
  EXPECT_EQ(color->data[1], 0.0f);
  EXPECT_FLOAT_EQ(color->data[9], 0.2f);
  EXPECT_FLOAT_EQ(color->data[10], 0.4f);
  // Normalized Int16 as GLES 2.0 converts it: (2c + 1) / 65535; 100000 wraps to -31072 first.
  const VertexAttribute* offset = geometry.find("offset");
  ASSERT_NE(offset, nullptr);
  EXPECT_FLOAT_EQ(offset->data[0], 1.0f);
  EXPECT_FLOAT_EQ(offset->data[1], -1.0f);
  EXPECT_FLOAT_EQ(offset->data[2], 1.0f / 65535.0f);
  EXPECT_FLOAT_EQ(offset->data[3], static_cast<float>((2.0 * -31072 + 1) / 65535.0));
  // Integer attributes that are not normalized keep their values.
  const VertexAttribute* weight = geometry.find("weight");
  ASSERT_NE(weight, nullptr);
  EXPECT_EQ(weight->item_size, 2);
  EXPECT_EQ(weight->data[7], 8.0f);
  EXPECT_EQ(geometry.find("uv"), nullptr);
}

TEST(SceneOwn, HonoursDrawRange) {
  const std::string attributes =
      R"("attributes": {"position": {"itemSize": 3, "type": "Float32Array", "array": [0,0,0, 1,0,0, 0,1,0, 1,1,0, 2,2,0]}})";
  const Scene indexed = load_scene_json(
      nlohmann::json::parse(one_mesh_scene(R"({"uuid": "GEO", "type": "BufferGeometry", "data": {)" + attributes +
                                           R"(, "index": {"type": "Uint16Array", "array": [0,1,2, 2,1,3, 3,1,4]},
                                              "drawRange": {"start": 3, "count": 3}}})")),
      "indexed.json");
  EXPECT_EQ(indexed.meshes[0].geometry->index, (std::vector<uint32_t>{2, 1, 3}));
  const Scene plain = load_scene_json(
      nlohmann::json::parse(one_mesh_scene(R"({"uuid": "GEO", "type": "BufferGeometry", "drawRange": {"start": 1, "count": 3},
                                              "data": {)" + attributes + "}}")),
      "plain.json");
  const Geometry& geometry = *plain.meshes[0].geometry;
  EXPECT_EQ(geometry.vertex_count, 3u);
  EXPECT_EQ(geometry.find("position")->data, (std::vector<float>{1, 0, 0, 0, 1, 0, 1, 1, 0}));
}

TEST(SceneOwn, ReadsBothCamerasAndChoosesByNameOrIndex) {
  const Scene scene = load_scene_file(kOwnScene);
  ASSERT_EQ(scene.cameras.size(), 2u);
  const Camera& main = choose_camera(scene, "main");
  EXPECT_TRUE(main.perspective);
  // fov 60, zoom 2, aspect 2: top = near * tan(30°) / 2, so y scale = 2 / tan(30°) and x scale half that.
  EXPECT_NEAR(main.projection[1][1], 2.0 / std::tan(M_PI / 6), 1e-5);
  EXPECT_NEAR(main.projection[0][0], 1.0 / std::tan(M_PI / 6), 1e-5);
  const Camera& top = choose_camera(scene, "1");
  EXPECT_EQ(&top, &choose_camera(scene, "top"));
  EXPECT_FALSE(top.perspective);
  // Ortho (-2, 2, 1, -1) at zoom 2 spans x in [-1, 1] and y in [-0.5, 0.5].
  EXPECT_FLOAT_EQ(top.projection[0][0], 1.0f);
  EXPECT_FLOAT_EQ(top.projection[1][1], 2.0f);
  EXPECT_FLOAT_EQ(top.projection[2][2], static_cast<float>(-2.0 / (50 - 0.1)));
  EXPECT_FLOAT_EQ(top.projection[3][2], static_cast<float>(-(50 + 0.1) / (50 - 0.1)));
  EXPECT_EQ(top.world[3][1], 20.0f);
  try {
    choose_camera(scene, "side");
    ADD_FAILURE() << "an unknown camera was accepted";
  } catch (const SceneError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'main'"), std::string::npos) << message;
    EXPECT_NE(message.find("'top'"), std::string::npos) << message;
  }
  EXPECT_THROW(choose_camera(scene, "2"), SceneError);
}

TEST(SceneOwn, OrdersMeshesAsTheR92RenderList) {
  const Scene scene = load_scene_file(kOwnScene);
  std::vector<std::string> names;
  for (const Mesh& mesh : scene.meshes) names.push_back(mesh.name);
  // Opaque: one program (the ShaderMaterial), front to back from the first
  // camera, then the Lambert material's program; transparent back to front.
  // Hidden meshes (by themselves, a parent, or their material) are left out.
  EXPECT_EQ(names, (std::vector<std::string>{"near sphere", "points under a sprite", "triangles", "far sphere",
                                             "multi", "far glass", "near glass"}));
}

TEST(SceneOwn, ReadsMaterialState) {
  const Scene scene = load_scene_file(kOwnScene);
  const Material& glass = *mesh_named(scene, "near glass").material;
  EXPECT_TRUE(glass.transparent);
  EXPECT_EQ(glass.opacity, 0.5f);
  EXPECT_EQ(glass.side, Side::Double);
  EXPECT_FALSE(glass.depth_write);
  EXPECT_TRUE(glass.depth_test);
  // A multi-material mesh is drawn with its first material.
  const Material& multi = *mesh_named(scene, "multi").material;
  EXPECT_EQ(multi.type, "MeshLambertMaterial");
  EXPECT_TRUE(multi.vertex_shader.empty());
  EXPECT_EQ(scene.lights[0].type, "DirectionalLight");
  EXPECT_EQ(scene.lights[0].color, glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(scene.lights[0].intensity, 0.5f);
}

TEST(SceneBad, TruncatedAndMissingFilesThrow) {
  EXPECT_THROW(load_scene_file(std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/truncated.json"), SceneError);
  EXPECT_THROW(load_scene_file(std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/no_such_file.json"), SceneError);
  try {
    load_scene_file(std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/truncated.json");
  } catch (const SceneError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("truncated.json"), std::string::npos);
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

TEST(SceneBad, EachProblemNamesTheObject) {
  const std::string knot = R"({"uuid": "GEO", "type": "TorusKnotGeometry", "radius": 1, "tube": 0.3})";
  EXPECT_EQ(error_for(one_mesh_scene(knot)), "");

  // A mesh that refers to a geometry the file lacks.
  std::string message = error_for(one_mesh_scene(R"({"uuid": "OTHER", "type": "BoxGeometry"})"));
  EXPECT_NE(message.find("MESH-1"), std::string::npos) << message;
  EXPECT_NE(message.find("GEO"), std::string::npos) << message;

  message = error_for(one_mesh_scene(R"({"uuid": "GEO", "type": "TeapotGeometry"})"));
  EXPECT_NE(message.find("TeapotGeometry"), std::string::npos) << message;

  // Absurd segment counts are refused before anything is allocated.
  message = error_for(one_mesh_scene(R"({"uuid": "GEO", "type": "SphereGeometry", "widthSegments": 1e9,
                                        "heightSegments": 1e9})"));
  EXPECT_NE(message.find("GEO"), std::string::npos) << message;
  EXPECT_NE(message.find("vertices"), std::string::npos) << message;

  message = error_for(one_mesh_scene(R"({"uuid": "GEO", "type": "TorusGeometry", "radius": "big"})"));
  EXPECT_NE(message.find("'radius'"), std::string::npos) << message;

  message = error_for(one_mesh_scene(knot, R"(, "matrix": [1, 0, 0])"));
  EXPECT_NE(message.find("the mesh"), std::string::npos) << message;
  EXPECT_NE(message.find("matrix"), std::string::npos) << message;

  message = error_for(one_mesh_scene(knot, R"(, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,"x",1])"));
  EXPECT_NE(message.find("matrix"), std::string::npos) << message;

  message = error_for(one_mesh_scene(knot, R"(, "material": "NOPE")"));
  EXPECT_NE(message.find("NOPE"), std::string::npos) << message;

  message = error_for(one_mesh_scene(
      R"({"uuid": "GEO", "type": "BufferGeometry", "data": {"attributes": {"position": {"itemSize": 7, "type": "Float32Array", "array": [1]}}}})"));
  EXPECT_NE(message.find("itemSize"), std::string::npos) << message;

  message = error_for(one_mesh_scene(R"({"uuid": "GEO", "type": "BufferGeometry", "data": {"attributes": {},
                                        "boundingSphere": {"center": [0, "x", 0], "radius": 1}}})"));
  EXPECT_NE(message.find("GEO"), std::string::npos) << message;
  EXPECT_NE(message.find("boundingSphere"), std::string::npos) << message;

  message = error_for(R"({"geometries": [], "materials": [{"uuid": "MAT", "type": "ShaderMaterial", "side": 5}],
                          "object": {"type": "Scene"}})");
  EXPECT_NE(message.find("MAT"), std::string::npos) << message;
  EXPECT_NE(message.find("side"), std::string::npos) << message;

  EXPECT_NE(error_for(R"([1, 2, 3])"), "");
  EXPECT_NE(error_for(R"({"geometries": {}, "object": {"type": "Scene"}})"), "");
  EXPECT_NE(error_for(R"({"metadata": {"type": "Object"}})"), "");
  EXPECT_NE(error_for(R"({"object": {"type": "Scene", "children": [5]}})"), "");
  EXPECT_NE(error_for(R"({"object": {"type": "Scene", "children": [{"type": "PerspectiveCamera", "fov": "wide"}]}})"),
            "");
}

TEST(SceneBad, NonFiniteNumbersAreRefused) {
  // JSON has no NaN; a literal too large for a double is the nearest a file can come.
  std::string message;
  try {
    load_scene_json(nlohmann::json::parse(one_mesh_scene(R"({"uuid": "GEO", "type": "TorusKnotGeometry"})",
                                                         R"(, "matrix": [1e999,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])")),
                    "inf.json");
  } catch (const SceneError& error) {
    message = error.what();
  } catch (const nlohmann::json::exception&) {
    message = "rejected by the JSON parser";
  }
  EXPECT_NE(message, "");
}

TEST(SceneBad, DeepTreesAreRefusedNotCrashed) {
  std::string text = R"({"object": )";
  const int depth = 2000;
  for (int i = 0; i < depth; ++i) text += R"({"type": "Group", "children": [)";
  text += R"({"type": "Group"})";
  for (int i = 0; i < depth; ++i) text += "]}";
  text += "}";
  EXPECT_NE(error_for(text), "");
}

// ---- Points and lines ----

std::string own_scene(const std::string& name) { return std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/" + name; }

TEST(ScenePrimitives, ReadsPointsWithTheirShaderMaterial) {
  const Scene scene = load_scene_file(own_scene("points_sizes.json"));
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& sprites = mesh_named(scene, "sprites");
  EXPECT_EQ(sprites.type, "Points");
  EXPECT_EQ(sprites.primitive, PrimitiveKind::Points);
  EXPECT_TRUE(sprites.geometry->index.empty());
  EXPECT_EQ(sprites.geometry->vertex_count, 32u);
  ASSERT_NE(sprites.geometry->find("pointSize"), nullptr);
  EXPECT_FLOAT_EQ(sprites.geometry->find("pointSize")->data[31], 16.0f);
  EXPECT_NE(sprites.material->fragment_shader.find("gl_PointCoord"), std::string::npos);
  EXPECT_FALSE(scene.cameras.front().perspective);
}

TEST(ScenePrimitives, PointsMaterialGetsR92sPointsShaderAndUniforms) {
  const Scene scene = load_scene_file(own_scene("points_material.json"));
  const Mesh& cloud = mesh_named(scene, "cloud");
  EXPECT_EQ(cloud.primitive, PrimitiveKind::Points);
  EXPECT_EQ(cloud.geometry->index.size(), 34u);  // indexed points
  const Material& attenuated = *cloud.material;
  EXPECT_EQ(attenuated.type, "PointsMaterial");
  EXPECT_TRUE(attenuated.vertex_colors);
  EXPECT_NE(attenuated.vertex_shader.find("#define USE_SIZEATTENUATION"), std::string::npos);
  EXPECT_NE(attenuated.vertex_shader.find("gl_PointSize = size * (scale / -mvPosition.z)"), std::string::npos);
  EXPECT_DOUBLE_EQ(attenuated.uniforms["size"]["value"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(attenuated.uniforms["diffuse"]["value"].get<double>(), 16777215.0);

  const Material& fixed = *mesh_named(scene, "row").material;
  EXPECT_EQ(fixed.vertex_shader.find("#define USE_SIZEATTENUATION"), std::string::npos);
  EXPECT_DOUBLE_EQ(fixed.uniforms["size"]["value"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(fixed.uniforms["diffuse"]["value"].get<double>(), 16746564.0);
  EXPECT_FALSE(fixed.vertex_colors);
}

TEST(ScenePrimitives, ReadsLineSegmentsStripsAndLoops) {
  const Scene scene = load_scene_file(own_scene("lines_angles.json"));
  EXPECT_EQ(mesh_named(scene, "star").primitive, PrimitiveKind::Lines);
  EXPECT_EQ(mesh_named(scene, "strip").primitive, PrimitiveKind::LineStrip);
  EXPECT_EQ(mesh_named(scene, "loop").primitive, PrimitiveKind::LineLoop);
  const Material& basic = *mesh_named(scene, "loop").material;
  EXPECT_EQ(basic.type, "LineBasicMaterial");
  // LineBasicMaterial draws with meshbasic's shaders: no point size.
  EXPECT_EQ(basic.vertex_shader.find("#define DRAW_POINTS"), std::string::npos);
  EXPECT_DOUBLE_EQ(basic.uniforms["diffuse"]["value"].get<double>(), 4513279.0);
  const Scene box = load_scene_file(own_scene("lines_perspective.json"));
  EXPECT_EQ(mesh_named(box, "box").primitive, PrimitiveKind::Lines);
  EXPECT_EQ(mesh_named(box, "box").geometry->index.size(), 28u);
}

TEST(ScenePrimitives, DeprecatedLinePiecesModeMeansSegments) {
  const std::string text = one_mesh_scene(
      R"({"uuid": "GEO", "type": "BufferGeometry", "data": {"attributes": {"position":
          {"itemSize": 3, "type": "Float32Array", "array": [0, 0, 0, 1, 1, 1]}}}})");
  std::string as_line = text;
  as_line.replace(as_line.find("\"type\": \"Mesh\""), 14, "\"type\": \"Line\", \"mode\": 1");
  const Scene pieces = load_scene_json(nlohmann::json::parse(as_line), "pieces.json");
  EXPECT_EQ(pieces.meshes.front().primitive, PrimitiveKind::Lines);
  std::string as_strip = text;
  as_strip.replace(as_strip.find("\"type\": \"Mesh\""), 14, "\"type\": \"Line\"");
  EXPECT_EQ(load_scene_json(nlohmann::json::parse(as_strip), "strip.json").meshes.front().primitive,
            PrimitiveKind::LineStrip);
}

TEST(ScenePrimitives, OwnShadersOfAPointsMaterialAreKept) {
  std::string text = one_mesh_scene(
      R"({"uuid": "GEO", "type": "BufferGeometry", "data": {"attributes": {"position":
          {"itemSize": 3, "type": "Float32Array", "array": [0, 0, 0]}}}})");
  text.replace(text.find("\"type\": \"ShaderMaterial\""), 24,
               "\"type\": \"PointsMaterial\", \"vertexShader\": \"void main() {}\"");
  const Scene scene = load_scene_json(nlohmann::json::parse(text), "own.json");
  EXPECT_EQ(scene.meshes.front().material->vertex_shader, "void main() {}");
}

// ---- BufferGeometry without 'position', and frustum culling ----

TEST(SceneWithoutPosition, IndexedGeometryCountsItsVerticesByItsAttributes) {
  const Scene scene = load_scene_file(own_scene("indexed_quad_without_position.json"));
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0];
  EXPECT_FALSE(mesh.frustum_culled);
  const Geometry& geometry = *mesh.geometry;
  EXPECT_EQ(geometry.find("position"), nullptr);
  ASSERT_NE(geometry.find("a_position"), nullptr);
  EXPECT_EQ(geometry.find("a_position")->item_size, 2);
  EXPECT_EQ(geometry.index, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(geometry.vertex_count, 4u);
}

TEST(SceneWithoutPosition, NonIndexedGeometryHasNoVerticesToDraw) {
  const Scene scene = load_scene_file(own_scene("non_indexed_without_position.json"));
  const Geometry& geometry = *mesh_named(scene, "triangles without position").geometry;
  EXPECT_TRUE(geometry.index.empty());
  EXPECT_EQ(geometry.find("corner")->data.size(), 12u);
  // renderBufferDirect counts by 'position' when there is no index, and WebGL draws 0 for its Infinity.
  EXPECT_EQ(geometry.vertex_count, 0u);
}

TEST(SceneFrustum, ObjectsAreCulledUnlessTheySayOtherwise) {
  const Scene scene = load_scene_file(own_scene("quads_without_position_culled.json"));
  EXPECT_TRUE(mesh_named(scene, "origin in view").frustum_culled);
  EXPECT_TRUE(mesh_named(scene, "origin behind the camera").frustum_culled);
  EXPECT_FALSE(mesh_named(scene, "origin behind the camera, not culled").frustum_culled);
  // Without 'position', computeBoundingSphere leaves new Sphere(): the origin, radius 0.
  const auto& sphere = mesh_named(scene, "origin in view").geometry->bounding_sphere;
  ASSERT_TRUE(sphere.has_value());
  EXPECT_EQ(sphere->center, glm::dvec3(0.0));
  EXPECT_EQ(sphere->radius, 0.0);
  const Camera& camera = scene.cameras.front();
  EXPECT_FALSE(culled_by_frustum(mesh_named(scene, "origin in view"), camera));
  EXPECT_TRUE(culled_by_frustum(mesh_named(scene, "origin behind the camera"), camera));
  EXPECT_FALSE(culled_by_frustum(mesh_named(scene, "origin behind the camera, not culled"), camera));
  // Meshes built by hand have no bounding sphere and are always drawn.
  Mesh by_hand = mesh_named(scene, "origin behind the camera");
  by_hand.geometry = std::make_shared<Geometry>();
  EXPECT_FALSE(culled_by_frustum(by_hand, camera));
}

TEST(SceneFrustum, BoundingSpheresAsR92ComputesThem) {
  // BufferGeometry: the centre of the box around 'position', the farthest vertex's distance.
  const std::string attributes =
      R"("attributes": {"position": {"itemSize": 3, "type": "Float32Array", "array": [0,0,0, 4,0,0, 0,2,0, 1,1,6]}})";
  Scene scene = load_scene_json(nlohmann::json::parse(one_mesh_scene(
                                    R"({"uuid": "GEO", "type": "BufferGeometry", "data": {)" + attributes + "}}")),
                                "buffer.json");
  auto sphere = *scene.meshes[0].geometry->bounding_sphere;
  EXPECT_EQ(sphere.center, glm::dvec3(2, 1, 3));
  EXPECT_DOUBLE_EQ(sphere.radius, std::sqrt(4.0 + 1 + 9));
  // The file's own boundingSphere wins, as BufferGeometryLoader reads it.
  scene = load_scene_json(nlohmann::json::parse(one_mesh_scene(
                              R"({"uuid": "GEO", "type": "BufferGeometry", "data": {)" + attributes +
                              R"(, "boundingSphere": {"center": [1, 2, 3], "radius": 0.5}}})")),
                          "given.json");
  sphere = *scene.meshes[0].geometry->bounding_sphere;
  EXPECT_EQ(sphere.center, glm::dvec3(1, 2, 3));
  EXPECT_EQ(sphere.radius, 0.5);
  // Legacy Geometry: Sphere.setFromPoints over its merged vertices.
  scene = load_scene_json(nlohmann::json::parse(one_mesh_scene(
                              R"({"uuid": "GEO", "type": "BoxGeometry", "width": 2, "height": 4, "depth": 6})")),
                          "box.json");
  sphere = *scene.meshes[0].geometry->bounding_sphere;
  EXPECT_EQ(sphere.center, glm::dvec3(0.0));
  EXPECT_DOUBLE_EQ(sphere.radius, std::sqrt(1.0 + 4 + 9));
}

}  // namespace
}  // namespace glint
