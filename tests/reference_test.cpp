// Reference drivers: hand-built scenes drawn through OSMesa, checked pixel by
// pixel and vertex by vertex.
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "frontend/frontend.h"
#include "frontend/prelude.h"
#include "runtime/reference/gl_draw.h"
#include "runtime/reference/reference_driver.h"
#include "runtime/threejs/uniforms.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {
namespace {

constexpr int kSide = 16;

Type float_type(int components, int columns = 0) {
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = static_cast<uint8_t>(components);
  type.matrix_columns = static_cast<uint8_t>(columns);
  return type;
}

// Declares a variable at the next free registers of `program`.
Variable& declare(Program& program, std::vector<Variable>& list, const std::string& name, const Type& type,
                  bool from_prelude = false) {
  Variable variable;
  variable.name = name;
  variable.type = type;
  variable.first_register = program.register_count();
  variable.from_prelude = from_prelude;
  ScalarKind kind = type.base == Type::Base::Int    ? ScalarKind::Int
                    : type.base == Type::Base::Bool ? ScalarKind::Bool
                                                    : ScalarKind::Float;
  for (uint32_t i = 0; i < type.register_count(); ++i) program.register_kinds.push_back(kind);
  list.push_back(variable);
  return list.back();
}

const char* const kPositionVertexShader =
    "attribute vec3 position;\n"
    "void main() { gl_Position = vec4(position, 1.0); }\n";
const char* const kRedFragmentShader =
    "precision mediump float;\n"
    "void main() { gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0); }\n";

// A scene of meshes drawn with raw shaders (no three.js prelude), seen
// through an identity camera so that positions are clip coordinates.
class TestScene {
 public:
  TestScene() {
    camera.perspective = false;
    camera.world = glm::mat4(1.0f);
    camera.projection = glm::mat4(1.0f);
  }

  // Adds a mesh; returns its index so tests can adjust material and world.
  size_t add(std::vector<glm::vec3> positions, std::vector<uint32_t> index, const std::string& vertex_source,
             const std::string& fragment_source) {
    auto geometry = std::make_shared<Geometry>();
    geometry->type = "BufferGeometry";
    VertexAttribute position;
    position.name = "position";
    position.item_size = 3;
    for (const glm::vec3& p : positions) position.data.insert(position.data.end(), {p.x, p.y, p.z});
    geometry->attributes.push_back(position);
    geometry->vertex_count = static_cast<uint32_t>(positions.size());
    geometry->index = std::move(index);
    auto material = std::make_shared<Material>();
    material->type = "RawShaderMaterial";
    material->raw = true;
    scene.geometries.push_back(geometry);
    scene.materials.push_back(material);
    Mesh mesh;
    mesh.name = "mesh" + std::to_string(scene.meshes.size());
    mesh.geometry = geometry;
    mesh.material = material;
    scene.meshes.push_back(mesh);

    auto programs = std::make_unique<std::pair<Program, Program>>();
    programs->first.stage = Stage::Vertex;
    programs->second.stage = Stage::Fragment;
    declare(programs->first, programs->first.attributes, "position", float_type(3));
    sources.push_back({vertex_source, fragment_source});
    interfaces.push_back(std::move(programs));
    return scene.meshes.size() - 1;
  }

  Geometry& geometry(size_t mesh) { return *scene.geometries[mesh]; }
  Material& material(size_t mesh) { return *scene.materials[mesh]; }
  Program& vertex(size_t mesh) { return interfaces[mesh]->first; }
  Program& fragment(size_t mesh) { return interfaces[mesh]->second; }

  ReferenceScene reference(int width = kSide, int height = kSide) {
    ReferenceScene reference;
    reference.scene = &scene;
    reference.camera = &camera;
    reference.width = width;
    reference.height = height;
    for (size_t i = 0; i < scene.meshes.size(); ++i)
      reference.meshes.push_back(
          {&scene.meshes[i], sources[i].first, sources[i].second, &interfaces[i]->first, &interfaces[i]->second});
    return reference;
  }

