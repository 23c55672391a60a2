// Cross-checks glint's interpreter against llvmpipe on every sample, the
// test scenes that render, and analytic scenes aimed at the rasterizer's
// corners (gl_FrontFacing on DoubleSide, BackSide, near-plane clipping),
// through the real binary: `glint diff --json`. Fails above issue 4's
// thresholds: coverage mismatch <= 0.05% of covered pixels and >= 99.95% of
// interior pixels within 2/255.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "runtime/pipeline/render.h"
#include "tests/glint_process.h"
#include "runtime/image.h"

namespace fs = std::filesystem;

namespace {

// output holds stdout only (the JSON), errors holds stderr.
using glint::testing_support::Outcome;

fs::path temporary_folder() {
  static const fs::path folder = [] {
    fs::path path = fs::temp_directory_path() / ("glint_crosscheck_" + std::to_string(::getpid()));
    fs::create_directories(path);
    return path;
  }();
  return folder;
}

// Removes the scenes and images written here once every test ran.
class TemporaryFolderCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(temporary_folder(), ignored);
  }
};

const ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new TemporaryFolderCleanup);

Outcome run_glint(const std::string& arguments) {
  const std::string errors = (temporary_folder() / "stderr.txt").string();
  Outcome run = glint::testing_support::run_command(glint::testing_support::glint_command(arguments) + " 2>" + errors);
  std::ifstream in(errors);
  run.errors.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return run;
}

std::string source(const std::string& relative) { return std::string(GLINT_SOURCE_DIR) + "/" + relative; }

std::string write_scene(const std::string& name, const nlohmann::json& scene) {
  const fs::path path = temporary_folder() / name;
  std::ofstream(path) << scene.dump();
  return path.string();
}

const nlohmann::json kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

nlohmann::json translation(double x, double y, double z) {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1};
}

// Rotation about y by `angle` radians, then a translation (column-major).
nlohmann::json turned(double angle, double x, double y, double z) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c, 0, -s, 0, 0, 1, 0, 0, s, 0, c, 0, x, y, z, 1};
}

// Rotation about x by `angle` radians, then a translation.
nlohmann::json tilted(double angle, double x, double y, double z) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {1, 0, 0, 0, 0, c, s, 0, 0, -s, c, 0, x, y, z, 1};
}

const char* const kUvNormalVertex =
    "varying vec2 vUv;\n"
    "varying vec3 vNormal;\n"
    "void main() {\n"
    "  vUv = uv;\n"
    "  vNormal = normalize(normalMatrix * normal);\n"
    "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
    "}\n";

// One scene: a camera at (0, 0, 5) looking down -z, and the given meshes.
nlohmann::json analytic_scene(const nlohmann::json& geometries, const nlohmann::json& materials,
                              const nlohmann::json& meshes, double near = 0.5) {
  nlohmann::json children = nlohmann::json::array();
  children.push_back({{"uuid", "CAMERA"},
                      {"type", "PerspectiveCamera"},
                      {"matrix", translation(0, 0, 5)},
                      {"fov", 50},
                      {"aspect", 1},
                      {"near", near},
                      {"far", 100}});
  for (const auto& mesh : meshes) children.push_back(mesh);
  return {{"metadata", {{"version", 4.5}, {"type", "Object"}, {"generator", "glint crosscheck"}}},
          {"geometries", geometries},
          {"materials", materials},
          {"object", {{"uuid", "ROOT"}, {"type", "Scene"}, {"matrix", kIdentity}, {"children", children}}}};
}

nlohmann::json shader_material(const std::string& uuid, int side, const std::string& fragment) {
  return {{"uuid", uuid},
          {"type", "ShaderMaterial"},
          {"side", side},
          {"uniforms", nlohmann::json::object()},
          {"vertexShader", kUvNormalVertex},
          {"fragmentShader", fragment}};
}

nlohmann::json mesh(const std::string& uuid, const std::string& geometry, const std::string& material,
                    const nlohmann::json& matrix) {
  return {{"uuid", uuid}, {"type", "Mesh"}, {"name", uuid}, {"matrix", matrix}, {"geometry", geometry},
          {"material", material}};
}

