// render(): whole draws with hand-built Programs (and, where the frontend is
// present, compiled GLSL): coverage, clipping, culling, depth, discard,
// derivatives, statistics and refused sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "frontend/frontend.h"
#include "interp/program.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "runtime/pipeline/worker_pool.h"
#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"
#include "tools/check/draw_findings.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/scene_input.h"

namespace glint {
namespace {

// Builds small Programs by hand, register by register.
class ProgramBuilder {
 public:
  explicit ProgramBuilder(Stage stage) {
    program_.stage = stage;
    program_.files.push_back("hand-built");
    program_.locations.push_back({});
    program_.calls.push_back({});
  }

  uint32_t registers(uint32_t count, ScalarKind kind = ScalarKind::Float) {
    const uint32_t first = program_.register_count();
    for (uint32_t i = 0; i < count; ++i) program_.register_kinds.push_back(kind);
    return first;
  }
  uint32_t constant(float value) {
    const uint32_t reg = registers(1);
    Constant constant;
    constant.reg = reg;
    std::memcpy(&constant.bits, &value, sizeof value);
    program_.constants.push_back(constant);
    return reg;
  }
  void op(Op op, uint32_t dst, uint32_t a = kNoRegister, uint32_t b = kNoRegister, uint32_t c = kNoRegister) {
    Instruction instruction;
    instruction.op = op;
    instruction.dst = dst;
    instruction.a = a;
    instruction.b = b;
    instruction.c = c;
    program_.code.push_back(instruction);
  }
  void control(Op op, uint32_t a = kNoRegister) { this->op(op, kNoRegister, a); }

  static Variable variable(const std::string& name, uint8_t size, uint32_t first) {
    Variable variable;
    variable.name = name;
    variable.type.base = Type::Base::Float;
    variable.type.vector_size = size;
    variable.first_register = first;
    return variable;
  }
  uint32_t attribute(const std::string& name, uint8_t size) {
    const uint32_t first = registers(size);
    program_.attributes.push_back(variable(name, size, first));
    return first;
  }
  // A varying; `read` false declares it with no registers (the pruned case).
  uint32_t varying(const std::string& name, uint8_t size, bool read = true) {
    const uint32_t first = read ? registers(size) : kNoRegister;
    program_.varyings.push_back(variable(name, size, first));
    return first;
  }
  uint32_t position() { return program_.builtins.position = registers(4); }
  uint32_t frag_color() { return program_.builtins.frag_color = registers(4); }
  uint32_t frag_coord() { return program_.builtins.frag_coord = registers(4); }
  uint32_t front_facing() { return program_.builtins.front_facing = registers(1, ScalarKind::Bool); }

  Program build() const { return program_; }

 private:
  Program program_;
};

// gl_Position = position (clip space, vec4); vColor = color.
Program pass_through_vertex() {
  ProgramBuilder builder(Stage::Vertex);
  const uint32_t position = builder.attribute("position", 4);
  const uint32_t color = builder.attribute("color", 4);
  const uint32_t out = builder.position();
  const uint32_t v_color = builder.varying("vColor", 4);
  for (uint32_t c = 0; c < 4; ++c) builder.op(Op::Move, out + c, position + c);
  for (uint32_t c = 0; c < 4; ++c) builder.op(Op::Move, v_color + c, color + c);
  return builder.build();
}

// gl_FragColor = vColor.
Program color_fragment() {
  ProgramBuilder builder(Stage::Fragment);
  const uint32_t v_color = builder.varying("vColor", 4);
  const uint32_t out = builder.frag_color();
  for (uint32_t c = 0; c < 4; ++c) builder.op(Op::Move, out + c, v_color + c);
  return builder.build();
}

struct TestMesh {
  std::vector<glm::vec4> positions;  // clip space
  std::vector<glm::vec4> colors;
  std::vector<uint32_t> index;
  Side side = Side::Double;
  glm::mat4 world{1.0f};
  bool depth_test = true;
  bool transparent = false;
  PrimitiveKind primitive = PrimitiveKind::Triangles;
  bool visible = true;
};

std::vector<float> flatten(const std::vector<glm::vec4>& values) {
  std::vector<float> flat;
  for (const glm::vec4& v : values) flat.insert(flat.end(), {v.x, v.y, v.z, v.w});
  return flat;
}

Scene make_scene(const std::vector<TestMesh>& meshes) {
  Scene scene;
  for (const TestMesh& test : meshes) {
    auto geometry = std::make_shared<Geometry>();
    geometry->type = "BufferGeometry";
    geometry->vertex_count = static_cast<uint32_t>(test.positions.size());
    geometry->attributes.push_back({"position", 4, flatten(test.positions)});
    std::vector<glm::vec4> colors = test.colors;
    colors.resize(test.positions.size(), colors.empty() ? glm::vec4(1.0f) : colors.back());
    geometry->attributes.push_back({"color", 4, flatten(colors)});
    geometry->index = test.index;
    auto material = std::make_shared<Material>();
    material->type = "ShaderMaterial";
    material->side = test.side;
    material->depth_test = test.depth_test;
    material->transparent = test.transparent;
    scene.geometries.push_back(geometry);
    scene.materials.push_back(material);
    Mesh mesh;
    mesh.world = test.world;
    mesh.geometry = geometry;
    mesh.material = material;
    mesh.primitive = test.primitive;
    mesh.visible = test.visible;
    scene.meshes.push_back(mesh);
  }
  scene.cameras.push_back(Camera{});
  return scene;
}

RenderResult draw(const std::vector<TestMesh>& meshes, const Program& vertex, const Program& fragment, int width,
                  int height, ExecutionOptions execution = {}) {
  const Scene scene = make_scene(meshes);
  std::vector<MeshPrograms> programs(meshes.size(), MeshPrograms{&vertex, &fragment});
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.execution = execution;
  return render(scene, scene.cameras[0], programs, options);
}

// Two triangles covering NDC [-1, 1]^2 at depth z.
TestMesh full_screen(float z = 0.0f, glm::vec4 color = glm::vec4(1.0f)) {
  TestMesh mesh;
  mesh.positions = {{-1, -1, z, 1}, {1, -1, z, 1}, {1, 1, z, 1}, {-1, -1, z, 1}, {1, 1, z, 1}, {-1, 1, z, 1}};
  mesh.colors = {color};
  return mesh;
}

// The colour at GL window pixel (x, y), y = 0 the bottom row.
glm::vec4 pixel(const Framebuffer& frame, int x, int y) {
  const size_t at = (static_cast<size_t>(frame.height - 1 - y) * frame.width + x) * 4;
  return {frame.color[at], frame.color[at + 1], frame.color[at + 2], frame.color[at + 3]};
}
bool covered(const Framebuffer& frame, int x, int y) {
  return frame.covered[static_cast<size_t>(frame.height - 1 - y) * frame.width + x] != 0;
}
int covered_count(const Framebuffer& frame) {
  int count = 0;
  for (uint8_t c : frame.covered) count += c;
  return count;
}

TEST(Render, FragCoordOfAFullScreenQuad) {
  const int width = 37, height = 23;
  ProgramBuilder builder(Stage::Fragment);
  const uint32_t coord = builder.frag_coord();
  const uint32_t out = builder.frag_color();
  const uint32_t inverse_width = builder.constant(1.0f / width), inverse_height = builder.constant(1.0f / height);
  const uint32_t zero = builder.constant(0.0f), one = builder.constant(1.0f);
  builder.op(Op::FloatMultiply, out, coord, inverse_width);
  builder.op(Op::FloatMultiply, out + 1, coord + 1, inverse_height);
  builder.op(Op::Move, out + 2, zero);
  builder.op(Op::Move, out + 3, one);
  const Program fragment = builder.build();
  const Program vertex = pass_through_vertex();
  const RenderResult result = draw({full_screen()}, vertex, fragment, width, height);
  ASSERT_FALSE(result.error.failed()) << result.error.message;
  EXPECT_EQ(result.statistics.fragments_shaded, uint64_t(width) * height);
  const Framebuffer& frame = result.frame;
  for (int row = 0; row < height; ++row) {
    for (int x = 0; x < width; ++x) {
      // Row 0 of the framebuffer is the top of the image: GL y = H - 1 - row.
      const size_t at = (static_cast<size_t>(row) * width + x) * 4;
      ASSERT_NEAR(frame.color[at], (x + 0.5f) / width, 1e-6f) << x << "," << row;
      ASSERT_NEAR(frame.color[at + 1], (height - row - 0.5f) / height, 1e-6f) << x << "," << row;
    }
  }
  // rgba8 quantizes as GL's UNORM8: round(c * 255).
  const std::vector<uint8_t> bytes = frame.rgba8();
  ASSERT_EQ(bytes.size(), size_t(width) * height * 4);
  EXPECT_EQ(bytes[0], static_cast<uint8_t>(std::lround(0.5f / width * 255.0f)));
  EXPECT_EQ(bytes[1], static_cast<uint8_t>(std::lround((height - 0.5f) / height * 255.0f)));
  EXPECT_EQ(bytes[3], 255);
}

TEST(Render, SharedEdgesAreHitExactlyOnce) {
  // A fan of four triangles around an off-centre point, blended so that a
  // second hit on a pixel would change its value.
  const int width = 31, height = 27;
  TestMesh mesh;
  const glm::vec4 centre(0.13f, -0.27f, 0, 1);
  const glm::vec4 corners[4] = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}, {-1, 1, 0, 1}};
  for (int k = 0; k < 4; ++k) mesh.positions.insert(mesh.positions.end(), {centre, corners[k], corners[(k + 1) % 4]});
  mesh.colors = {glm::vec4(0.5f, 0.5f, 0.5f, 0.5f)};
  mesh.transparent = true;
  mesh.depth_test = false;
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  const RenderResult result = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(result.statistics.fragments_shaded, uint64_t(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      // One NormalBlending hit on black: 0.5 * 0.5 + 0 * 0.5 = 0.25.
      ASSERT_NEAR(pixel(result.frame, x, y).r, 0.25f, 1e-6f) << x << "," << y;
      // Alpha blends with ONE, ONE_MINUS_SRC_ALPHA: 0.5 + 1 * 0.5.
      ASSERT_NEAR(pixel(result.frame, x, y).a, 1.0f, 1e-6f) << x << "," << y;
    }
  }
}