  Scene scene;
  Camera camera;

 private:
  std::vector<std::pair<std::string, std::string>> sources;
  std::vector<std::unique_ptr<std::pair<Program, Program>>> interfaces;
};

const std::vector<glm::vec3> kFullScreenQuad = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
const std::vector<uint32_t> kQuadIndex = {0, 1, 2, 0, 2, 3};  // counter-clockwise
const std::vector<glm::vec3> kCounterClockwiseTriangle = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
const std::vector<glm::vec3> kClockwiseTriangle = {{-1, -1, 0}, {-1, 1, 0}, {1, -1, 0}};

ReferenceDriver& llvmpipe() {
  static std::unique_ptr<ReferenceDriver> driver = make_reference_driver("llvmpipe");
  return *driver;
}

glm::vec4 pixel(const Framebuffer& frame, int column, int row) {
  const float* color = &frame.color[(static_cast<size_t>(row) * frame.width + column) * 4];
  return {color[0], color[1], color[2], color[3]};
}

int covered_count(const Framebuffer& frame) {
  int count = 0;
  for (uint8_t covered : frame.covered) count += covered;
  return count;
}

TEST(Reference, RendererIsLlvmpipe) {
  ReferenceDriver& driver = llvmpipe();
  EXPECT_EQ(driver.name(), "llvmpipe");
  EXPECT_NE(driver.renderer().find("llvmpipe"), std::string::npos) << driver.renderer();
  TestScene test;
  test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  ReferenceFrame frame = driver.draw(test.reference());
  EXPECT_NE(frame.renderer.find("llvmpipe"), std::string::npos) << frame.renderer;
  EXPECT_GE(frame.draw_ms, 0.0);
}

TEST(Reference, RedFullScreenQuadIsRedEverywhere) {
  TestScene test;
  test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  Framebuffer frame = llvmpipe().draw(test.reference()).frame;
  ASSERT_EQ(frame.width, kSide);
  ASSERT_EQ(frame.height, kSide);
  ASSERT_EQ(frame.color.size(), static_cast<size_t>(kSide * kSide * 4));
  for (int row = 0; row < kSide; ++row)
    for (int column = 0; column < kSide; ++column) {
      EXPECT_EQ(pixel(frame, column, row), glm::vec4(1, 0, 0, 1)) << column << "," << row;
      EXPECT_NEAR(frame.depth[row * kSide + column], 0.5f, 1e-5f);  // z = 0 maps to the middle of [0,1]
    }
  EXPECT_EQ(covered_count(frame), kSide * kSide);
}

TEST(Reference, NothingDrawnLeavesTheOpaqueBackground) {
  TestScene test;
  test.scene.background = glm::vec3(0.0f, 0.0f, 1.0f);
  Framebuffer frame = llvmpipe().draw(test.reference()).frame;
  EXPECT_EQ(pixel(frame, 3, 3), glm::vec4(0, 0, 1, 1));
  EXPECT_EQ(frame.depth[0], 1.0f);
  EXPECT_EQ(covered_count(frame), 0);
}

TEST(Reference, RowZeroIsTheTop) {
  TestScene test;
  test.add({{-1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 1, 0}}, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  Framebuffer frame = llvmpipe().draw(test.reference()).frame;
  for (int row = 0; row < kSide; ++row) {
    bool top = row < kSide / 2;
    EXPECT_EQ(pixel(frame, 5, row), top ? glm::vec4(1, 0, 0, 1) : glm::vec4(0, 0, 0, 1)) << "row " << row;
    EXPECT_EQ(frame.covered[row * kSide + 5], top ? 1 : 0) << "row " << row;
    EXPECT_EQ(frame.depth[row * kSide + 5] == 1.0f, !top) << "row " << row;
  }
}

TEST(Reference, CullingFollowsSide) {
  struct Case {
    const std::vector<glm::vec3>* triangle;
    Side side;
    bool mirrored;
    bool drawn;
  };
  const Case cases[] = {
      {&kCounterClockwiseTriangle, Side::Front, false, true}, {&kClockwiseTriangle, Side::Front, false, false},
      {&kCounterClockwiseTriangle, Side::Back, false, false}, {&kClockwiseTriangle, Side::Back, false, true},
      {&kClockwiseTriangle, Side::Double, false, true},       {&kCounterClockwiseTriangle, Side::Double, false, true},
      // A negative determinant makes clockwise the front, as in three.js.
      {&kCounterClockwiseTriangle, Side::Front, true, false}, {&kClockwiseTriangle, Side::Front, true, true},
  };
  for (const Case& test_case : cases) {
    TestScene test;
    size_t mesh = test.add(*test_case.triangle, {}, kPositionVertexShader, kRedFragmentShader);
    test.material(mesh).side = test_case.side;
    if (test_case.mirrored) test.scene.meshes[mesh].world = glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
    Framebuffer frame = llvmpipe().draw(test.reference()).frame;
    // The shader ignores the world matrix, so only the facing rule changes.
    EXPECT_EQ(covered_count(frame) > 0, test_case.drawn)
        << "side " << static_cast<int>(test_case.side) << " mirrored " << test_case.mirrored << " clockwise "
        << (test_case.triangle == &kClockwiseTriangle);
  }
}

TEST(Reference, TransformFeedbackReturnsEachVertexsOutputs) {
  TestScene test;
  const std::vector<glm::vec3> positions = {{-0.5f, -0.25f, 0.125f}, {0.75f, -0.5f, 0.0f}, {0.0f, 0.5f, -0.25f}};
  size_t mesh = test.add(positions, {},
                         "attribute vec3 position;\n"
                         "varying vec3 doubled;\n"
                         "varying float ten;\n"
                         "void main() { doubled = position * 2.0; ten = 10.0; gl_Position = vec4(position, 1.0); }\n",
                         "precision mediump float;\n"
                         "varying vec3 doubled;\n"
                         "varying float ten;\n"
                         "void main() { gl_FragColor = vec4(doubled, ten); }\n");
  declare(test.vertex(mesh), test.vertex(mesh).varyings, "doubled", float_type(3));
  declare(test.vertex(mesh), test.vertex(mesh).varyings, "ten", float_type(1));
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  ASSERT_EQ(frame.vertex_outputs.size(), 1u);
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  ASSERT_EQ(outputs.vertex_count, 3u);
  ASSERT_EQ(outputs.names, (std::vector<std::string>{"gl_Position", "doubled", "ten"}));
  EXPECT_EQ(outputs.floats_per_vertex, 8u);
  ASSERT_EQ(outputs.values.size(), 24u);
  int position = outputs.offset_of("gl_Position"), doubled = outputs.offset_of("doubled"),
      ten = outputs.offset_of("ten");
  ASSERT_GE(position, 0);
  ASSERT_GE(doubled, 0);
  ASSERT_GE(ten, 0);
  EXPECT_EQ(outputs.offset_of("missing"), -1);
  for (uint32_t vertex = 0; vertex < 3; ++vertex) {
    const float* values = outputs.vertex(vertex);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_FLOAT_EQ(values[position + axis], positions[vertex][axis]) << vertex;
      EXPECT_FLOAT_EQ(values[doubled + axis], 2.0f * positions[vertex][axis]) << vertex;
    }
    EXPECT_FLOAT_EQ(values[position + 3], 1.0f);
    EXPECT_FLOAT_EQ(values[ten], 10.0f);
  }
}

TEST(Reference, IndexedMeshCapturesEachUniqueVertexOnce) {
  TestScene test;
  test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  ASSERT_EQ(outputs.vertex_count, 4u);
  ASSERT_EQ(outputs.values.size(), 16u);
  for (uint32_t vertex = 0; vertex < 4; ++vertex) {
    EXPECT_FLOAT_EQ(outputs.vertex(vertex)[0], kFullScreenQuad[vertex].x);
    EXPECT_FLOAT_EQ(outputs.vertex(vertex)[1], kFullScreenQuad[vertex].y);
  }
}

TEST(Reference, MissingAttributeReadsZeroZeroZeroOne) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex,
                         "attribute vec3 position;\n"
                         "attribute vec4 extra;\n"
                         "varying vec4 seen;\n"
                         "void main() { seen = extra; gl_Position = vec4(position, 1.0); }\n",
                         "precision mediump float;\n"
                         "varying vec4 seen;\n"
                         "void main() { gl_FragColor = vec4(seen.w, seen.x, seen.y, 1.0); }\n");
  declare(test.vertex(mesh), test.vertex(mesh).attributes, "extra", float_type(4));
  declare(test.vertex(mesh), test.vertex(mesh).varyings, "seen", float_type(4));
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  EXPECT_EQ(pixel(frame.frame, 7, 7), glm::vec4(1, 0, 0, 1));
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  int seen = outputs.offset_of("seen");
  ASSERT_GE(seen, 0);
  for (uint32_t vertex = 0; vertex < outputs.vertex_count; ++vertex)
    EXPECT_EQ(glm::vec4(outputs.vertex(vertex)[seen], outputs.vertex(vertex)[seen + 1],
                        outputs.vertex(vertex)[seen + 2], outputs.vertex(vertex)[seen + 3]),
              glm::vec4(0, 0, 0, 1));
}