// Two tilted planes, one turned away so its back faces the camera,
// coloured by gl_FrontFacing and uv.
std::string double_side_scene() {
  nlohmann::json geometries = {{{"uuid", "PLANE"},
                                {"type", "PlaneGeometry"},
                                {"width", 2.0},
                                {"height", 1.5},
                                {"widthSegments", 3},
                                {"heightSegments", 2}}};
  nlohmann::json materials = {shader_material(
      "FACING", 2,
      "varying vec2 vUv;\n"
      "void main() {\n"
      "  vec3 front = vec3(vUv, 0.25);\n"
      "  vec3 back = vec3(0.9, 0.3 + 0.5 * vUv.y, vUv.x);\n"
      "  gl_FragColor = vec4(gl_FrontFacing ? front : back, 1.0);\n"
      "}\n")};
  nlohmann::json meshes = {mesh("FRONT", "PLANE", "FACING", turned(0.6, -1.1, 0.3, 0)),
                           mesh("BACK", "PLANE", "FACING", turned(3.14159 - 0.5, 1.1, -0.3, 0))};
  return write_scene("double_side.json", analytic_scene(geometries, materials, meshes));
}

// A floor that runs from in front of the camera to behind it, so the near
// plane clips it, with a smooth but fast-varying perspective-correct pattern.
std::string near_plane_scene() {
  nlohmann::json geometries = {{{"uuid", "FLOOR"},
                                {"type", "PlaneGeometry"},
                                {"width", 8.0},
                                {"height", 30.0},
                                {"widthSegments", 2},
                                {"heightSegments", 3}}};
  nlohmann::json materials = {shader_material(
      "WAVES", 0,
      "varying vec2 vUv;\n"
      "void main() {\n"
      "  float u = 0.5 + 0.5 * sin(vUv.x * 25.0);\n"
      "  float v = 0.5 + 0.5 * sin(vUv.y * 60.0);\n"
      "  gl_FragColor = vec4(u, v, 0.5, 1.0);\n"
      "}\n")};
  // Lying flat (normal up), 0.6 below the camera, reaching 15 units either
  // side of z = 5: it passes under and behind the camera.
  nlohmann::json meshes = {mesh("FLOOR", "FLOOR", "WAVES", tilted(-3.14159265 / 2, 0, -0.6, 5))};
  return write_scene("near_plane.json", analytic_scene(geometries, materials, meshes, 0.5));
}

// A sphere seen from outside with BackSide: the far inner half is drawn.
std::string back_side_scene() {
  nlohmann::json geometries = {{{"uuid", "BALL"},
                                {"type", "SphereGeometry"},
                                {"radius", 1.6},
                                {"widthSegments", 24},
                                {"heightSegments", 12}}};
  nlohmann::json materials = {shader_material(
      "INSIDE", 1,
      "varying vec2 vUv;\n"
      "varying vec3 vNormal;\n"
      "void main() {\n"
      "  vec3 n = normalize(vNormal);\n"
      "  gl_FragColor = vec4(0.5 + 0.5 * n, gl_FrontFacing ? 1.0 : 0.0);\n"
      "}\n")};
  nlohmann::json meshes = {mesh("BALL", "BALL", "INSIDE", turned(0.4, 0.2, 0.1, 0))};
  return write_scene("back_side.json", analytic_scene(geometries, materials, meshes));
}

struct Measured {
  double coverage_mismatch = 0, interior_within = 0;
  int max_difference = 0, interior_max_difference = 0;
};

// Runs `glint diff --json` and checks it against the thresholds.
Measured cross_check(const std::string& label, const std::string& arguments) {
  Outcome run = run_glint("diff --json --frames 1 " + arguments);
  Measured measured;
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(run.output);
  } catch (const std::exception& error) {
    ADD_FAILURE() << label << ": glint diff gave no JSON (exit " << run.exit_code << "): " << run.errors;
    return measured;
  }
  measured.coverage_mismatch = report["coverage"]["mismatch_fraction"].get<double>();
  measured.interior_within = report["interior"]["within_fraction"].get<double>();
  measured.max_difference = report["shading"]["max_difference"].get<int>();
  measured.interior_max_difference = report["interior"]["max_difference"].get<int>();
  std::printf("[crosscheck] %-34s coverage mismatch %.4f%%  interior within 2/255 %.4f%%  max %d/255 (interior %d)"
              "  covered %llu\n",
              label.c_str(), measured.coverage_mismatch * 100, measured.interior_within * 100,
              measured.max_difference, measured.interior_max_difference,
              report["coverage"]["either"].get<unsigned long long>());
  EXPECT_GT(report["coverage"]["either"].get<uint64_t>(), 0u) << label << ": nothing was drawn";
  EXPECT_GT(report["interior"]["pixels"].get<uint64_t>(), 0u) << label << ": no interior pixels";
  EXPECT_LE(measured.coverage_mismatch, 0.0005) << label;
  EXPECT_GE(measured.interior_within, 0.9995) << label;
  EXPECT_EQ(run.exit_code, report["pass"].get<bool>() ? 0 : 1) << label << ": " << run.errors;
  // Every mesh drawn gave its vertex outputs, and they agree closely.
  for (const auto& mesh : report["vertices"]) {
    EXPECT_TRUE(mesh["captured"].get<bool>()) << label << " mesh " << mesh["mesh"];
    EXPECT_TRUE(mesh["only_reference"].empty()) << label << ": " << mesh["only_reference"].dump();
    for (const auto& output : mesh["outputs"]) {
      EXPECT_TRUE(output["max_absolute"].is_number() && output["max_absolute"].get<double>() < 1e-3)
          << label << ": " << output.dump();
    }
  }
  return measured;
}