// Non-indexed geometry repeats a shared vertex in every triangle; a vertex
// with the same attribute values as an earlier one is not shaded again,
// but one that differs in any attribute is.
TEST(Render, RepeatedVerticesOfNonIndexedGeometryAreShadedOnce) {
  const int width = 12, height = 10;
  TestMesh mesh = full_screen();  // six vertices, two of them repeated
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  const RenderResult shared = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(shared.statistics.vertices_shaded, 4u);
  EXPECT_EQ(shared.statistics.fragments_shaded, uint64_t(width) * height);

  // The second triangle's copy of corner (1, 1) is now another colour.
  mesh.colors = {glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f),
                 glm::vec4(0.0f, 0.0f, 1.0f, 1.0f), glm::vec4(1.0f)};
  const RenderResult split = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(split.statistics.vertices_shaded, 5u);
  EXPECT_LT(pixel(split.frame, width - 2, height - 1).r, 1.0f) << "the blue corner's colour reaches the upper right";
  EXPECT_EQ(pixel(split.frame, width - 1, 0), glm::vec4(1.0f)) << "the first triangle keeps its white corner";
}

TEST(Render, IndexedGeometryShadesEachUsedVertexOnce) {
  const int width = 12, height = 10;
  TestMesh mesh;
  mesh.positions = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}, {-1, 1, 0, 1}, {0, 0, 0, 1}};  // the last is unused
  mesh.index = {0, 1, 2, 0, 2, 3};
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  const RenderResult result = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(result.statistics.vertices_shaded, 4u);
  EXPECT_EQ(result.statistics.triangles_in, 2u);
  EXPECT_EQ(result.statistics.fragments_shaded, uint64_t(width) * height);
  EXPECT_TRUE(result.warnings.empty());

  mesh.index.insert(mesh.index.end(), {0, 1, 9});  // 9 is past the vertices
  const RenderResult bad = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(bad.statistics.triangles_in, 2u) << "the triangle with a bad index is skipped";
  ASSERT_FALSE(bad.warnings.empty());
  EXPECT_NE(bad.warnings[0].find("index"), std::string::npos);
}

TEST(Render, HalfPixelRectangleCoversTheExpectedPixels) {
  // Window x in [2.5, 7.5], y in [3.5, 9.5]: columns 2..6, rows 3..8.
  const int width = 16, height = 16;
  auto ndc = [](float window, int size) { return window * 2.0f / size - 1.0f; };
  TestMesh mesh;
  const glm::vec4 a(ndc(2.5f, width), ndc(3.5f, height), 0, 1), b(ndc(7.5f, width), ndc(3.5f, height), 0, 1);
  const glm::vec4 c(ndc(7.5f, width), ndc(9.5f, height), 0, 1), d(ndc(2.5f, width), ndc(9.5f, height), 0, 1);
  mesh.positions = {a, b, c, a, c, d};
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  const RenderResult result = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(covered_count(result.frame), 30);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      EXPECT_EQ(covered(result.frame, x, y), x >= 2 && x <= 6 && y >= 3 && y <= 8) << x << "," << y;
    }
  }
}

// A unit cube around the origin, faces counter-clockwise seen from outside,
// each face its own colour, projected by `projection` (identity view).
TestMesh cube(const glm::mat4& projection) {
  TestMesh mesh;
  const glm::vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const glm::vec3 n = normals[f];
    const glm::vec3 u = std::fabs(n.x) > 0.5f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 v = glm::cross(n, u);
    // (u, v, n) right-handed so that -u-v, +u-v, +u+v winds counter-clockwise seen from +n.
    const glm::vec3 corners[4] = {n - u - v, n + u - v, n + u + v, n - u + v};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int i : order) {
      mesh.positions.push_back(projection * glm::vec4(corners[i], 1.0f));
      mesh.colors.push_back(glm::vec4(0.1f + 0.15f * f, 0.5f, 0.2f, 1.0f));
    }
  }
  return mesh;
}