TEST(Reference, ShaderWithoutGeometryAttributesStillDraws) {
  // Only a missing attribute: generic attribute 0 must still get an array.
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex,
                         "attribute vec4 corner;\n"
                         "void main() { gl_Position = vec4(corner.xyz, corner.w); }\n",
                         kRedFragmentShader);
  Program& vertex = test.vertex(mesh);
  vertex.attributes.clear();
  declare(vertex, vertex.attributes, "corner", float_type(4));
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  ASSERT_EQ(outputs.vertex_count, 4u);
  EXPECT_FLOAT_EQ(outputs.vertex(2)[3], 1.0f);  // gl_Position = (0,0,0,1) at every vertex
  EXPECT_EQ(covered_count(frame.frame), 0);    // every triangle is degenerate
}

TEST(Reference, AttributeMissingFromTheInterfaceIsStillFed) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  test.vertex(mesh).attributes.clear();
  EXPECT_EQ(covered_count(llvmpipe().draw(test.reference()).frame), kSide * kSide);
}

TEST(Reference, TransformsAndMaterialUniformsAreUploaded) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex,
                         "uniform mat4 modelViewMatrix;\n"
                         "uniform mat4 projectionMatrix;\n"
                         "attribute vec3 position;\n"
                         "void main() { gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }\n",
                         "precision mediump float;\n"
                         "uniform float brightness;\n"
                         "void main() { gl_FragColor = vec4(brightness, 0.0, 0.0, 1.0); }\n");
  test.scene.meshes[mesh].world =
      glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, 0.0f, 0.0f)), glm::vec3(0.5f));
  test.camera.projection = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 2.0f, 1.0f));
  test.material(mesh).uniforms = {{"brightness", {{"value", 0.6}}}};
  declare(test.vertex(mesh), test.vertex(mesh).uniforms, "modelViewMatrix", float_type(4, 4), true);
  declare(test.vertex(mesh), test.vertex(mesh).uniforms, "projectionMatrix", float_type(4, 4), true);
  declare(test.fragment(mesh), test.fragment(mesh).uniforms, "brightness", float_type(1));
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  ASSERT_EQ(outputs.vertex_count, 4u);
  for (uint32_t vertex = 0; vertex < 4; ++vertex) {
    EXPECT_FLOAT_EQ(outputs.vertex(vertex)[0], 0.25f + 0.5f * kFullScreenQuad[vertex].x);
    EXPECT_FLOAT_EQ(outputs.vertex(vertex)[1], 2.0f * 0.5f * kFullScreenQuad[vertex].y);
  }
  // x from -0.25 to 0.75: columns 6..13 of 16; full height.
  EXPECT_NEAR(pixel(frame.frame, 10, 0).r, 0.6f, 1.0f / 255.0f);
  EXPECT_EQ(pixel(frame.frame, 2, 8), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(covered_count(frame.frame), 8 * kSide);
}

