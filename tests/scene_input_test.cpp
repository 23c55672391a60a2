// load_scene_input: scene files and the lecture scene as glint draws them,
// against llvmpipe where a file's geometry is unusual, and the camera's
// aspect at the size asked for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "frontend/frontend.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/scene_input.h"
#include "tests/test_support.h"

namespace glint {
namespace {

using testing_support::covered_count;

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

namespace glint {
namespace {

// --light-position, --camera-position and --geometry vary the lecture scene
// as an assignment's [scenes] table does, so a grader's pixel can be opened.
TEST(LectureVariation, OptionsMoveTheLightAndCameraAndChangeTheMesh) {
  SceneOptions options;
  options.size = "64x64";
  options.light_position = "-5,3,5";
  options.camera_position = "0,0,3.5";
  options.geometry = "sphere:8,6";
  const LoadedScene loaded = load_scene_input(options);
  EXPECT_EQ(loaded.scene.lights.front().world[3], glm::vec4(-5, 3, 5, 1));
  EXPECT_EQ(glm::vec3(loaded.camera->world[3]), glm::vec3(0, 0, 3.5f));
  const nlohmann::json& uniforms = loaded.scene.materials.front()->uniforms;
  EXPECT_EQ(uniforms.at("light_position").at("value").at("x"), -5.0);
  EXPECT_EQ(uniforms.at("camera_position").at("value").at("z"), 3.5);
  EXPECT_EQ(uniforms.at("eye_position").at("value").at("z"), 3.5);
  EXPECT_EQ(loaded.scene.meshes.front().geometry->type, "SphereGeometry");
  // An 8 x 6 sphere, drawn non-indexed: 8 * (6 - 2) * 2 triangles between the poles' fans.
  EXPECT_EQ(loaded.scene.meshes.front().geometry->vertex_count, 3u * (8 * 4 * 2 + 8 * 2));

  SceneOptions plain;
  plain.size = "64x64";
  const LoadedScene lecture = load_scene_input(plain);
  EXPECT_EQ(lecture.scene.lights.front().world[3], glm::vec4(5, 5, 5, 1));
  EXPECT_FALSE(lecture.scene.materials.front()->uniforms.contains("camera_position"));
}

TEST(LectureVariation, BadSpellingsAreUsageErrors) {
  auto message = [](const std::string& light, const std::string& camera, const std::string& geometry) {
    SceneOptions options;
    options.size = "16x16";
    options.light_position = light;
    options.camera_position = camera;
    options.geometry = geometry;
    try {
      load_scene_input(options);
    } catch (const UsageError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("1,2", "", ""), "--light-position must be X,Y,Z in world units, e.g. --light-position -5,3,5 (got '1,2')");
  EXPECT_NE(message("1,2,nan", "", "").find("--light-position must be X,Y,Z"), std::string::npos);
  EXPECT_NE(message("", "0,0,1e9", "").find("--camera-position must be X,Y,Z"), std::string::npos);
  EXPECT_NE(message("", "", "cube").find("--geometry must be torus_knot[:TUBULAR,RADIAL] or sphere[:WIDTH,HEIGHT]"),
            std::string::npos);
  EXPECT_NE(message("", "", "sphere:0,6").find("--geometry must be"), std::string::npos);
  EXPECT_NE(message("", "", "sphere:8").find("--geometry must be"), std::string::npos);
  EXPECT_EQ(message("1,2,3", "0,0,4", "torus_knot:64,8"), "accepted");
}

}  // namespace
}  // namespace glint