const std::string kTask1 = "samples/w06_task1_gouraud.html";
const std::string kTask2 = "samples/w06_task2_phong.html";

TEST(Crosscheck, LectureKnotAtThreeFrames) {
  for (int frame : {0, 37, 100})
    cross_check("lecture knot frame " + std::to_string(frame), "--frame " + std::to_string(frame));
}

// softpipe is the second opinion: glint must meet the same bar against it.
TEST(Crosscheck, LectureKnotAgainstSoftpipe) {
  cross_check("lecture knot frame 37, softpipe", "--frame 37 --driver softpipe");
}

TEST(Crosscheck, SamplePages) {
  cross_check("task1 gouraud lambert", source(kTask1) + "#gouraud_lambert.vert,gouraud_lambert.frag");
  cross_check("task1 gouraud phong", source(kTask1) + "#gouraud_phong.vert,gouraud_phong.frag --frame 37");
  cross_check("task2 phong lambert", source(kTask2) + "#phong.vert,phong_lambert.frag");
  cross_check("task2 phong phong", source(kTask2) + "#phong.vert,phong_phong.frag --frame 100");
}

TEST(Crosscheck, SampleScenes) {
  for (const auto& entry : fs::directory_iterator(source("samples/scenes"))) {
    if (entry.path().extension() != ".json") continue;
    cross_check(entry.path().filename().string(), entry.path().string());
  }
}

TEST(Crosscheck, TestScenesThatRender) {
  // Its Lambert material has no GLSL, so every mesh takes one pair; its
  // materials have no vertex colours, and its triangles no normals.
  const std::string scene = source("tests/data/scenes/cameras_groups_buffers.json");
  const fs::path vertex = temporary_folder() / "normals.vert", fragment = temporary_folder() / "normals.frag";
  std::ofstream(vertex) << "varying vec3 vNormal;\n"
                           "varying vec3 vPosition;\n"
                           "void main() {\n"
                           "  vNormal = normalMatrix * normal;\n"
                           "  vec4 p = modelViewMatrix * vec4(position, 1.0);\n"
                           "  vPosition = p.xyz;\n"
                           "  gl_Position = projectionMatrix * p;\n"
                           "}\n";
  std::ofstream(fragment) << "varying vec3 vNormal;\n"
                             "varying vec3 vPosition;\n"
                             "void main() {\n"
                             "  vec3 n = normalize(vNormal + vec3(0.0, 0.0, 1e-3));\n"
                             "  float fog = clamp(-vPosition.z / 20.0, 0.0, 1.0);\n"
                             "  gl_FragColor = vec4(mix(0.5 + 0.5 * n, vec3(0.2), fog), 0.75);\n"
                             "}\n";
  const std::string shaders = " --vertex " + vertex.string() + " --fragment " + fragment.string();
  // (Its second camera, "top", looks away from every mesh.)
  cross_check("cameras_groups_buffers", scene + shaders + " --size 400x200");
}

TEST(Crosscheck, DoubleSidePlaneWithFrontFacing) { cross_check("DoubleSide gl_FrontFacing", double_side_scene()); }

TEST(Crosscheck, MeshCrossingTheNearPlane) { cross_check("near-plane floor", near_plane_scene()); }

TEST(Crosscheck, BackSideSphere) { cross_check("BackSide sphere", back_side_scene()); }