TEST(Reference, StructArrayAndBoolUniformsAreUploaded) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader,
                         "precision mediump float;\n"
                         "struct Light { vec3 color; float strength; };\n"
                         "uniform Light light;\n"
                         "uniform float weights[3];\n"
                         "uniform bool enabled;\n"
                         "uniform int divisor;\n"
                         "void main() {\n"
                         "  float sum = weights[0] + weights[1] + weights[2];\n"
                         "  vec3 color = light.color * light.strength * sum / float(divisor);\n"
                         "  gl_FragColor = vec4(enabled ? color : vec3(1.0), 1.0);\n"
                         "}\n");
  test.material(mesh).uniforms = nlohmann::json::parse(R"({
    "light": {"value": {"color": {"x": 1, "y": 0.5, "z": 0.25}, "strength": 0.5}},
    "weights": {"value": [0.5, 0.25, 0.25]},
    "enabled": {"value": true},
    "divisor": {"value": 2}})");
  Type light;
  light.base = Type::Base::Struct;
  light.struct_name = "Light";
  light.fields = {{"color", float_type(3)}, {"strength", float_type(1)}};
  Type weights = float_type(1);
  weights.array_size = 3;
  Type enabled;
  enabled.base = Type::Base::Bool;
  Type divisor;
  divisor.base = Type::Base::Int;
  Program& fragment = test.fragment(mesh);
  declare(fragment, fragment.uniforms, "light", light);
  declare(fragment, fragment.uniforms, "weights", weights);
  declare(fragment, fragment.uniforms, "enabled", enabled);
  declare(fragment, fragment.uniforms, "divisor", divisor);
  glm::vec4 color = pixel(llvmpipe().draw(test.reference()).frame, 8, 8);
  EXPECT_NEAR(color.r, 0.25f, 1.0f / 255.0f);
  EXPECT_NEAR(color.g, 0.125f, 1.0f / 255.0f);
  EXPECT_NEAR(color.b, 0.0625f, 1.0f / 255.0f);
}

