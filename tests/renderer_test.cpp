// Renderer: a renderer that keeps its buffers, threads and executors
// between draws gives what one-off render() calls give, with or without an
// observer, and allocates no buffers after its first frame.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frontend/frontend.h"
#include "runtime/observer.h"
#include "runtime/pipeline/clipper.h"
#include "runtime/pipeline/output_merge.h"
#include "runtime/pipeline/render.h"
#include "runtime/pipeline/vertex_stage.h"
#include "runtime/pipeline/worker_pool.h"
#include "runtime/scene.h"
#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"
#include "tests/test_support.h"
#include "tools/scene/scene_input.h"

namespace glint {
namespace {

CompiledPair compile(const std::string& vertex, const std::string& fragment, bool raw) {
  CompiledPair compiled = testing_support::compile_sources(vertex, fragment, raw);
  EXPECT_TRUE(compiled.ok()) << testing_support::diagnostics_text(compiled);
  return compiled;
}

using testing_support::covered_count;

RenderOptions sized(int width, int height) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  return options;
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
    RenderOptions options = sized(131, 119);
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

// A renderer keeps the stages of the last few program pairs of each mesh.
// A pair compiled where a freed pair was (the same addresses) is another
// program, and must get its own stages, not the freed pair's.
TEST(Renderer, AProgramAtAFreedProgramsAddressGetsItsOwnStages) {
  RenderOptions options = sized(97, 89);
  Renderer renderer(options);
  const Scene scene = lecture_scene(30, kLitVertex, kLitFragment);
  std::optional<CompiledPair> slot;
  slot.emplace(compile(kLitVertex, kLitFragment, /*raw=*/false));
  const Program* const first_fragment = &slot->fragment;
  std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&slot->vertex, &slot->fragment});
  const RenderResult lit = render(scene, scene.cameras.at(0), programs, options);
  expect_same_frame(renderer.draw(scene, scene.cameras.at(0), programs), lit, "the first pair");
  slot.reset();
  slot.emplace(compile(kLitVertex, kCoordinateFragment, /*raw=*/false));
  ASSERT_EQ(&slot->fragment, first_fragment) << "the second pair must sit where the first was";
  const RenderResult coordinates = render(scene, scene.cameras.at(0), programs, options);
  ASSERT_NE(coordinates.frame.color, lit.frame.color);
  expect_same_frame(renderer.draw(scene, scene.cameras.at(0), programs), coordinates, "the pair at the same address");
}

// A geometry built where a freed one was, even over the same attribute
// storage, is another geometry: the vertex stage must number its vertices
// afresh, not reuse the freed one's merging of equal vertices.
TEST(Renderer, AGeometryAtAFreedGeometrysAddressIsNumberedAfresh) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  RenderOptions options = sized(97, 89);
  Renderer renderer(options);
  Scene scene = lecture_scene(30, kLitVertex, kLitFragment);
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_TRUE(scene.meshes[0].geometry->index.empty()) << "the knot's vertices are merged only when not indexed";
  std::optional<Geometry> slot(*scene.meshes[0].geometry);
  // The mesh refers to the slot's geometry without owning it.
  scene.meshes[0].geometry = std::shared_ptr<const Geometry>(std::shared_ptr<void>(), &*slot);
  const std::vector<MeshPrograms> programs(1, MeshPrograms{&lit.vertex, &lit.fragment});
  expect_same_frame(renderer.draw(scene, scene.cameras.at(0), programs),
                    render(scene, scene.cameras.at(0), programs, options), "the first geometry");
  // The same storage, moved, with every vertex given a normal of its own, so
  // that vertices the first geometry shared are now different.
  Geometry next = std::move(*slot);
  std::vector<float>& normals = const_cast<std::vector<float>&>(next.find("normal")->data);
  const float* const storage = normals.data();
  for (size_t v = 0; v < normals.size() / 3; ++v) {
    normals[v * 3] = std::sin(0.37f * static_cast<float>(v));
    normals[v * 3 + 1] = std::cos(0.23f * static_cast<float>(v));
    normals[v * 3 + 2] = 0.5f;
  }
  slot.reset();
  slot.emplace(std::move(next));
  ASSERT_EQ(slot->find("normal")->data.data(), storage) << "the second geometry must sit on the first one's storage";
  const RenderResult fresh = render(scene, scene.cameras.at(0), programs, options);
  expect_same_frame(renderer.draw(scene, scene.cameras.at(0), programs), fresh, "the geometry at the same address");
}