// The exit code follows the thresholds: with no tolerance at all, any
// interior difference fails the comparison.
TEST(Crosscheck, ExitCodeFollowsTheThresholds) {
  const std::string scene = source(kTask2) + "#phong.vert,phong_phong.frag";
  Outcome loose = run_glint("diff --json --frames 1 " + scene);
  nlohmann::json report = nlohmann::json::parse(loose.output);
  EXPECT_EQ(loose.exit_code, 0) << loose.errors;
  const int interior_max = report["interior"]["max_difference"].get<int>();
  Outcome strict = run_glint("diff --json --frames 1 --tolerance 0 --min-interior-within 100 " + scene);
  nlohmann::json strict_report = nlohmann::json::parse(strict.output);
  EXPECT_EQ(strict.exit_code, interior_max > 0 ? 1 : 0) << strict.errors;
  EXPECT_EQ(strict_report["pass"].get<bool>(), interior_max == 0);
  EXPECT_EQ(strict_report["tolerance"].get<int>(), 0);
}

TEST(Crosscheck, BadUsageExitsWithTwo) {
  EXPECT_EQ(run_glint("diff --driver nosuchpipe").exit_code, 2);
  EXPECT_EQ(run_glint("diff --frames 0").exit_code, 2);
  EXPECT_EQ(run_glint("diff " + (temporary_folder() / "missing.json").string()).exit_code, 2);
  EXPECT_EQ(run_glint("render --driver nosuchpipe").exit_code, 2);
}

TEST(Crosscheck, TextReportAndHeatMap) {
  const std::string heatmap = (temporary_folder() / "heat.png").string();
  Outcome run = run_glint("diff --frames 2 --size 160x120 --heatmap " + heatmap);
  EXPECT_EQ(run.exit_code, 0) << run.errors;
  for (const char* expected : {"vertex outputs of mesh 0", "gl_Position", "point_color", "coverage:", "interior",
                               "timing (median of 2 frames)", "PASS"})
    EXPECT_NE(run.output.find(expected), std::string::npos) << expected << " missing from:\n" << run.output;
  int width = 0, height = 0;
  std::vector<uint8_t> image = glint::read_png(heatmap, width, height);
  EXPECT_EQ(width, 160);
  EXPECT_EQ(height, 120);
  // The knot shows up (grey or coloured); the background stays black.
  size_t drawn = 0;
  for (size_t p = 0; p < image.size(); p += 4) drawn += image[p] != 0 || image[p + 1] != 0 || image[p + 2] != 0;
  EXPECT_GT(drawn, 160u * 120u / 20);
  EXPECT_EQ(image[0] + image[1] + image[2], 0);
}

// glint render --driver draws the driver's picture, which is the one diff
// compares against: it agrees with the interpreter's picture.
TEST(Crosscheck, RenderThroughTheDriver) {
  const std::string ours = (temporary_folder() / "interp.png").string();
  const std::string theirs = (temporary_folder() / "llvmpipe.png").string();
  const std::string scene = source(kTask2) + "#phong.vert,phong_phong.frag --size 200x200 -q";
  Outcome interp = run_glint("render " + scene + " -o " + ours);
  Outcome driver = run_glint("render --driver llvmpipe " + scene + " -o " + theirs);
  ASSERT_EQ(interp.exit_code, 0) << interp.errors;
  ASSERT_EQ(driver.exit_code, 0) << driver.errors;
  int width = 0, height = 0, other_width = 0, other_height = 0;
  std::vector<uint8_t> a = glint::read_png(ours, width, height);
  std::vector<uint8_t> b = glint::read_png(theirs, other_width, other_height);
  ASSERT_EQ(width, other_width);
  ASSERT_EQ(height, other_height);
  size_t lit = 0, far_apart = 0;
  for (size_t i = 0; i < a.size(); i += 4) {
    lit += b[i] > 0;
    for (int c = 0; c < 3; ++c) far_apart += std::abs(int{a[i + c]} - int{b[i + c]}) > 2;
  }
  EXPECT_GT(lit, 200u * 200u / 20) << "the driver drew too little";
  EXPECT_LT(far_apart, 200u * 200u / 200) << "the two renderings differ on too many pixels";
}

// ---- Points and lines ----
// Lines one pixel wide have no interior, so these check coverage and the
// colour of every pixel both sides cover.

struct PrimitiveMeasured {
  uint64_t covered = 0, only_glint = 0, only_reference = 0;
  int max_difference = 0;
};