TEST(Reference, ArrayVaryingIsCapturedElementByElement) {
  TestScene test;
  size_t mesh = test.add(kCounterClockwiseTriangle, {},
                         "attribute vec3 position;\n"
                         "varying float parts[2];\n"
                         "void main() { parts[0] = position.x; parts[1] = 7.0; gl_Position = vec4(position, 1.0); }\n",
                         "precision mediump float;\n"
                         "varying float parts[2];\n"
                         "void main() { gl_FragColor = vec4(parts[0], parts[1], 0.0, 1.0); }\n");
  Type parts = float_type(1);
  parts.array_size = 2;
  declare(test.vertex(mesh), test.vertex(mesh).varyings, "parts", parts);
  VertexOutputTable outputs = llvmpipe().draw(test.reference()).vertex_outputs[0];
  ASSERT_EQ(outputs.names, (std::vector<std::string>{"gl_Position", "parts[0]", "parts[1]"}));
  ASSERT_EQ(outputs.vertex_count, 3u);
  for (uint32_t vertex = 0; vertex < 3; ++vertex) {
    EXPECT_FLOAT_EQ(outputs.vertex(vertex)[outputs.offset_of("parts[0]")], kCounterClockwiseTriangle[vertex].x);
    EXPECT_FLOAT_EQ(outputs.vertex(vertex)[outputs.offset_of("parts[1]")], 7.0f);
  }
}