TEST(Render, CubeSeenFromInside) {
  const int width = 40, height = 30;
  const glm::mat4 projection = glm::perspective(glm::radians(90.0f), float(width) / height, 0.1f, 10.0f);
  const Program vertex = pass_through_vertex(), fragment = color_fragment();

  TestMesh inside = cube(projection);
  inside.side = Side::Back;  // from inside, the faces wind clockwise: back faces
  const RenderResult back = draw({inside}, vertex, fragment, width, height);
  EXPECT_EQ(covered_count(back.frame), width * height) << "the walls surround the camera";
  EXPECT_GT(back.statistics.triangles_clipped, 0u) << "side walls reach behind the camera";
  EXPECT_EQ(back.statistics.fragments_shaded, uint64_t(width) * height) << "walls do not overlap on screen";
  // Straight ahead (down -z) is the face with normal (0, 0, -1), colour index 5.
  EXPECT_NEAR(pixel(back.frame, width / 2, height / 2).r, 0.1f + 0.15f * 5, 1e-6f);

  inside.side = Side::Front;
  const RenderResult front = draw({inside}, vertex, fragment, width, height);
  EXPECT_EQ(covered_count(front.frame), 0);
  EXPECT_GT(front.statistics.triangles_culled, 0u);
}

TEST(Render, TriangleCrossingTheNearPlaneIsClippedNotDropped) {
  const int width = 32, height = 32;
  TestMesh mesh;
  // The top vertex is behind the near plane (z < -w).
  mesh.positions = {{-0.8f, -0.8f, 0.5f, 1}, {0.8f, -0.8f, 0.5f, 1}, {0, 0.8f, -3.0f, 1}};
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  const RenderResult result = draw({mesh}, vertex, fragment, width, height);
  EXPECT_EQ(result.statistics.triangles_clipped, 1u);
  EXPECT_TRUE(covered(result.frame, width / 2, 4)) << "the part in front of the near plane is drawn";
  EXPECT_FALSE(covered(result.frame, width / 2, height - 5)) << "the part behind it is not";
  // The cut is at z = -w: a quarter of the way up from the base in NDC (z from
  // 0.5 to -3 crosses -1 at t = 1.5 / 3.5), so rows above that are empty.
  const float cut_y = -0.8f + 1.6f * (1.5f / 3.5f);
  const int cut_row = static_cast<int>((cut_y + 1.0f) * 0.5f * height);
  EXPECT_FALSE(covered(result.frame, width / 2, cut_row + 1));
  EXPECT_TRUE(covered(result.frame, width / 2, cut_row - 1));
}

// Writes gl_FrontFacing as red.
Program facing_fragment() {
  ProgramBuilder builder(Stage::Fragment);
  const uint32_t facing = builder.front_facing();
  const uint32_t out = builder.frag_color();
  const uint32_t one = builder.constant(1.0f);
  builder.op(Op::BoolToFloat, out, facing);
  builder.op(Op::Move, out + 1, one);
  builder.op(Op::Move, out + 2, one);
  builder.op(Op::Move, out + 3, one);
  return builder.build();
}

TEST(Render, MirroredWorldFlipsTheFrontFace) {
  const int width = 16, height = 16;
  TestMesh counter_clockwise;
  counter_clockwise.positions = {{-0.9f, -0.9f, 0, 1}, {0.9f, -0.9f, 0, 1}, {-0.9f, 0.9f, 0, 1}};
  counter_clockwise.side = Side::Front;
  const Program vertex = pass_through_vertex(), fragment = facing_fragment();

  const RenderResult plain = draw({counter_clockwise}, vertex, fragment, width, height);
  EXPECT_GT(covered_count(plain.frame), 0);
  EXPECT_EQ(pixel(plain.frame, 2, 2).r, 1.0f) << "gl_FrontFacing";

  TestMesh mirrored = counter_clockwise;
  mirrored.world = glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
  const RenderResult flipped = draw({mirrored}, vertex, fragment, width, height);
  EXPECT_EQ(covered_count(flipped.frame), 0) << "a mirrored mesh's CCW triangles are back faces";
  EXPECT_EQ(flipped.statistics.triangles_culled, 1u);

  mirrored.side = Side::Double;
  const RenderResult both = draw({mirrored}, vertex, fragment, width, height);
  EXPECT_EQ(pixel(both.frame, 2, 2).r, 0.0f) << "drawn, but as a back face";

  // BackSide on a plain mesh: three.js sets frontFace(CW) and culls BACK,
  // so a clockwise triangle is drawn and reads gl_FrontFacing = true.
  TestMesh clockwise = counter_clockwise;
  std::swap(clockwise.positions[1], clockwise.positions[2]);
  clockwise.side = Side::Back;
  const RenderResult back = draw({clockwise}, vertex, fragment, width, height);
  EXPECT_GT(covered_count(back.frame), 0);
  EXPECT_EQ(pixel(back.frame, 2, 2).r, 1.0f);
}

TEST(Render, DepthTestKeepsTheNearerQuad) {
  const int width = 8, height = 8;
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  const TestMesh near = full_screen(-0.5f, {1, 0, 0, 1});
  const TestMesh far = full_screen(0.5f, {0, 1, 0, 1});
  const RenderResult far_first = draw({far, near}, vertex, fragment, width, height);
  EXPECT_EQ(pixel(far_first.frame, 3, 3), glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(far_first.statistics.fragments_depth_failed, 0u);
  const RenderResult near_first = draw({near, far}, vertex, fragment, width, height);
  EXPECT_EQ(pixel(near_first.frame, 3, 3), glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(near_first.statistics.fragments_depth_failed, uint64_t(width) * height);
  // Window depth is (z_ndc + 1) / 2.
  EXPECT_NEAR(near_first.frame.depth[0], 0.25f, 1e-6f);

  TestMesh far_untested = far;
  far_untested.depth_test = false;
  const RenderResult untested = draw({near, far_untested}, vertex, fragment, width, height);
  EXPECT_EQ(pixel(untested.frame, 3, 3), glm::vec4(0, 1, 0, 1));
  EXPECT_NEAR(untested.frame.depth[0], 0.25f, 1e-6f) << "no depth test, no depth write";
}

TEST(Render, DiscardWritesNothing) {
  const int width = 16, height = 8;
  ProgramBuilder builder(Stage::Fragment);
  const uint32_t coord = builder.frag_coord();
  const uint32_t out = builder.frag_color();
  const uint32_t half = builder.constant(width / 2.0f), one = builder.constant(1.0f);
  const uint32_t left = builder.registers(1, ScalarKind::Bool);
  builder.op(Op::FloatLess, left, coord, half);
  builder.control(Op::IfBegin, left);
  builder.control(Op::Discard);
  builder.control(Op::EndIf);
  for (uint32_t c = 0; c < 4; ++c) builder.op(Op::Move, out + c, one);
  const Program fragment = builder.build();
  const Program vertex = pass_through_vertex();
  const RenderResult result = draw({full_screen(-0.5f)}, vertex, fragment, width, height);
  ASSERT_FALSE(result.error.failed()) << result.error.message;
  EXPECT_EQ(result.statistics.fragments_discarded, uint64_t(width / 2) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool kept = x >= width / 2;
      EXPECT_EQ(covered(result.frame, x, y), kept);
      EXPECT_EQ(pixel(result.frame, x, y), kept ? glm::vec4(1) : glm::vec4(0, 0, 0, 1));
      const float depth = result.frame.depth[static_cast<size_t>(height - 1 - y) * width + x];
      EXPECT_NEAR(depth, kept ? 0.25f : 1.0f, 1e-6f) << "a discarded fragment writes no depth";
    }
  }
}

TEST(Render, DerivativesOfAVaryingAreItsPlaneSlopes) {
  // u = 0.3 x_ndc + 0.2 y_ndc + 0.5 per vertex: dFdx(u) = 0.3 * 2/W and
  // dFdy(u) = 0.2 * 2/H, positive upwards as in GL.
  const int width = 20, height = 12;
  ProgramBuilder vertex_builder(Stage::Vertex);
  const uint32_t position = vertex_builder.attribute("position", 4);
  const uint32_t color = vertex_builder.attribute("color", 4);
  const uint32_t out_position = vertex_builder.position();
  const uint32_t u = vertex_builder.varying("u", 1);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.op(Op::Move, out_position + c, position + c);
  vertex_builder.op(Op::Move, u, color);
  const Program vertex = vertex_builder.build();

  ProgramBuilder builder(Stage::Fragment);
  const uint32_t u_in = builder.varying("u", 1);
  const uint32_t out = builder.frag_color();
  const uint32_t x_scale = builder.constant(0.5f * width / 0.6f), y_scale = builder.constant(0.5f * height / 0.4f);
  const uint32_t dx = builder.registers(1), dy = builder.registers(1), one = builder.constant(1.0f);
  builder.op(Op::DerivativeX, dx, u_in);
  builder.op(Op::DerivativeY, dy, u_in);
  builder.op(Op::FloatMultiply, out, dx, x_scale);
  builder.op(Op::FloatMultiply, out + 1, dy, y_scale);
  builder.op(Op::Move, out + 2, one);
  builder.op(Op::Move, out + 3, one);
  const Program fragment = builder.build();

  TestMesh mesh = full_screen();
  for (const glm::vec4& p : mesh.positions) mesh.colors.push_back(glm::vec4(0.3f * p.x + 0.2f * p.y + 0.5f));
  mesh.colors.erase(mesh.colors.begin());  // drop full_screen's single default colour
  const RenderResult result = draw({mesh}, vertex, fragment, width, height);
  ASSERT_FALSE(result.error.failed()) << result.error.message;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      ASSERT_NEAR(pixel(result.frame, x, y).r, 0.5f, 2e-3f) << x << "," << y;
      ASSERT_NEAR(pixel(result.frame, x, y).g, 0.5f, 2e-3f) << x << "," << y;
    }
  }
}