PrimitiveMeasured cross_check_primitives(const std::string& label, const std::string& arguments) {
  Outcome run = run_glint("diff --json --frames 1 " + arguments);
  PrimitiveMeasured measured;
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(run.output);
  } catch (const std::exception& error) {
    ADD_FAILURE() << label << ": glint diff gave no JSON (exit " << run.exit_code << "): " << run.errors;
    return measured;
  }
  measured.covered = report["coverage"]["either"].get<uint64_t>();
  measured.only_glint = report["coverage"]["only_glint"].get<uint64_t>();
  measured.only_reference = report["coverage"]["only_reference"].get<uint64_t>();
  measured.max_difference = report["shading"]["max_difference"].get<int>();
  std::printf("[crosscheck] %-34s covered %llu  only glint %llu  only llvmpipe %llu  max %d/255\n", label.c_str(),
              static_cast<unsigned long long>(measured.covered), static_cast<unsigned long long>(measured.only_glint),
              static_cast<unsigned long long>(measured.only_reference), measured.max_difference);
  EXPECT_GT(measured.covered, 0u) << label << ": nothing was drawn";
  EXPECT_LE(report["coverage"]["mismatch_fraction"].get<double>(), 0.0005) << label;
  EXPECT_LE(measured.max_difference, 2) << label;
  for (const auto& mesh : report["vertices"]) {
    EXPECT_TRUE(mesh["captured"].get<bool>()) << label << " mesh " << mesh["mesh"];
    for (const auto& output : mesh["outputs"]) {
      EXPECT_TRUE(output["max_absolute"].is_number() && output["max_absolute"].get<double>() < 1e-3)
          << label << ": " << output.dump();
    }
  }
  return measured;
}

TEST(CrosscheckPrimitives, PointSpritesOfSeveralSizesReadingPointCoord) {
  cross_check_primitives("points 1/2.5/7/16 gl_PointCoord", source("tests/data/scenes/points_sizes.json"));
}

TEST(CrosscheckPrimitives, PointsMaterialWithSizeAttenuation) {
  cross_check_primitives("PointsMaterial attenuated", source("tests/data/scenes/points_material.json"));
  cross_check_primitives("PointsMaterial 300x200", source("tests/data/scenes/points_material.json") + " --size 300x200");
}

TEST(CrosscheckPrimitives, LineSegmentsStripsAndLoopsAtManyAngles) {
  cross_check_primitives("lines star/strip/loop", source("tests/data/scenes/lines_angles.json"));
  // Odd sizes move every end off the pixel grid the scene was laid out on.
  cross_check_primitives("lines star/strip/loop 333x301",
                         source("tests/data/scenes/lines_angles.json") + " --size 333x301");
}

TEST(CrosscheckPrimitives, PerspectiveLinesCrossingTheNearPlane) {
  cross_check_primitives("lines perspective box", source("tests/data/scenes/lines_perspective.json"));
}