TEST(Reference, NearerQuadWinsTheDepthTest) {
  TestScene test;
  test.add({{-1, -1, -0.5f}, {1, -1, -0.5f}, {1, 1, -0.5f}, {-1, 1, -0.5f}}, kQuadIndex, kPositionVertexShader,
           kRedFragmentShader);
  test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader,
           "precision mediump float;\nvoid main() { gl_FragColor = vec4(0.0, 1.0, 0.0, 1.0); }\n");
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  EXPECT_EQ(pixel(frame.frame, 4, 4), glm::vec4(1, 0, 0, 1));
  EXPECT_NEAR(frame.frame.depth[4 * kSide + 4], 0.25f, 1e-5f);
  // With the depth test off the later quad overwrites.
  test.material(1).depth_test = false;
  frame = llvmpipe().draw(test.reference());
  EXPECT_EQ(pixel(frame.frame, 4, 4), glm::vec4(0, 1, 0, 1));
}

TEST(Reference, TransparentMaterialBlendsOverTheBackground) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader,
                         "precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0, 1.0, 0.0, 0.5); }\n");
  test.scene.background = glm::vec3(0.0f, 0.0f, 1.0f);
  Framebuffer opaque = llvmpipe().draw(test.reference()).frame;
  // Without blending the fragment's colour and alpha are stored as they are.
  EXPECT_EQ(pixel(opaque, 1, 1).r, 1.0f);
  EXPECT_NEAR(pixel(opaque, 1, 1).a, 0.5f, 1.0f / 255.0f);
  EXPECT_EQ(pixel(opaque, 1, 1).b, 0.0f);
  test.material(mesh).transparent = true;
  Framebuffer blended = llvmpipe().draw(test.reference()).frame;
  glm::vec4 color = pixel(blended, 1, 1);
  EXPECT_NEAR(color.r, 0.5f, 1.0f / 255.0f);
  EXPECT_NEAR(color.b, 0.5f, 1.0f / 255.0f);
  // Alpha blends with ONE, not SRC_ALPHA: 0.5 * 1 + 1 * (1 - 0.5), not 0.75.
  EXPECT_EQ(color.a, 1.0f);
}

TEST(Reference, ColorWriteOffStillCovers) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  test.material(mesh).color_write = false;
  Framebuffer frame = llvmpipe().draw(test.reference()).frame;
  EXPECT_EQ(pixel(frame, 8, 8), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(covered_count(frame), kSide * kSide);
}

TEST(Reference, DiscardedFragmentsAreNotCovered) {
  TestScene test;
  test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader,
           "precision mediump float;\n"
           "void main() { if (gl_FragCoord.x < 4.0) discard; gl_FragColor = vec4(1.0); }\n");
  Framebuffer frame = llvmpipe().draw(test.reference()).frame;
  EXPECT_EQ(covered_count(frame), (kSide - 4) * kSide);
  EXPECT_EQ(frame.covered[3], 0);
  EXPECT_EQ(frame.covered[4], 1);
}

TEST(Reference, PointsUseTheShadersSizeAndSpriteCoordinates) {
  TestScene test;
  // Centred on the corner (8, 8): a 4×4 square over columns and rows 6..9.
  size_t mesh = test.add({{0.0f, 0.0f, 0.0f}}, {},
                         "attribute vec3 position;\n"
                         "void main() { gl_PointSize = 4.0; gl_Position = vec4(position, 1.0); }\n",
                         "precision mediump float;\n"
                         "void main() { gl_FragColor = vec4(gl_PointCoord, 0.0, 1.0); }\n");
  test.scene.meshes[mesh].primitive = PrimitiveKind::Points;
  test.scene.meshes[mesh].type = "Points";
  Framebuffer frame = llvmpipe().draw(test.reference()).frame;
  EXPECT_EQ(covered_count(frame), 16);
  EXPECT_EQ(frame.covered[6 * kSide + 6], 1);
  EXPECT_EQ(frame.covered[9 * kSide + 9], 1);
  // gl_PointCoord starts at the point's top-left corner (GLSL ES 1.00 §7.2).
  EXPECT_NEAR(pixel(frame, 6, 6).r, 0.125f, 1.0f / 255.0f);
  EXPECT_NEAR(pixel(frame, 6, 6).g, 0.125f, 1.0f / 255.0f);
  EXPECT_NEAR(pixel(frame, 9, 9).g, 0.875f, 1.0f / 255.0f);
}