TEST(Render, UnreadVaryingsAreNotInterpolated) {
  const int width = 8, height = 8;
  ProgramBuilder vertex_builder(Stage::Vertex);
  const uint32_t position = vertex_builder.attribute("position", 4);
  const uint32_t out_position = vertex_builder.position();
  const uint32_t a = vertex_builder.varying("a", 4);
  const uint32_t b = vertex_builder.varying("b", 2);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.op(Op::Move, out_position + c, position + c);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.op(Op::Move, a + c, position + c);
  for (uint32_t c = 0; c < 2; ++c) vertex_builder.op(Op::Move, b + c, position + c);
  const Program vertex = vertex_builder.build();

  ProgramBuilder builder(Stage::Fragment);
  const uint32_t a_in = builder.varying("a", 4);
  builder.varying("b", 2, /*read=*/false);
  const uint32_t out = builder.frag_color();
  for (uint32_t c = 0; c < 4; ++c) builder.op(Op::Move, out + c, a_in + c);
  const Program fragment = builder.build();

  const RenderResult result = draw({full_screen()}, vertex, fragment, width, height);
  const uint64_t lanes = result.statistics.fragments_shaded + result.statistics.helper_invocations;
  // A shader without derivatives runs its covered pixels packed, with no helper lanes.
  EXPECT_EQ(result.statistics.fragments_shaded, uint64_t(width) * height);
  EXPECT_EQ(result.statistics.helper_invocations, 0u);
  EXPECT_EQ(result.statistics.varying_components_interpolated, 4 * lanes);
  EXPECT_NEAR(pixel(result.frame, width - 1, 0).r, (width - 0.5f) / width * 2 - 1, 1e-5f);
}

TEST(Render, MissingAttributeReadsDefaultWithAWarning) {
  const int width = 4, height = 4;
  ProgramBuilder vertex_builder(Stage::Vertex);
  const uint32_t position = vertex_builder.attribute("position", 4);
  const uint32_t normal = vertex_builder.attribute("normal", 4);
  const uint32_t out_position = vertex_builder.position();
  const uint32_t v_color = vertex_builder.varying("vColor", 4);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.op(Op::Move, out_position + c, position + c);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.op(Op::Move, v_color + c, normal + c);
  const Program vertex = vertex_builder.build();
  const Program fragment = color_fragment();
  const RenderResult result = draw({full_screen()}, vertex, fragment, width, height);
  bool warned = false;
  for (const std::string& warning : result.warnings) warned |= warning.find("'normal'") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(pixel(result.frame, 1, 1), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(covered_count(result.frame), width * height);
}

TEST(Render, StepBudgetStopsTheDraw) {
  ProgramBuilder vertex_builder(Stage::Vertex);
  const uint32_t position = vertex_builder.attribute("position", 4);
  const uint32_t out_position = vertex_builder.position();
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.op(Op::Move, out_position + c, position + c);
  vertex_builder.control(Op::LoopBegin);
  vertex_builder.op(Op::Move, out_position, position);
  vertex_builder.control(Op::LoopEnd);
  const Program vertex = vertex_builder.build();
  const Program fragment = color_fragment();
  ExecutionOptions execution;
  execution.step_budget = 1000;
  const RenderResult result = draw({full_screen()}, vertex, fragment, 8, 8, execution);
  EXPECT_TRUE(result.error.failed());
  EXPECT_EQ(covered_count(result.frame), 0);
}

TEST(Render, SkippedMeshesWarnAndDoNotCrash) {
  const Program vertex = pass_through_vertex(), fragment = color_fragment();
  TestMesh points = full_screen();
  points.primitive = PrimitiveKind::Points;
  TestMesh hidden = full_screen();
  hidden.visible = false;
  const RenderResult result = draw({points, hidden}, vertex, fragment, 8, 8);
  // Points are drawn (runtime/pipeline/point_setup.h, line_setup.h): of one-pixel points on the
  // clip volume's corners only the top-right one covers a pixel centre,
  // by the left/bottom-inclusive fill rule; the hidden mesh is skipped.
  EXPECT_EQ(covered_count(result.frame), 1);
  EXPECT_TRUE(covered(result.frame, 7, 7));
  EXPECT_TRUE(result.warnings.empty());

  const Scene scene = make_scene({full_screen()});
  RenderOptions options;
  options.width = options.height = 8;
  const RenderResult no_programs = render(scene, scene.cameras[0], {MeshPrograms{}}, options);
  EXPECT_EQ(covered_count(no_programs.frame), 0);
  ASSERT_EQ(no_programs.warnings.size(), 1u);
}

TEST(Render, AbsurdSizesAreRefusedBeforeAllocating) {
  const Scene scene = make_scene({});
  for (const glm::ivec2 size : {glm::ivec2(0, 10), glm::ivec2(10, -3), glm::ivec2(kMaxFramebufferSide + 1, 1),
                                glm::ivec2(kMaxFramebufferSide, kMaxFramebufferSide)}) {
    RenderOptions options;
    options.width = size.x;
    options.height = size.y;
    try {
      render(scene, scene.cameras[0], {}, options);
      ADD_FAILURE() << size.x << "x" << size.y << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos);
    }
  }
  RenderOptions fine;
  fine.width = 3;
  fine.height = 2;
  const RenderResult result = render(scene, scene.cameras[0], {}, fine);
  EXPECT_EQ(result.frame.color.size(), 3u * 2 * 4);
  EXPECT_EQ(pixel(result.frame, 0, 0), glm::vec4(0, 0, 0, 1)) << "cleared to opaque black";
}