// glint grade draws a student's pair and the accepted answers' in turn with
// one renderer: each pair's frame is its own, however they alternate.
TEST(Renderer, PairsDrawnInTurnEachGiveTheirOwnFrame) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  const CompiledPair coordinates = compile(kLitVertex, kCoordinateFragment, /*raw=*/false);
  RenderOptions options = sized(83, 77);
  Renderer renderer(options);
  const Scene near = lecture_scene(0, kLitVertex, kLitFragment), turned = lecture_scene(90, kLitVertex, kLitFragment);
  for (int draw = 0; draw < 12; ++draw) {
    const CompiledPair& pair = draw % 3 == 1 ? coordinates : lit;
    const Scene& scene = draw % 2 ? turned : near;
    const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&pair.vertex, &pair.fragment});
    expect_same_frame(renderer.draw(scene, scene.cameras.at(0), programs),
                      render(scene, scene.cameras.at(0), programs, options), "draw " + std::to_string(draw));
  }
}

// glint grade draws one pair on several scenes in turn, each with its own
// copy of the knot; the renderer keeps the last few numberings of distinct
// vertices. Every draw still shades what a fresh render shades, when the
// copies number alike and when one numbers differently, and after more
// scenes than are kept.
TEST(Renderer, ScenesDrawnInTurnEachGetTheirOwnVertexNumbering) {
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  RenderOptions options = sized(71, 64);
  Renderer renderer(options);
  std::vector<Scene> scenes;
  for (int angle = 0; angle < 400; angle += 10) scenes.push_back(lecture_scene(angle, kLitVertex, kLitFragment));
  // Two copies whose normals are nudged by vertex number: most vertices the knot shared now differ.
  for (size_t split : {1u, 4u}) {
    Geometry copy = *scenes[split].meshes[0].geometry;
    std::vector<float>& normals = const_cast<std::vector<float>&>(copy.find("normal")->data);
    for (size_t v = 0; v < normals.size() / 3; ++v) normals[v * 3] += 1e-3f * static_cast<float>(v % 7 + 1);
    scenes[split].meshes[0].geometry = std::make_shared<const Geometry>(std::move(copy));
  }
  const std::vector<MeshPrograms> programs(1, MeshPrograms{&lit.vertex, &lit.fragment});
  std::vector<uint64_t> shaded_first(scenes.size(), 0);
  // Kept ones found again (0, 1, 0 …); forty scenes, more than are kept,
  // so 0 and 1 are evicted and numbered again.
  std::vector<size_t> order = {0, 1, 0, 1};
  for (size_t which = 2; which < scenes.size(); ++which) order.push_back(which);
  order.insert(order.end(), {0, 1, 2, 39, 38, 0, 4, 4});
  for (size_t draw = 0; draw < order.size(); ++draw) {
    const size_t which = order[draw];
    const Scene& scene = scenes[which];
    const RenderResult fresh = render(scene, scene.cameras.at(0), programs, options);
    const RenderResult& kept = renderer.draw(scene, scene.cameras.at(0), programs);
    const std::string what = "draw " + std::to_string(draw) + " of scene " + std::to_string(which);
    expect_same_frame(kept, fresh, what);
    EXPECT_EQ(kept.statistics.vertices_shaded, fresh.statistics.vertices_shaded) << what;
    shaded_first[which] = kept.statistics.vertices_shaded;
  }
  EXPECT_GT(shaded_first[1], 2 * shaded_first[0]) << "the split copy shades more vertices than the merged knot";
  EXPECT_EQ(shaded_first[0], shaded_first[2]);
}