TEST(Reference, InvisibleMeshIsSkipped) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  test.scene.meshes[mesh].visible = false;
  ReferenceFrame frame = llvmpipe().draw(test.reference());
  EXPECT_EQ(covered_count(frame.frame), 0);
  EXPECT_TRUE(frame.vertex_outputs[0].values.empty());
}

// The lecture's Gouraud shaders compiled by the frontend, with the three.js
// prelude, as the cli hands them over.
TEST(Reference, LectureSceneWithThePreludeMatchesTheMatrices) {
  const std::string vertex_text =
      "varying vec3 point_color;\n"
      "void main() {\n"
      "  vec4 point_position = modelViewMatrix * vec4(position, 1.0);\n"
      "  vec3 N = normalize(normalMatrix * normal);\n"
      "  point_color = color * (0.4 + 0.6 * max(dot(N, normalize(vec3(5.0) - point_position.xyz)), 0.0));\n"
      "  gl_Position = projectionMatrix * point_position;\n"
      "}\n";
  const std::string fragment_text =
      "varying vec3 point_color;\nvoid main() { gl_FragColor = vec4(point_color, 1.0); }\n";
  Scene scene = lecture_scene(10, vertex_text, fragment_text);
  const Mesh& mesh = scene.meshes[0];
  MaterialOptions options;
  options.vertex_colors = mesh.material->vertex_colors;
  ShaderPair pair;
  pair.vertex.file = "lecture.vert";
  pair.vertex.text = vertex_text;
  pair.fragment.file = "lecture.frag";
  pair.fragment.text = fragment_text;
  CompiledPair compiled = compile_pair(pair, options);
  ASSERT_TRUE(compiled.ok());

  ReferenceScene reference;
  reference.scene = &scene;
  reference.camera = &scene.cameras[0];
  reference.width = reference.height = 100;
  reference.meshes.push_back({&mesh, prelude_text(Stage::Vertex, options) + vertex_text,
                              prelude_text(Stage::Fragment, options) + fragment_text, &compiled.vertex,
                              &compiled.fragment});
  ReferenceFrame frame = llvmpipe().draw(reference);
  EXPECT_TRUE(frame.warnings.empty()) << frame.warnings[0];

  // The knot fills a good part of the frame, lit between 0.4 and 1.
  int covered = covered_count(frame.frame);
  EXPECT_GT(covered, 100 * 100 / 10);
  EXPECT_LT(covered, 100 * 100 / 2);
  for (size_t i = 0; i < frame.frame.covered.size(); ++i) {
    if (!frame.frame.covered[i]) continue;
    ASSERT_GE(frame.frame.color[i * 4], 0.39f) << i;
  }

  // Every vertex went through projectionMatrix * modelViewMatrix.
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  const Geometry& geometry = *mesh.geometry;
  ASSERT_EQ(outputs.vertex_count, geometry.vertex_count);
  int position_offset = outputs.offset_of("gl_Position");
  ASSERT_GE(position_offset, 0);
  ASSERT_GE(outputs.offset_of("point_color"), 0);
  MeshTransforms transforms = mesh_transforms(mesh, scene.cameras[0]);
  const VertexAttribute* positions = geometry.find("position");
  ASSERT_NE(positions, nullptr);
  for (uint32_t vertex = 0; vertex < geometry.vertex_count; vertex += 97) {
    const float* p = &positions->data[vertex * 3];
    glm::vec4 expected = transforms.projection * transforms.model_view * glm::vec4(p[0], p[1], p[2], 1.0f);
    for (int axis = 0; axis < 4; ++axis)
      EXPECT_NEAR(outputs.vertex(vertex)[position_offset + axis], expected[axis], 1e-4f) << vertex << " " << axis;
  }
}