// Compiles a pair of GLSL ES 1.00 shaders; fails the test with the
// diagnostics when they do not compile.
CompiledPair compile(const std::string& vertex, const std::string& fragment, bool raw) {
  ShaderPair sources;
  sources.vertex.file = "test.vert";
  sources.vertex.text = vertex;
  sources.fragment.file = "test.frag";
  sources.fragment.text = fragment;
  MaterialOptions options;
  options.raw = raw;
  CompiledPair compiled = compile_pair(sources, options);
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    if (diagnostic.severity == Diagnostic::Severity::Error) ADD_FAILURE() << format_diagnostic(diagnostic);
  }
  return compiled;
}

TEST(RenderGlsl, FragCoordFromCompiledShaders) {
  const int width = 37, height = 23;
  const CompiledPair compiled = compile(
      "attribute vec4 position;\nvoid main() { gl_Position = position; }\n",
      "precision highp float;\n"
      "void main() { gl_FragColor = vec4(gl_FragCoord.xy / vec2(37.0, 23.0), gl_FragCoord.z, 1.0); }\n",
      /*raw=*/true);
  ASSERT_TRUE(compiled.ok());
  const RenderResult result = draw({full_screen(0.5f)}, compiled.vertex, compiled.fragment, width, height);
  ASSERT_FALSE(result.error.failed()) << result.error.message;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::vec4 color = pixel(result.frame, x, y);
      ASSERT_NEAR(color.r, (x + 0.5f) / width, 1e-6f) << x << "," << y;
      ASSERT_NEAR(color.g, (y + 0.5f) / height, 1e-6f) << x << "," << y;
      ASSERT_NEAR(color.b, 0.75f, 1e-6f) << "gl_FragCoord.z is window depth";
    }
  }
}

TEST(RenderGlsl, LectureKnotWithCompiledShaders) {
  const std::string vertex =
      "varying vec3 vNormal;\n"
      "void main() {\n"
      "  vNormal = normalMatrix * normal;\n"
      "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
      "}\n";
  const std::string fragment =
      "varying vec3 vNormal;\n"
      "void main() { gl_FragColor = vec4(normalize(vNormal) * 0.5 + 0.5, 1.0); }\n";
  const CompiledPair compiled = compile(vertex, fragment, /*raw=*/false);
  ASSERT_TRUE(compiled.ok());
  const Scene scene = lecture_scene(0, vertex, fragment);
  ASSERT_FALSE(scene.meshes.empty());
  std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&compiled.vertex, &compiled.fragment});
  RenderOptions options;
  options.width = options.height = 100;
  const RenderResult result = render(scene, scene.cameras.at(0), programs, options);
  ASSERT_FALSE(result.error.failed()) << result.error.message;
  const Framebuffer& frame = result.frame;
  const int count = covered_count(frame);
  EXPECT_GT(count, 100 * 100 / 20);
  EXPECT_LT(count, 100 * 100 * 6 / 10);
  // The knot is centred: its covered pixels' bounding box is about the middle.
  int min_x = 100, max_x = -1, min_y = 100, max_y = -1;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 100; ++x) {
      if (!covered(frame, x, y)) continue;
      min_x = std::min(min_x, x), max_x = std::max(max_x, x), min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    }
  }
  EXPECT_NEAR((min_x + max_x) / 2.0, 50.0, 8.0);
  EXPECT_NEAR((min_y + max_y) / 2.0, 50.0, 8.0);
  EXPECT_FALSE(covered(frame, 0, 0));
  EXPECT_FALSE(covered(frame, 99, 99));
  // A closed, depth-tested surface: the front faces hide many fragments or
  // the back faces are culled, so each covered pixel holds a unit normal colour.
  EXPECT_GT(result.statistics.triangles_culled, 0u);
  EXPECT_EQ(result.statistics.varying_components_interpolated % 3, 0u);

  // Bands shaded on several threads give exactly the single-thread frame.
  for (int threads : {2, 3, 7}) {
    RenderOptions threaded = options;
    threaded.height = 99;  // odd, so the last band ends on a half quad
    RenderOptions single = threaded;
    threaded.threads = threads;
    const RenderResult one = render(scene, scene.cameras.at(0), programs, single);
    const RenderResult many = render(scene, scene.cameras.at(0), programs, threaded);
    EXPECT_EQ(many.frame.color, one.frame.color) << threads << " threads";
    EXPECT_EQ(many.frame.depth, one.frame.depth);
    EXPECT_EQ(many.frame.covered, one.frame.covered);
    EXPECT_EQ(many.statistics.fragments_shaded, one.statistics.fragments_shaded);
    EXPECT_EQ(many.statistics.triangles_culled, one.statistics.triangles_culled);
    EXPECT_EQ(many.statistics.fragments_depth_failed, one.statistics.fragments_depth_failed);
  }
}

// The late depth path (discard), blending and derivatives, on several
// threads: every tile or band boundary must give the one-thread frame.
TEST(RenderGlsl, ThreadsGiveTheSingleThreadFrameWithDiscardAndBlending) {
  const std::string vertex =
      "varying vec3 vNormal;\n"
      "varying vec2 vUv;\n"
      "void main() {\n"
      "  vNormal = normalMatrix * normal;\n"
      "  vUv = uv;\n"
      "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
      "}\n";
  const std::string fragment =
      "#extension GL_OES_standard_derivatives : enable\n"
      "varying vec3 vNormal;\n"
      "varying vec2 vUv;\n"
      "void main() {\n"
      "  if (fract(vUv.x * 20.0) < 0.3) discard;\n"
      "  float edge = length(vec2(dFdx(vUv.x), dFdy(vUv.y))) * 50.0;\n"
      "  gl_FragColor = vec4(normalize(vNormal) * 0.5 + 0.5, clamp(0.4 + edge, 0.0, 1.0));\n"
      "}\n";
  const CompiledPair compiled = compile(vertex, fragment, /*raw=*/false);
  ASSERT_TRUE(compiled.ok());
  Scene scene = lecture_scene(3, vertex, fragment);
  ASSERT_FALSE(scene.materials.empty());
  scene.materials[0]->transparent = true;
  scene.materials[0]->side = Side::Double;
  std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&compiled.vertex, &compiled.fragment});
  RenderOptions single;
  single.width = 83;
  single.height = 77;
  const RenderResult one = render(scene, scene.cameras.at(0), programs, single);
  ASSERT_FALSE(one.error.failed()) << one.error.message;
  ASSERT_GT(one.statistics.fragments_discarded, 0u);
  ASSERT_GT(covered_count(one.frame), 83 * 77 / 20);
  for (int threads : {2, 4, 16}) {
    RenderOptions threaded = single;
    threaded.threads = threads;
    const RenderResult many = render(scene, scene.cameras.at(0), programs, threaded);
    ASSERT_FALSE(many.error.failed()) << many.error.message;
    EXPECT_EQ(many.frame.color, one.frame.color) << threads << " threads";
    EXPECT_EQ(many.frame.depth, one.frame.depth) << threads << " threads";
    EXPECT_EQ(many.frame.covered, one.frame.covered) << threads << " threads";
    EXPECT_EQ(many.statistics.fragments_shaded, one.statistics.fragments_shaded);
    EXPECT_EQ(many.statistics.fragments_discarded, one.statistics.fragments_discarded);
    EXPECT_EQ(many.statistics.triangles_in, one.statistics.triangles_in);
  }
}