// dEQP-style: each sprite colours its pixels by gl_PointCoord, and both
// drivers must agree on every pixel of every sprite (the images match
// within 2/255 and cover the same pixels), with sprites on and off the
// pixel grid. The scene is written here so its sizes stay independent of
// the shared test scenes.
TEST(CrosscheckPrimitives, PointCoordIsUpperLeftOrigin) {
  nlohmann::json positions = nlohmann::json::array(), sizes = nlohmann::json::array();
  for (int k = 0; k < 12; ++k) {
    // A 4 x 3 grid about 49 pixels apart, a little off the pixel grid.
    positions.push_back(-1.35 + 0.9 * (k % 4) + 0.003 * k);
    positions.push_back(0.9 - 0.9 * (k / 4) + 0.002 * k);
    positions.push_back(0.0);
    sizes.push_back(4.0 + 3.5 * k);
  }
  nlohmann::json geometries = {{{"uuid", "SPRITES"},
                                {"type", "BufferGeometry"},
                                {"data",
                                 {{"attributes",
                                   {{"position", {{"itemSize", 3}, {"type", "Float32Array"}, {"array", positions}}},
                                    {"pointSize", {{"itemSize", 1}, {"type", "Float32Array"}, {"array", sizes}}}}}}}}};
  nlohmann::json materials = {{{"uuid", "COORD"},
                               {"type", "ShaderMaterial"},
                               {"uniforms", nlohmann::json::object()},
                               {"vertexShader",
                                "attribute float pointSize;\n"
                                "void main() {\n"
                                "  gl_PointSize = pointSize;\n"
                                "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
                                "}\n"},
                               {"fragmentShader",
                                "void main() {\n"
                                "  // Upper-left origin: the top half is red, the left half green.\n"
                                "  float top = gl_PointCoord.y < 0.5 ? 1.0 : 0.0;\n"
                                "  float left = gl_PointCoord.x < 0.5 ? 1.0 : 0.0;\n"
                                "  gl_FragColor = vec4(top, left, gl_PointCoord.x * gl_PointCoord.y, 1.0);\n"
                                "}\n"}}};
  nlohmann::json meshes = {{{"uuid", "POINTS"}, {"type", "Points"}, {"name", "POINTS"}, {"matrix", kIdentity},
                            {"geometry", "SPRITES"}, {"material", "COORD"}}};
  const std::string scene = write_scene("point_coord.json", analytic_scene(geometries, materials, meshes));
  cross_check_primitives("gl_PointCoord quadrants", scene + " --size 256x256");

  // And glint's own image says the origin is the upper left: in the
  // largest sprite the top-left pixel is red and green, the bottom-right
  // neither.
  const std::string image = (temporary_folder() / "point_coord.png").string();
  Outcome rendered = run_glint("render " + scene + " --size 256x256 -o " + image);
  ASSERT_EQ(rendered.exit_code, 0) << rendered.errors;
  int width = 0, height = 0;
  const std::vector<uint8_t> rgba = glint::read_png(image, width, height);
  // The last sprite, of size 42.5, is alone in the image's lower right
  // (about x 181..223, y 156..198); find its covered box from the image.
  int min_x = width, min_y = height, max_x = -1, max_y = -1;
  for (int y = 150; y < height; ++y) {
    for (int x = 176; x < width; ++x) {
      const uint8_t* pixel = &rgba[(static_cast<size_t>(y) * width + x) * 4];
      if (pixel[0] == 0 && pixel[1] == 0 && pixel[2] == 0) continue;
      min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    }
  }
  ASSERT_GT(max_x - min_x, 30) << "the largest sprite was not found";
  const uint8_t* top_left = &rgba[(static_cast<size_t>(min_y) * width + min_x) * 4];
  const uint8_t* bottom_right = &rgba[(static_cast<size_t>(max_y) * width + max_x) * 4];
  EXPECT_EQ(top_left[0], 255);
  EXPECT_EQ(top_left[1], 255);
  EXPECT_EQ(bottom_right[0], 0);
  EXPECT_EQ(bottom_right[1], 0);
  EXPECT_GT(bottom_right[2], 200);  // s * t near 1 at the bottom right
}

// gl_PointSize written by the vertex shader reaches the point rasterizer:
// one point at the centre of an even-sized image, on a pixel corner,
// covers exactly size × size pixels.
TEST(CrosscheckPrimitives, PointSizeFromTheShaderSetsTheSquare) {
  for (int size : {1, 3, 9, 20}) {
    nlohmann::json geometries = {{{"uuid", "ONE"},
                                  {"type", "BufferGeometry"},
                                  {"data",
                                   {{"attributes",
                                     {{"position",
                                       {{"itemSize", 3}, {"type", "Float32Array"}, {"array", {0, 0, 0}}}}}}}}}};
    nlohmann::json materials = {{{"uuid", "SIZED"},
                                 {"type", "ShaderMaterial"},
                                 {"uniforms", {{"side", {{"value", size}}}}},
                                 {"vertexShader",
                                  "uniform float side;\n"
                                  "void main() {\n"
                                  "  gl_PointSize = side;\n"
                                  "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
                                  "}\n"},
                                 {"fragmentShader", "void main() { gl_FragColor = vec4(1.0); }\n"}}};
    nlohmann::json meshes = {{{"uuid", "P"}, {"type", "Points"}, {"matrix", kIdentity}, {"geometry", "ONE"},
                              {"material", "SIZED"}}};
    const std::string scene = write_scene("point_size.json", analytic_scene(geometries, materials, meshes));
    const std::string image = (temporary_folder() / "point_size.png").string();
    std::filesystem::remove(image);
    Outcome rendered = run_glint("render " + scene + " --size 64x64 -o " + image);
    ASSERT_EQ(rendered.exit_code, 0) << rendered.errors;
    int width = 0, height = 0;
    const std::vector<uint8_t> rgba = glint::read_png(image, width, height);
    int white = 0, min_x = width, max_x = -1;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        if (rgba[(static_cast<size_t>(y) * width + x) * 4] != 255) continue;
        ++white;
        min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      }
    }
    // Odd sizes on a corner put the centre between two pixel centres; the
    // left/bottom-inclusive rule still gives a size × size square.
    EXPECT_EQ(white, size * size) << "gl_PointSize " << size;
    EXPECT_EQ(max_x - min_x + 1, size) << "gl_PointSize " << size;
  }
}

}  // namespace
