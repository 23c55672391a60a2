// render(): whole draws with hand-built Programs (and, where the frontend is
// present, compiled GLSL): coverage, clipping, culling, depth, discard,
// derivatives, statistics and refused sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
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
#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"
#include "tools/check/draw_findings.h"
#include "tools/scene/scene_input.h"
#include "tests/program_builder.h"
#include "tests/test_support.h"

namespace glint {
namespace {

using testing_support::ProgramBuilder;

// gl_Position = position (clip space, vec4); vColor = color.
Program pass_through_vertex() {
  ProgramBuilder builder(Stage::Vertex);
  const uint32_t position = builder.attribute("position", 4);
  const uint32_t color = builder.attribute("color", 4);
  const uint32_t out = builder.position();
  const uint32_t v_color = builder.varying("vColor", 4);
  for (uint32_t c = 0; c < 4; ++c) builder.emit(Op::Move, out + c, position + c);
  for (uint32_t c = 0; c < 4; ++c) builder.emit(Op::Move, v_color + c, color + c);
  return builder.program;
}

// gl_FragColor = vColor.
Program color_fragment() {
  ProgramBuilder builder(Stage::Fragment);
  const uint32_t v_color = builder.varying("vColor", 4);
  const uint32_t out = builder.frag_color();
  for (uint32_t c = 0; c < 4; ++c) builder.emit(Op::Move, out + c, v_color + c);
  return builder.program;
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
using testing_support::covered_count;

TEST(Render, FragCoordOfAFullScreenQuad) {
  const int width = 37, height = 23;
  ProgramBuilder builder(Stage::Fragment);
  const uint32_t coord = builder.frag_coord();
  const uint32_t out = builder.frag_color();
  const uint32_t inverse_width = builder.float_constant(1.0f / width), inverse_height = builder.float_constant(1.0f / height);
  const uint32_t zero = builder.float_constant(0.0f), one = builder.float_constant(1.0f);
  builder.emit(Op::FloatMultiply, out, coord, inverse_width);
  builder.emit(Op::FloatMultiply, out + 1, coord + 1, inverse_height);
  builder.emit(Op::Move, out + 2, zero);
  builder.emit(Op::Move, out + 3, one);
  const Program fragment = builder.program;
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
  const uint32_t one = builder.float_constant(1.0f);
  builder.emit(Op::BoolToFloat, out, facing);
  builder.emit(Op::Move, out + 1, one);
  builder.emit(Op::Move, out + 2, one);
  builder.emit(Op::Move, out + 3, one);
  return builder.program;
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
  const uint32_t half = builder.float_constant(width / 2.0f), one = builder.float_constant(1.0f);
  const uint32_t left = builder.bool_reg();
  builder.emit(Op::FloatLess, left, coord, half);
  builder.if_begin(left);
  builder.emit(Op::Discard);
  builder.end_if();
  for (uint32_t c = 0; c < 4; ++c) builder.emit(Op::Move, out + c, one);
  const Program fragment = builder.program;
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
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.emit(Op::Move, out_position + c, position + c);
  vertex_builder.emit(Op::Move, u, color);
  const Program vertex = vertex_builder.program;

  ProgramBuilder builder(Stage::Fragment);
  const uint32_t u_in = builder.varying("u", 1);
  const uint32_t out = builder.frag_color();
  const uint32_t x_scale = builder.float_constant(0.5f * width / 0.6f), y_scale = builder.float_constant(0.5f * height / 0.4f);
  const uint32_t dx = builder.float_reg(), dy = builder.float_reg(), one = builder.float_constant(1.0f);
  builder.emit(Op::DerivativeX, dx, u_in);
  builder.emit(Op::DerivativeY, dy, u_in);
  builder.emit(Op::FloatMultiply, out, dx, x_scale);
  builder.emit(Op::FloatMultiply, out + 1, dy, y_scale);
  builder.emit(Op::Move, out + 2, one);
  builder.emit(Op::Move, out + 3, one);
  const Program fragment = builder.program;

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
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.emit(Op::Move, out_position + c, position + c);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.emit(Op::Move, a + c, position + c);
  for (uint32_t c = 0; c < 2; ++c) vertex_builder.emit(Op::Move, b + c, position + c);
  const Program vertex = vertex_builder.program;

  ProgramBuilder builder(Stage::Fragment);
  const uint32_t a_in = builder.varying("a", 4);
  builder.varying("b", 2, /*read=*/false);
  const uint32_t out = builder.frag_color();
  for (uint32_t c = 0; c < 4; ++c) builder.emit(Op::Move, out + c, a_in + c);
  const Program fragment = builder.program;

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
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.emit(Op::Move, out_position + c, position + c);
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.emit(Op::Move, v_color + c, normal + c);
  const Program vertex = vertex_builder.program;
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
  for (uint32_t c = 0; c < 4; ++c) vertex_builder.emit(Op::Move, out_position + c, position + c);
  vertex_builder.loop_begin();
  vertex_builder.emit(Op::Move, out_position, position);
  vertex_builder.loop_end();
  const Program vertex = vertex_builder.program;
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
  CompiledPair compiled = testing_support::compile_sources(vertex, fragment, raw);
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

// Points and lines are set up in chunks and rasterized stripe by stripe on
// every thread, as triangles are: any thread count, and a second frame of
// the same renderer, must give the one-thread frame bit for bit.
TEST(RenderThreads, PointsAndLinesGiveTheSingleThreadFrame) {
  for (const char* name : {"points_sizes", "points_material", "lines_angles", "lines_perspective"}) {
    SceneOptions scene_options;
    scene_options.input = std::string(GLINT_SOURCE_DIR) + "/tests/data/scenes/" + name + ".json";
    scene_options.size = "317x211";  // odd, so the last stripe ends on a half quad
    scene_options.quiet = true;
    const LoadedScene loaded = load_scene_input(scene_options);
    ASSERT_TRUE(loaded.ok()) << name;
    const RenderOptions single = loaded.render_options(scene_options);
    const RenderResult one = render(loaded.scene, *loaded.camera, loaded.programs, single);
    ASSERT_FALSE(one.error.failed()) << name << ": " << one.error.message;
    ASSERT_GT(covered_count(one.frame), 200) << name;
    for (int threads : {2, 3, 8}) {
      RenderOptions threaded = single;
      threaded.threads = threads;
      Renderer renderer(threaded);
      for (int frame = 0; frame < 2; ++frame) {
        const RenderResult& many = renderer.draw(loaded.scene, *loaded.camera, loaded.programs);
        ASSERT_FALSE(many.error.failed()) << name << ": " << many.error.message;
        EXPECT_EQ(many.frame.color, one.frame.color) << name << ", " << threads << " threads, frame " << frame;
        EXPECT_EQ(many.frame.depth, one.frame.depth) << name << ", " << threads << " threads, frame " << frame;
        EXPECT_EQ(many.frame.covered, one.frame.covered) << name << ", " << threads << " threads, frame " << frame;
        EXPECT_EQ(many.statistics.fragments_shaded, one.statistics.fragments_shaded) << name;
        EXPECT_EQ(many.statistics.triangles_in, one.statistics.triangles_in) << name;
        EXPECT_EQ(many.statistics.triangles_clipped, one.statistics.triangles_clipped) << name;
        EXPECT_EQ(many.statistics.fragments_depth_failed, one.statistics.fragments_depth_failed) << name;
        EXPECT_EQ(many.warnings, one.warnings) << name;
      }
    }
  }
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
  // The fragment stage counts them too, on the packed path and on the quad path an observer takes,
  // so a draw with none needs no watch.
  EXPECT_EQ(plain.statistics.fragments_non_finite_colour, finding->count);
  EXPECT_EQ(watched.statistics.fragments_non_finite_colour, finding->count);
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
  const RenderResult finite_draw = render(scene, scene.cameras[0], finite_programs, finite_options);
  EXPECT_FALSE(quiet.finding().has_value());
  EXPECT_EQ(finite_draw.statistics.fragments_non_finite_colour, 0u);
}

}  // namespace
}  // namespace glint