// The renderer's pairs share numberings, which must follow what each binds:
// a pair reading position and uv numbers the split knot as the merged one,
// a pair reading its normals does not, and both meet a fresh render in turn
// on the same geometry.
TEST(Renderer, PairsSharingNumberingsEachNumberByTheirOwnAttributes) {
  // As many bound components as the lit pair's (3 + 3), from other attributes (3 + 2 + a missing 1).
  const char* const position_only = "attribute float extra;\n"
                                    "varying vec3 point_position;\n"
                                    "void main() {\n"
                                    "  point_position = (modelViewMatrix * vec4(position, 1.0)).xyz;\n"
                                    "  gl_Position = projectionMatrix * vec4(point_position, 1.0 + 0.0 * (uv.x + uv.y + extra));\n"
                                    "}\n";
  const char* const position_fragment = "varying vec3 point_position;\n"
                                         "void main() { gl_FragColor = vec4(fract(point_position), 1.0); }\n";
  const CompiledPair lit = compile(kLitVertex, kLitFragment, /*raw=*/false);
  const CompiledPair plain = compile(position_only, position_fragment, /*raw=*/false);
  ASSERT_TRUE(lit.ok() && plain.ok());
  Scene scene = lecture_scene(30, kLitVertex, kLitFragment);
  Geometry copy = *scene.meshes[0].geometry;
  std::vector<float>& normals = const_cast<std::vector<float>&>(copy.find("normal")->data);
  for (size_t v = 0; v < normals.size() / 3; ++v) normals[v * 3] += 1e-3f * static_cast<float>(v % 7 + 1);
  scene.meshes[0].geometry = std::make_shared<const Geometry>(std::move(copy));
  RenderOptions options = sized(64, 60);
  Renderer renderer(options);
  uint64_t shaded[2] = {0, 0};
  for (int draw = 0; draw < 6; ++draw) {
    const CompiledPair& pair = draw % 2 == 0 ? lit : plain;
    const std::vector<MeshPrograms> programs(1, MeshPrograms{&pair.vertex, &pair.fragment});
    const RenderResult fresh = render(scene, scene.cameras.at(0), programs, options);
    const RenderResult& kept = renderer.draw(scene, scene.cameras.at(0), programs);
    const std::string what = "draw " + std::to_string(draw);
    expect_same_frame(kept, fresh, what);
    EXPECT_EQ(kept.statistics.vertices_shaded, fresh.statistics.vertices_shaded) << what;
    shaded[draw % 2] = kept.statistics.vertices_shaded;
  }
  EXPECT_GT(shaded[0], 2 * shaded[1]) << "the normals split vertices only for the pair that reads them";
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
  RenderOptions options = sized(97, 89);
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
    RenderOptions options = sized(143, 121);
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
  // Machine code is compiled once, in the first frame here (by default, in
  // whichever frame ends the warm-up), and never again.
  options.execution.machine_code = native::CompilePolicy::Now;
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

// A frame that keeps only its 8-bit image (glint render, glint bench) must
// hold the bytes rgba8() makes of the float frame, pixel for pixel, with the
// same depth, coverage and counts: lit triangles, a transparent mesh that
// blends, points and lines, several meshes, frame after frame and on more
// than one thread.
// The vertex stage ends each batch with the viewport transform, as
// llvmpipe's vertex shader code does; triangle setup takes a triangle inside
// the view volume straight from it. Each slot must hold its own position's
// clip code and fused window position, for whichever worker shaded it and
// for the viewport of this run, not an earlier one.
TEST(VertexStage, ProjectsEachShadedVertexAsTheViewportTransformsIt) {
  const char* const vertex_source =
      "attribute vec3 position;\n"
      "varying vec3 place;\n"
      "void main() {\n"
      "  place = position * 0.5;\n"
      "  gl_Position = vec4(position.xy * 0.9, position.z * 2.0, 1.0 + 0.4 * position.z);\n"
      "}\n";
  const CompiledPair pair = compile(vertex_source, "void main() { gl_FragColor = vec4(1.0); }\n", /*raw=*/true);
  ASSERT_TRUE(pair.ok());
  const Scene scene = lecture_scene(0, vertex_source, "");
  const Geometry& knot = *scene.meshes.at(0).geometry;
  const VaryingLayout layout = vertex_output_layout(pair.vertex);
  ASSERT_EQ(layout.components, 3u);

  WorkerPool pool(2);
  VertexStage stage(pair.vertex, &pool);
  for (const Viewport viewport : {Viewport{97, 89}, Viewport{640, 31}}) {
    stage.project_to(viewport);
    ShadedVertices shaded;
    std::vector<std::string> warnings;
    ASSERT_FALSE(stage.run(knot, {}, layout, ExecutionOptions{}, shaded, warnings).failed());
    ASSERT_GT(shaded.positions.size(), size_t{64}) << "more than one batch, so both workers shade";
    ASSERT_EQ(shaded.clip_codes.size(), shaded.positions.size());
    ASSERT_EQ(shaded.windows.size(), shaded.positions.size());
    size_t inside = 0, outside = 0, wrong = 0;
    std::string first_wrong;
    for (uint32_t slot = 0; slot < shaded.positions.size(); ++slot) {
      const glm::vec4& position = shaded.positions[slot];
      const WindowVertex expected = viewport.to_window(position, /*fused=*/true);
      const WindowVertex& got = shaded.windows[slot];
      // The four floats bit for bit, then where the varyings are.
      const bool same = shaded.clip_codes[slot] == clip_outcode(position) &&
                        std::memcmp(&got, &expected, offsetof(WindowVertex, varyings)) == 0 &&
                        got.varyings == shaded.varyings_of(slot);
      if (!same && wrong++ == 0) {
        first_wrong = "slot " + std::to_string(slot) + ": code " + std::to_string(shaded.clip_codes[slot]) +
                      " window (" + std::to_string(got.x) + ", " + std::to_string(got.y) + ", " +
                      std::to_string(got.z) + ", " + std::to_string(got.inverse_w) + "); expected code " +
                      std::to_string(clip_outcode(position)) + " window (" + std::to_string(expected.x) + ", " +
                      std::to_string(expected.y) + ", " + std::to_string(expected.z) + ", " +
                      std::to_string(expected.inverse_w) + ")";
      }
      (shaded.clip_codes[slot] == 0 ? inside : outside) += 1;
    }
    EXPECT_EQ(wrong, 0u) << viewport.width << "x" << viewport.height << ", first " << first_wrong;
    EXPECT_GT(inside, 0u);
    EXPECT_GT(outside, 0u) << "some of the knot must lie outside the view volume";
  }

  // A stage that does not project leaves both empty.
  VertexStage unprojected(pair.vertex, &pool);
  ShadedVertices shaded;
  std::vector<std::string> warnings;
  ASSERT_FALSE(unprojected.run(knot, {}, layout, ExecutionOptions{}, shaded, warnings).failed());
  EXPECT_FALSE(shaded.positions.empty());
  EXPECT_TRUE(shaded.clip_codes.empty());
  EXPECT_TRUE(shaded.windows.empty());
}

// A numbering keeps what each binding gives each distinct vertex, so that
// the vertex stage's batches read them in slot order; each value must be
// its binding's at the slot's geometry vertex, including a binding that
// reads a constant and a component the data lacks.
TEST(VertexNumberings, KeepEachDistinctVertexsAttributeValuesInSlotOrder) {
  const Scene scene = lecture_scene(0, kLitVertex, kLitFragment);
  const Geometry& knot = *scene.meshes.at(0).geometry;
  const VertexAttribute* position = knot.find("position");
  const VertexAttribute* normal = knot.find("normal");
  ASSERT_TRUE(position != nullptr && normal != nullptr);
  std::vector<AttributeBinding> bindings(4);
  bindings[0] = AttributeBinding{0, position, 2, 0.0f};
  bindings[1] = AttributeBinding{1, normal, 0, 0.0f};
  bindings[2] = AttributeBinding{2, nullptr, 3, 1.0f};  // the default w
  bindings[3] = AttributeBinding{3, position, 0, 0.0f};
  VertexNumberings numberings;
  const VertexNumberings::Numbering& numbering = numberings.of(knot, bindings);
  ASSERT_GT(numbering.vertices.size(), size_t{100});
  ASSERT_LT(numbering.vertices.size(), size_t{knot.vertex_count});
  ASSERT_EQ(numbering.attribute_values.size(), bindings.size() * numbering.vertices.size());
  size_t wrong = 0;
  for (size_t b = 0; b < bindings.size(); ++b) {
    for (size_t slot = 0; slot < numbering.vertices.size(); ++slot) {
      const uint32_t vertex = numbering.vertices[slot];
      const AttributeBinding& binding = bindings[b];
      const float expected = binding.source == nullptr
                                 ? binding.constant
                                 : binding.source->data[size_t{vertex} * binding.source->item_size + binding.component];
      const float got = numbering.values_of(b, slot)[0];
      if (std::memcmp(&got, &expected, sizeof got) != 0 && wrong++ == 0) {
        ADD_FAILURE() << "binding " << b << ", slot " << slot << " (vertex " << vertex << "): " << got
                      << ", the geometry gives " << expected;
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(Renderer, AnEightBitFrameHoldsTheFloatFramesBytes) {
  const std::string source = GLINT_SOURCE_DIR;
  const std::vector<std::string> inputs = {
      source + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag",
      source + "/samples/scenes/shapes_blinn_phong.json",
      source + "/tests/data/scenes/points_material.json",
      source + "/tests/data/scenes/lines_perspective.json"};
  const auto expect_same_image = [](const RenderResult& bytes, const RenderResult& floats, const std::string& what) {
    ASSERT_FALSE(bytes.frame.keeps_float_color()) << what;
    EXPECT_TRUE(bytes.frame.color.empty()) << what;
    EXPECT_EQ(bytes.frame.color8.size(), floats.frame.color.size()) << what;
    EXPECT_TRUE(bytes.frame.rgba8() == floats.frame.rgba8()) << what;
    EXPECT_EQ(bytes.frame.depth, floats.frame.depth) << what;
    EXPECT_EQ(bytes.frame.covered, floats.frame.covered) << what;
    EXPECT_EQ(bytes.statistics.fragments_shaded, floats.statistics.fragments_shaded) << what;
    EXPECT_EQ(bytes.statistics.fragments_non_finite_colour, floats.statistics.fragments_non_finite_colour) << what;
  };
  // The knot blended over itself and the background: each pixel is blended
  // once per fragment that passes the depth test, against the stored bytes.
  const char* const translucent =
      "varying vec3 normal_vector;\n"
      "varying vec3 point_position;\n"
      "void main() { gl_FragColor = vec4(abs(normalize(normal_vector)), 0.37 + 0.5 * fract(point_position.x)); }\n";
  const CompiledPair glass = compile(kLitVertex, translucent, /*raw=*/false);
  ASSERT_TRUE(glass.ok());
  for (bool depth_write : {true, false}) {
    Scene scene = lecture_scene(11, kLitVertex, translucent);
    scene.background = glm::vec3(0.2f, 0.45f, 0.7f);
    for (Mesh& mesh : scene.meshes) {
      auto material = std::make_shared<Material>(*mesh.material);
      material->transparent = true;
      material->depth_write = depth_write;
      mesh.material = material;
    }
    const std::vector<MeshPrograms> programs(scene.meshes.size(), MeshPrograms{&glass.vertex, &glass.fragment});
    RenderOptions options = sized(157, 121);
    options.threads = 2;
    const RenderResult floats = render(scene, scene.cameras.at(0), programs, options);
    options.float_color = false;
    expect_same_image(render(scene, scene.cameras.at(0), programs, options), floats,
                      std::string("blended, depth write ") + (depth_write ? "on" : "off"));
    EXPECT_GT(covered_count(floats.frame), 1000);
  }
  for (const std::string& input : inputs) {
    SceneOptions scene_options;
    scene_options.input = input;
    scene_options.size = "173x131";
    scene_options.quiet = true;
    const LoadedScene loaded = load_scene_input(scene_options);
    ASSERT_TRUE(loaded.ok()) << input;
    for (int threads : {1, 2}) {
      RenderOptions options = loaded.render_options(scene_options);
      options.threads = threads;
      const RenderResult floats = render(loaded.scene, *loaded.camera, loaded.programs, options);
      ASSERT_TRUE(floats.frame.keeps_float_color());
      ASSERT_GT(covered_count(floats.frame), 100) << input;
      options.float_color = false;
      Renderer renderer(options);
      for (int frame = 0; frame < 2; ++frame) {
        expect_same_image(renderer.draw(loaded.scene, *loaded.camera, loaded.programs), floats,
                          input + ", " + std::to_string(threads) + " threads, frame " + std::to_string(frame));
      }
    }
  }
}

// A one-off frame's buffers are asked to be huge pages before their first
// touch: each 4 KiB page's first touch is a fault, ~1300 for a 500×500 frame.
TEST(Renderer, FramebufferIsAdvisedHugePages) {
  RenderOptions options = sized(500, 500);
  Renderer renderer(options);
  const Scene scene = lecture_scene(0, kLitVertex, kLitFragment);
  const Framebuffer& frame = renderer.draw(scene, scene.cameras.at(0), {}).frame;
  ASSERT_EQ(frame.color.size(), 500u * 500u * 4u);
  // /proc/self/smaps: each mapping's range line, then its fields; VmFlags
  // holds "hg" for memory advised MADV_HUGEPAGE.
  const auto advised = [](const void* address) {
    std::FILE* smaps = std::fopen("/proc/self/smaps", "r");
    if (smaps == nullptr) return std::string("no /proc/self/smaps");
    const uintptr_t at = reinterpret_cast<uintptr_t>(address);
    char line[512];
    bool inside = false;
    std::string flags = "no mapping holds it";
    while (std::fgets(line, sizeof line, smaps) != nullptr) {
      unsigned long first = 0, end = 0;
      if (std::sscanf(line, "%lx-%lx ", &first, &end) == 2 && std::strchr(line, ':') != nullptr &&
          std::strncmp(line, "VmFlags", 7) != 0) {
        inside = first <= at && at < end;
      } else if (inside && std::strncmp(line, "VmFlags:", 8) == 0) {
        flags = line;
      }
    }
    std::fclose(smaps);
    return flags;
  };
  // A frame that keeps only its 8-bit image (glint render's) is advised too.
  options.float_color = false;
  Renderer bytes_renderer(options);
  const Framebuffer& bytes = bytes_renderer.draw(scene, scene.cameras.at(0), {}).frame;
  ASSERT_EQ(bytes.color8.size(), 500u * 500u * 4u);
  for (const void* buffer : {static_cast<const void*>(frame.color.data()), static_cast<const void*>(frame.depth.data()),
                             static_cast<const void*>(bytes.color8.data())}) {
    const std::string flags = advised(buffer);
    EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  }
}

// Building the lecture's knot (r92's fromBufferGeometry and mergeVertices)
// allocates per buffer, not per face or per vertex: a finely tessellated
// knot has a hundred thousand faces.
TEST(SceneLoad, MergingAKnotAllocatesPerBufferNotPerFace) {
  const GeneratedBuffers buffers = torus_knot_buffers({1, 0.3, 400, 80, absent(), absent()}, "test knot");
  counted_allocations = 0;
  counting = true;
  LegacyGeometry legacy = legacy_from_buffers(buffers);
  const size_t removed = merge_vertices(legacy);
  const Geometry drawn = legacy_triangle_geometry(legacy);
  counting = false;
  EXPECT_EQ(legacy.faces.size(), 400u * 80u * 2u);
  EXPECT_EQ(removed, 401u * 81u - 400u * 80u) << "the seams merge";
  EXPECT_EQ(drawn.vertex_count, 400u * 80u * 2u * 3u);
  EXPECT_LT(counted_allocations.load(), 64u);
}

// The batch clamp gives clamp_unit's bits for every lane (NaN and negatives
// +0, -0 kept, above 1 one) and counts the lanes with NaN or ±Inf in any
// channel, none past `count`.
TEST(OutputMerge, ClampColorsIsClampUnitOfEveryLane) {
  const float infinity = std::numeric_limits<float>::infinity();
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN(),
                            infinity, -infinity, 0.0f, -0.0f, 1.0f, std::nextafter(1.0f, 2.0f),
                            std::nextafter(1.0f, 0.0f), std::numeric_limits<float>::denorm_min(), -1e-30f, 0.5f,
                            3.0e38f, -2.0f, 0.25f, 0.75f};
  constexpr int kSpecials = sizeof specials / sizeof specials[0];
  std::vector<Scalar> channels[4];
  for (int c = 0; c < 4; ++c) {
    channels[c].resize(kBatchLanes);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      // Channel c of lane l: a special value, or plain colour for most lanes of channels 1..3.
      const int pick = (lane * (c + 3) + c) % kSpecials;
      channels[c][lane].f = c == 0 || lane % 5 == 0 ? specials[pick] : 0.125f * static_cast<float>(c);
    }
  }
  const Scalar* const lanes[4] = {channels[0].data(), channels[1].data(), channels[2].data(), channels[3].data()};
  for (int count : {1, 3, 4, 5, 17, 63, 64}) {
    alignas(64) float clamped[4][kBatchLanes];
    const uint64_t non_finite = OutputMerge::clamp_colors(count, lanes, clamped);
    uint64_t expected_non_finite = 0;
    for (int lane = 0; lane < count; ++lane) {
      bool finite = true;
      for (int c = 0; c < 4; ++c) {
        const float expected = OutputMerge::clamp_unit(lanes[c][lane].f);
        uint32_t expected_bits, actual_bits;
        std::memcpy(&expected_bits, &expected, 4);
        std::memcpy(&actual_bits, &clamped[c][lane], 4);
        EXPECT_EQ(actual_bits, expected_bits) << "count " << count << ", lane " << lane << ", channel " << c;
        finite = finite && std::isfinite(lanes[c][lane].f);
      }
      expected_non_finite += finite ? 0 : 1;
    }
    EXPECT_EQ(non_finite, expected_non_finite) << "count " << count;
    EXPECT_GT(expected_non_finite, 0u);
  }
}

// write_colors stores a batch into an 8-bit frame in one pass, eight
// pixels at once where they lie side by side in a row. Its bytes, coverage
// and count of non-finite colours must be those of the float frame's path
// (clamp_colors, then rgba8() of the stored floats), for runs within a row,
// runs that wrap to the next row, a pixel written twice (the later stays)
// and scattered pixels, and for every length of the last group.
TEST(OutputMerge, WriteColorsGivesAnEightBitFrameTheFloatFramesBytes) {
  constexpr int kWidth = 37, kHeight = 9;
  const float specials[] = {0.0f, -0.0f, 1.0f, 0.5f, 0.499f, 1.0f / 255.0f, 0.5f / 255.0f, 1.5f / 255.0f,
                            std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::denorm_min(),
                            std::nextafter(1.0f, 0.0f), -2.0f, 3.0e38f, 0.25f, 0.75f};
  constexpr int kSpecials = sizeof specials / sizeof specials[0];
  std::mt19937 random(20261218);
  std::uniform_real_distribution<float> unit(-0.1f, 1.1f);
  std::vector<Scalar> channels[4];
  for (int c = 0; c < 4; ++c) {
    channels[c].resize(kBatchLanes);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      channels[c][lane].f = lane % 3 == 0 ? specials[(lane * (c + 5) + c) % kSpecials] : unit(random);
    }
  }
  const Scalar* const lanes[4] = {channels[0].data(), channels[1].data(), channels[2].data(), channels[3].data()};
  std::uniform_int_distribution<int> column(0, kWidth - 1), row(0, kHeight - 1);
  for (int pattern = 0; pattern < 4; ++pattern) {
    int32_t xs[kBatchLanes], ys[kBatchLanes];
    for (int i = 0; i < kBatchLanes; ++i) {
      const int along = pattern == 1 ? 30 + i : 3 + i;  // pattern 1 wraps to the next row mid-group
      xs[i] = pattern == 3 ? column(random) : along % kWidth;
      ys[i] = pattern == 3 ? row(random) : 1 + along / kWidth;
    }
    if (pattern == 2) xs[13] = xs[12], xs[40] = xs[41];  // the same pixel twice in a group
    for (int count : {1, 7, 8, 9, 16, 17, 31, 63, 64}) {
      Framebuffer floats, bytes;
      for (Framebuffer* frame : {&floats, &bytes}) {
        frame->width = kWidth;
        frame->height = kHeight;
        frame->depth.assign(kWidth * kHeight, 1.0f);
        frame->covered.assign(kWidth * kHeight, 0);
      }
      bytes.color8.assign(kWidth * kHeight * 4, 7);
      floats.color.assign(kWidth * kHeight * 4, 7.0f / 255.0f);
      OutputMerge float_merge(floats, MergeState{}), byte_merge(bytes, MergeState{});
      const uint64_t float_non_finite = float_merge.write_colors(count, lanes, xs, ys);
      const uint64_t byte_non_finite = byte_merge.write_colors(count, lanes, xs, ys);
      EXPECT_EQ(byte_non_finite, float_non_finite) << "pattern " << pattern << ", count " << count;
      EXPECT_EQ(bytes.covered, floats.covered) << "pattern " << pattern << ", count " << count;
      const std::vector<uint8_t> expected = floats.rgba8();
      size_t wrong = 0, first_wrong = 0;
      for (size_t at = 0; at < expected.size(); ++at) {
        if (bytes.color8[at] != expected[at] && wrong++ == 0) first_wrong = at;
      }
      EXPECT_EQ(wrong, 0u) << "pattern " << pattern << ", count " << count << ": pixel " << first_wrong / 4
                           << " channel " << first_wrong % 4 << " holds " << int{bytes.color8[first_wrong]}
                           << ", the float frame " << int{expected[first_wrong]};
      if (count == 64) {
        EXPECT_GT(float_non_finite, 0u);
      }
    }
  }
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