// One thread per quad row and more threads than rows still cover the frame once.
TEST(RenderGlsl, MoreThreadsThanRowsGiveTheSingleThreadFrame) {
  const std::string vertex = "void main() { gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }\n";
  const std::string fragment = "void main() { gl_FragColor = vec4(gl_FragCoord.xy / 9.0, gl_FragCoord.z, 1.0); }\n";
  const CompiledPair compiled = compile(vertex, fragment, /*raw=*/false);
  ASSERT_TRUE(compiled.ok());
  const Scene scene = lecture_scene(0, vertex, fragment);
  std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&compiled.vertex, &compiled.fragment});
  RenderOptions single;
  single.width = 9;
  single.height = 5;
  const RenderResult one = render(scene, scene.cameras.at(0), programs, single);
  ASSERT_GT(covered_count(one.frame), 0);
  RenderOptions threaded = single;
  threaded.threads = 12;
  const RenderResult many = render(scene, scene.cameras.at(0), programs, threaded);
  EXPECT_EQ(many.frame.color, one.frame.color);
  EXPECT_EQ(many.frame.covered, one.frame.covered);
}

// The lecture's Phong-like shaders, for the Renderer's tests.
const char* const kLitVertex =
    "varying vec3 normal_vector;\n"
    "varying vec3 point_position;\n"
    "void main() {\n"
    "  normal_vector = normalMatrix * normal;\n"
    "  point_position = (modelViewMatrix * vec4(position, 1.0)).xyz;\n"
    "  gl_Position = projectionMatrix * vec4(point_position, 1.0);\n"
    "}\n";
const char* const kLitFragment =
    "uniform vec3 light_position;\n"
    "varying vec3 normal_vector;\n"
    "varying vec3 point_position;\n"
    "void main() {\n"
    "  vec3 n = normalize(normal_vector);\n"
    "  vec3 l = normalize(light_position - point_position);\n"
    "  float specular = pow(max(dot(reflect(-l, n), normalize(-point_position)), 0.0), 20.0);\n"
    "  gl_FragColor = vec4(vec3(0.1) + max(dot(n, l), 0.0) * vec3(0.8, 0.3, 0.2) + specular, 1.0);\n"
    "}\n";
const char* const kCoordinateFragment =
    "void main() { gl_FragColor = vec4(fract(gl_FragCoord.xy / 17.0), gl_FragCoord.z, 1.0); }\n";

void expect_same_frame(const RenderResult& got, const RenderResult& expected, const std::string& what) {
  EXPECT_EQ(got.frame.color, expected.frame.color) << what;
  EXPECT_EQ(got.frame.depth, expected.frame.depth) << what;
  EXPECT_EQ(got.frame.covered, expected.frame.covered) << what;
  EXPECT_EQ(got.statistics.fragments_shaded, expected.statistics.fragments_shaded) << what;
  EXPECT_EQ(got.statistics.triangles_in, expected.statistics.triangles_in) << what;
  EXPECT_EQ(got.statistics.triangles_culled, expected.statistics.triangles_culled) << what;
  EXPECT_EQ(got.statistics.fragments_depth_failed, expected.statistics.fragments_depth_failed) << what;
  EXPECT_EQ(got.warnings, expected.warnings) << what;
}

// A Renderer keeps buffers, threads and executors between draws; every
// draw must still give what a fresh render() gives, also when the scene,
// its background or the programs change between frames.
TEST(Renderer, FrameAfterFrameGivesWhatOneOffRendersGive) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  const CompiledPair coordinates = compile(kLitVertex, kCoordinateFragment, /*raw=*/false);
  ASSERT_TRUE(lit.ok());
  ASSERT_TRUE(coordinates.ok());
  for (int threads : {1, 2, 3}) {
    RenderOptions options;
    options.width = 131;
    options.height = 119;
    options.threads = threads;
    Renderer renderer(options);
    for (int frame = 0; frame < 6; ++frame) {
      Scene scene = lecture_scene(frame * 40, kLitVertex, kLitFragment);
      if (frame == 3) scene.background = glm::vec3(0.25f, 0.5f, 0.75f);
      const CompiledPair& pair = frame == 4 ? coordinates : lit;
      const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&pair.vertex, &pair.fragment});
      const RenderResult fresh = render(scene, scene.cameras.at(0), programs, options);
      ASSERT_GT(covered_count(fresh.frame), 131 * 119 / 20);
      const RenderResult& reused = renderer.draw(scene, scene.cameras.at(0), programs);
      expect_same_frame(reused, fresh, std::to_string(threads) + " threads, frame " + std::to_string(frame));
    }
    const RenderResult taken = renderer.take_result();
    EXPECT_EQ(taken.frame.width, 131);
    // After take_result the renderer sizes a new frame.
    const Scene scene = lecture_scene(7, kLitVertex, kLitFragment);
    const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&lit.vertex, &lit.fragment});
    expect_same_frame(renderer.draw(scene, scene.cameras.at(0), programs),
                      render(scene, scene.cameras.at(0), programs, options), "after take_result");
  }
}

// Sees every batch and changes nothing.
class SilentObserver : public RenderObserver {
 public:
  void begin_batch(const InvocationBatch&) override {}
  void end_batch(const InvocationBatch&, LaneMask) override {}
  void after_instruction(uint32_t, LaneMask) override {}
};

// The lecture's knot, a three.js Geometry, reaches the vertex stage as 12000
// vertices of 2000 distinct ones. Shading each distinct one once gives the
// frame that shading all of them gives, as an observer (glint check) sees it.
TEST(RenderGlsl, ShadingRepeatedVerticesOnceGivesTheSameFrame) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  ASSERT_TRUE(lit.ok());
  const Scene scene = lecture_scene(5, kLitVertex, kLitFragment);
  const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&lit.vertex, &lit.fragment});
  RenderOptions options;
  options.width = 97;
  options.height = 89;
  const RenderResult once = render(scene, scene.cameras.at(0), programs, options);
  SilentObserver observer;
  options.observers = [&](size_t, Stage, size_t) -> RenderObserver* { return &observer; };
  const RenderResult every = render(scene, scene.cameras.at(0), programs, options);
  EXPECT_EQ(every.statistics.vertices_shaded, 12000u);
  EXPECT_LE(once.statistics.vertices_shaded, 12000u / 5);
  EXPECT_GE(once.statistics.vertices_shaded, 100u * 20u) << "the knot keeps 100 x 20 positions after mergeVertices";
  ASSERT_GT(covered_count(once.frame), 97 * 89 / 20);
  expect_same_frame(once, every, "shaded once against shaded every time");
}