TEST(Reference, ShaderThatFailsToCompileGivesAnError) {
  TestScene test;
  test.add(kFullScreenQuad, kQuadIndex, "attribute vec3 position;\nvoid main() { gl_Position = position; }\n",
           kRedFragmentShader);
  try {
    llvmpipe().draw(test.reference());
    FAIL() << "expected a ReferenceError";
  } catch (const ReferenceError& error) {
    std::string message = error.what();
    EXPECT_NE(message.find("vertex shader of mesh 'mesh0' does not compile"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_FALSE(error.info_log().empty());
  }
  // The driver still works afterwards.
  TestScene good;
  good.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
  EXPECT_EQ(covered_count(llvmpipe().draw(good.reference()).frame), kSide * kSide);
}

TEST(Reference, ShadersThatFailToLinkGiveAnError) {
  TestScene test;
  test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader,
           "precision mediump float;\nvarying vec3 never_written_by_the_vertex_shader;\n"
           "void main() { gl_FragColor = vec4(never_written_by_the_vertex_shader, 1.0); }\n");
  EXPECT_THROW(llvmpipe().draw(test.reference()), ReferenceError);
}

TEST(Reference, BadInputIsRefused) {
  TestScene test;
  size_t mesh = test.add(kFullScreenQuad, {0, 1, 7}, kPositionVertexShader, kRedFragmentShader);
  EXPECT_THROW(llvmpipe().draw(test.reference()), ReferenceError);
  test.geometry(mesh).index = kQuadIndex;
  test.geometry(mesh).attributes[0].data.resize(6);
  EXPECT_THROW(llvmpipe().draw(test.reference()), ReferenceError);
  EXPECT_THROW(llvmpipe().draw(test.reference(0, 10)), ReferenceError);
  ReferenceScene no_programs = test.reference();
  no_programs.meshes[0].vertex = nullptr;
  EXPECT_THROW(llvmpipe().draw(no_programs), ReferenceError);
}

TEST(Reference, VersionLineIsAddedOnce) {
  EXPECT_EQ(versioned_source("void main() {}"), "#version 100\nvoid main() {}");
  EXPECT_EQ(versioned_source("\n#version 100\nvoid main() {}"), "\n#version 100\nvoid main() {}");
}

TEST(Reference, DriverChoiceIsFixedPerProcess) {
  llvmpipe();
  EXPECT_THROW(make_reference_driver("softpipe"), std::runtime_error);
  EXPECT_THROW(make_reference_driver("llvmpipe", ReferenceDriverOptions{3}), std::runtime_error);
  EXPECT_THROW(make_reference_driver("nopipe"), std::runtime_error);
  EXPECT_EQ(make_reference_driver("llvmpipe")->name(), "llvmpipe");
}

// softpipe needs a process of its own: the threadsafe death-test style runs
// the statement in a freshly executed copy of this test binary.
TEST(ReferenceSoftpipe, DrawsTheSameRedQuad) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        std::unique_ptr<ReferenceDriver> driver = make_reference_driver("softpipe");
        TestScene test;
        test.add(kFullScreenQuad, kQuadIndex, kPositionVertexShader, kRedFragmentShader);
        ReferenceFrame frame = driver->draw(test.reference());
        bool red = covered_count(frame.frame) == kSide * kSide && pixel(frame.frame, 3, 12) == glm::vec4(1, 0, 0, 1);
        bool softpipe = frame.renderer.find("softpipe") != std::string::npos && driver->name() == "softpipe";
        bool captured = frame.vertex_outputs[0].vertex_count == 4 && frame.vertex_outputs[0].vertex(2)[0] == 1.0f;
        std::exit(red && softpipe && captured ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace glint