// Packed pixels take their own paths (whole rows, the depth test eight at a
// time, colours clamped a batch at a time); with an observer every pixel
// takes the quad path instead. Both must give the same frame, whatever the
// material's depth and colour state.
TEST(RenderGlsl, PackedPixelsGiveTheQuadPathFrame) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  ASSERT_TRUE(lit.ok());
  SilentObserver observer;
  for (int variant = 0; variant < 4; ++variant) {
    Scene scene = lecture_scene(11, kLitVertex, kLitFragment);
    Material& material = *scene.materials.at(0);
    if (variant == 1) material.depth_write = false;
    if (variant == 2) material.side = Side::Double;
    if (variant == 3) material.color_write = false;
    const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&lit.vertex, &lit.fragment});
    RenderOptions options;
    options.width = 143;
    options.height = 121;
    options.threads = 2;
    const RenderResult packed = render(scene, scene.cameras.at(0), programs, options);
    ASSERT_GT(covered_count(packed.frame), 143 * 121 / 20) << "variant " << variant;
    options.observers = [&](size_t, Stage, size_t) -> RenderObserver* { return &observer; };
    options.threads = 1;  // one observer for every band
    const RenderResult quads = render(scene, scene.cameras.at(0), programs, options);
    EXPECT_EQ(packed.frame.color, quads.frame.color) << "variant " << variant;
    EXPECT_EQ(packed.frame.depth, quads.frame.depth) << "variant " << variant;
    EXPECT_EQ(packed.frame.covered, quads.frame.covered) << "variant " << variant;
    EXPECT_EQ(packed.statistics.fragments_shaded, quads.statistics.fragments_shaded) << "variant " << variant;
    EXPECT_EQ(packed.statistics.fragments_depth_failed, quads.statistics.fragments_depth_failed)
        << "variant " << variant;
  }
}

// Bytes and calls of operator new while `counting` is set, on any thread.
std::atomic<bool> counting{false};
std::atomic<uint64_t> counted_bytes{0}, counted_allocations{0};

TEST(Renderer, AFrameAfterTheFirstAllocatesNoBuffers) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  ASSERT_TRUE(lit.ok());
  const Scene scene = lecture_scene(0, kLitVertex, kLitFragment);
  const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&lit.vertex, &lit.fragment});
  RenderOptions options;
  options.threads = 2;
  const auto allocations_of = [&](Renderer& renderer, uint64_t& calls) {
    counted_bytes = 0;
    counted_allocations = 0;
    counting = true;
    renderer.draw(scene, scene.cameras.at(0), programs);
    counting = false;
    calls = counted_allocations;
    return counted_bytes.load();
  };
  uint64_t first_calls = 0, later_calls = 0;
  Renderer renderer(options);
  const uint64_t first = allocations_of(renderer, first_calls);
  allocations_of(renderer, later_calls);
  const uint64_t later = allocations_of(renderer, later_calls);
  // The first frame sizes vertex, setup and shading buffers (the
  // framebuffer itself is sized when the Renderer is made).
  EXPECT_GT(first, 500u * 1000u) << first_calls << " allocations";
  // What is left is per-draw bookkeeping: uniform values, options, a few dozen small blocks.
  EXPECT_LT(later, 4096u) << later_calls << " allocations";
  EXPECT_GT(covered_count(renderer.draw(scene, scene.cameras.at(0), programs).frame), 10000);
}

// Each worker index runs once per run, on distinct threads, and a task's
// exception reaches the caller without breaking the pool.
TEST(WorkerPool, RunsEachWorkerOnceAndPassesOnExceptions) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.size(), 3u);
  for (int round = 0; round < 200; ++round) {
    std::atomic<int> runs[3] = {0, 0, 0};
    std::thread::id ids[3];
    auto task = [&](size_t worker) {
      ++runs[worker];
      ids[worker] = std::this_thread::get_id();
    };
    const size_t count = 1 + static_cast<size_t>(round % 3);
    pool.run(count, task);
    for (size_t w = 0; w < 3; ++w) EXPECT_EQ(runs[w].load(), w < count ? 1 : 0) << "round " << round;
    EXPECT_EQ(ids[0], std::this_thread::get_id());
    if (count == 3) {
      EXPECT_NE(ids[1], ids[0]);
      EXPECT_NE(ids[2], ids[1]);
    }
  }
  auto failing = [](size_t worker) {
    if (worker == 2) throw std::runtime_error("worker 2 failed");
  };
  EXPECT_THROW(pool.run(3, failing), std::runtime_error);
  std::atomic<int> after{0};
  auto counting_task = [&](size_t) { ++after; };
  pool.run(3, counting_task);
  EXPECT_EQ(after.load(), 3);
  EXPECT_THROW(pool.run(4, counting_task), std::logic_error);
}

// --- geometry without 'position', as conformance suites write their quads ----

// A scene file of tests/data/scenes drawn by glint and by llvmpipe (through
// EGL, which a build without OSMesa has too), the same meshes on both sides.
struct BothFrames {
  Framebuffer glint, llvmpipe;
  std::vector<std::string> warnings;  // glint's
};

BothFrames draw_both(const std::string& name, int side) {
  SceneOptions options;
  options.input = std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/" + name;
  options.size = std::to_string(side) + "x" + std::to_string(side);
  LoadedScene loaded = load_scene_input(options);
  for (const Diagnostic& diagnostic : loaded.diagnostics) ADD_FAILURE() << format_diagnostic(diagnostic);
  BothFrames frames;
  RenderResult ours = render(loaded.scene, *loaded.camera, loaded.programs, loaded.render_options(options));
  EXPECT_FALSE(ours.error.failed()) << ours.error.message;
  frames.glint = std::move(ours.frame);
  frames.warnings = std::move(ours.warnings);
  std::vector<std::string> reference_warnings;
  frames.llvmpipe = draw_with_driver(loaded, "egl", side, side, reference_warnings).frame;
  return frames;
}

// Every pixel covered alike and coloured within 1/255.
void expect_same_frame(const BothFrames& frames) {
  ASSERT_EQ(frames.glint.covered.size(), frames.llvmpipe.covered.size());
  EXPECT_EQ(frames.glint.covered, frames.llvmpipe.covered);
  const std::vector<uint8_t> ours = frames.glint.rgba8(), theirs = frames.llvmpipe.rgba8();
  int differing = 0;
  for (size_t i = 0; i < ours.size(); ++i) differing += std::abs(ours[i] - theirs[i]) > 1;
  EXPECT_EQ(differing, 0);
}

// Image pixel (x, y), row 0 the top, in 8-bit steps.
glm::ivec4 image_pixel(const Framebuffer& frame, int x, int y) {
  const std::vector<uint8_t> rgba = frame.rgba8();
  const size_t at = (static_cast<size_t>(y) * frame.width + x) * 4;
  return {rgba[at], rgba[at + 1], rgba[at + 2], rgba[at + 3]};
}

bool mentions(const std::vector<std::string>& warnings, const std::string& part) {
  return std::any_of(warnings.begin(), warnings.end(), [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

TEST(RenderWithoutPosition, IndexedQuadIsDrawnByItsIndex) {
  const BothFrames frames = draw_both("indexed_quad_without_position.json", 64);
  // a_position spans x -0.75..0.625, y -0.5..0.75 in clip space: 44 x 40 pixels of 64 x 64.
  EXPECT_EQ(covered_count(frames.glint), 44 * 40);
  expect_same_frame(frames);
  EXPECT_EQ(image_pixel(frames.glint, 0, 0), glm::ivec4(0, 0, 0, 255));
}

TEST(RenderWithoutPosition, FrustumCullingTestsTheObjectsOrigin) {
  const BothFrames frames = draw_both("quads_without_position_culled.json", 64);
  expect_same_frame(frames);
  // r92 draws the quad whose origin is in view and the one not frustum-culled, and culls the third.
  EXPECT_EQ(image_pixel(frames.glint, 16, 16), glm::ivec4(255, 128, 0, 255));
  EXPECT_EQ(image_pixel(frames.glint, 48, 16), glm::ivec4(0, 0, 0, 255));
  EXPECT_EQ(image_pixel(frames.glint, 32, 48), glm::ivec4(64, 255, 64, 255));
  EXPECT_EQ(covered_count(frames.glint), 2 * 20 * 20);
  EXPECT_TRUE(mentions(frames.warnings, "'origin behind the camera' is not drawn: three.js r92 frustum-culls it"))
      << (frames.warnings.empty() ? "" : frames.warnings[0]);
  EXPECT_FALSE(mentions(frames.warnings, "not culled'"));
}

TEST(RenderWithoutPosition, NonIndexedGeometryDrawsNothingAndSaysWhy) {
  const BothFrames frames = draw_both("non_indexed_without_position.json", 64);
  expect_same_frame(frames);
  // Only the plane, 1 x 1 at (0.6, 0.6, 0) seen from z = 3 through fov 45: window x and y 34.6 to 60.3.
  EXPECT_GT(covered_count(frames.glint), 0);
  EXPECT_EQ(image_pixel(frames.glint, 32, 32), glm::ivec4(0, 0, 0, 255)) << "the triangles would cover the centre";
  EXPECT_EQ(image_pixel(frames.glint, 45, 19), glm::ivec4(51, 153, 255, 255));
  EXPECT_TRUE(mentions(frames.warnings, "'triangles without position' has no 'position' attribute and no index"))
      << (frames.warnings.empty() ? "" : frames.warnings[0]);
}

// --- what the drawing commands say about a draw ----------------------------

// NaN and Inf written to gl_FragColor are counted as the fragments are
// shaded (the framebuffer keeps NaN as 0), and the first in reading order
// is named in image coordinates; watching does not change the frame.
TEST(RenderNonFiniteColours, CountsTheFragmentsAndNamesTheFirst) {
  const int width = 16, height = 12;
  // NaN in the five left columns of the bottom three rows (GL window
  // coordinates), +Inf in the four right columns of the top row.
  const CompiledPair compiled = compile(
      "attribute vec4 position;\nvoid main() { gl_Position = position; }\n",
      "precision highp float;\n"
      "void main() {\n"
      "  float value = 0.5;\n"
      "  if (gl_FragCoord.x < 5.0 && gl_FragCoord.y < 3.0) value = sqrt(-gl_FragCoord.x);\n"
      "  if (gl_FragCoord.x > 12.0 && gl_FragCoord.y > 11.0) value = 1.0 / (gl_FragCoord.x - gl_FragCoord.x);\n"
      "  gl_FragColor = vec4(value, 0.0, 0.0, 1.0);\n"
      "}\n",
      /*raw=*/true);
  ASSERT_TRUE(compiled.ok());
  const Scene scene = make_scene({full_screen(0.5f)});
  const std::vector<MeshPrograms> programs{{&compiled.vertex, &compiled.fragment}};
  RenderOptions options;
  options.width = width;
  options.height = height;
  const RenderResult plain = render(scene, scene.cameras[0], programs, options);
  NonFiniteColourWatch watch(programs);
  watch.watch(options);
  const RenderResult watched = render(scene, scene.cameras[0], programs, options);
  EXPECT_EQ(watched.frame.color, plain.frame.color);
  const std::optional<CheckFinding> finding = watch.finding();
  ASSERT_TRUE(finding.has_value());
  EXPECT_EQ(finding->count, 5u * 3 + 4u * 1);
  EXPECT_EQ(finding->kind, "nan-inf");
  ASSERT_TRUE(finding->invocation.known);
  // The top row's +Inf comes first in reading order: x = 12, image row 0.
  EXPECT_EQ(finding->invocation.pixel.x, 12);
  EXPECT_EQ(finding->invocation.pixel.y, 0);

  // A shader that writes only finite colours has no such finding.
  const CompiledPair finite = compile("attribute vec4 position;\nvoid main() { gl_Position = position; }\n",
                                      "precision highp float;\nvoid main() { gl_FragColor = vec4(0.5); }\n",
                                      /*raw=*/true);
  const std::vector<MeshPrograms> finite_programs{{&finite.vertex, &finite.fragment}};
  NonFiniteColourWatch quiet(finite_programs);
  RenderOptions finite_options;
  finite_options.width = width;
  finite_options.height = height;
  quiet.watch(finite_options);
  render(scene, scene.cameras[0], finite_programs, finite_options);
  EXPECT_FALSE(quiet.finding().has_value());
}

// three.js draws through the camera's own aspect: the lecture's page sets it
// from its canvas, so a lecture scene of any size has aspect width / height,
// and at a square size the very projection lecture_scene() builds; a scene
// file's camera keeps the aspect it was saved with.
TEST(RenderCameraAspect, TheLectureCameraTakesTheCanvasAspect) {
  SceneOptions wide;
  wide.size = "400x200";
  const LoadedScene loaded = load_scene_input(wide);
  EXPECT_FLOAT_EQ(loaded.camera->aspect, 2.0f);
  CameraParameters expected;
  expected.fov = 45;
  expected.aspect = 2.0;
  expected.near = 1;
  expected.far = 1000;
  EXPECT_EQ(loaded.camera->projection_exact, three_projection(expected));

  SceneOptions square;
  square.size = "317x317";
  const LoadedScene drawn = load_scene_input(square);
  const Scene lecture = lecture_scene(0, kLectureVertexShader, kLectureFragmentShader);
  EXPECT_EQ(drawn.camera->projection_exact, lecture.cameras.front().projection_exact);
  EXPECT_EQ(drawn.camera->projection, lecture.cameras.front().projection);

  SceneOptions file;
  file.input = std::string(GLINT_SOURCE_DIR) + "/samples/scenes/shapes_blinn_phong.json";
  const Scene saved = load_scene_file(file.input);
  file.size = "400x100";
  const LoadedScene from_file = load_scene_input(file);
  EXPECT_EQ(from_file.camera->aspect, saved.cameras.front().aspect);
  EXPECT_EQ(from_file.camera->projection_exact, saved.cameras.front().projection_exact);
}

}  // namespace
}  // namespace glint

void* operator new(size_t size) {
  if (glint::counting) {
    glint::counted_bytes += size;
    ++glint::counted_allocations;
  }
  void* memory = std::malloc(size == 0 ? 1 : size);
  if (memory == nullptr) throw std::bad_alloc();
  return memory;
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, size_t) noexcept { std::free(memory); }
