// Runs `glint trace` on every sample (each shader pair of samples/*.html and
// each samples/scenes/*.json) and checks that the traced fragment's final
// gl_FragColor is the colour render() computed for that pixel, before and
// after 8-bit quantization, on interior, silhouette-edge and corner pixels.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "frontend/frontend.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "tests/glint_process.h"
#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"
#include "runtime/image.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using namespace glint;

constexpr int kWidth = 161, kHeight = 121;  // odd on purpose: quads straddle the last row and column

using testing_support::Outcome;

Outcome run_glint(const std::string& arguments, bool with_stderr) {
  return testing_support::run_command(testing_support::glint_command(arguments) +
                                      (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

// One sample as glint's command line names it, and as the library draws it.
struct Sample {
  std::string argument;  // e.g. "samples/w06_task2_phong.html#phong.vert,phong_phong.frag"
  Scene scene;
  std::vector<std::unique_ptr<CompiledPair>> compiled;
  std::vector<MeshPrograms> programs;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Each fragment block of a page with the vertex block before it: the pairs the lecture's pages use.
std::vector<std::string> page_pairs(const std::string& page) {
  const std::string text = read_text(page);
  const std::regex block(R"(type=\"x-shader/x-(vertex|fragment)\"\s+id=\"([^\"]+)\")");
  std::vector<std::string> pairs;
  std::string vertex;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), block); it != std::sregex_iterator(); ++it) {
    if ((*it)[1] == "vertex") {
      vertex = (*it)[2];
    } else if (!vertex.empty()) {
      pairs.push_back(page + "#" + vertex + "," + std::string((*it)[2]));
    }
  }
  return pairs;
}

void compile_meshes(Sample& sample, const ShaderPair* override_pair) {
  for (const Mesh& mesh : sample.scene.meshes) {
    MeshPrograms programs;
    if (mesh.material && mesh.visible) {
      ShaderPair pair;
      if (override_pair != nullptr) {
        pair = *override_pair;
      } else {
        pair.vertex.file = "vertexShader";
        pair.vertex.text = mesh.material->vertex_shader;
        pair.fragment.file = "fragmentShader";
        pair.fragment.text = mesh.material->fragment_shader;
      }
      MaterialOptions options;
      options.raw = mesh.material->raw;
      options.vertex_colors = mesh.material->vertex_colors;
      auto compiled = std::make_unique<CompiledPair>(compile_pair(pair, options));
      if (compiled->ok()) programs = {&compiled->vertex, &compiled->fragment};
      sample.compiled.push_back(std::move(compiled));
    }
    sample.programs.push_back(programs);
  }
}

std::vector<std::unique_ptr<Sample>> all_samples() {
  std::vector<std::unique_ptr<Sample>> samples;
  const fs::path folder = fs::path(GLINT_SOURCE_DIR) / "samples";
  std::vector<fs::path> pages, scenes;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".html") pages.push_back(entry.path());
  }
  for (const auto& entry : fs::directory_iterator(folder / "scenes")) {
    if (entry.path().extension() == ".json") scenes.push_back(entry.path());
  }
  std::sort(pages.begin(), pages.end());
  std::sort(scenes.begin(), scenes.end());
  for (const fs::path& page : pages) {
    for (const std::string& pair_argument : page_pairs(page.string())) {
      auto sample = std::make_unique<Sample>();
      sample->argument = pair_argument;
      const ShaderPair pair = load_page(pair_argument);
      sample->scene = lecture_scene(0, pair.vertex.text, pair.fragment.text);
      // A page drawn on a canvas of another shape sets its camera's aspect from the canvas.
      CameraParameters camera;
      camera.fov = 45;
      camera.aspect = static_cast<double>(kWidth) / kHeight;
      camera.near = 1;
      camera.far = 1000;
      set_camera_projection(sample->scene.cameras.front(), camera);
      compile_meshes(*sample, &pair);
      samples.push_back(std::move(sample));
    }
  }
  for (const fs::path& scene : scenes) {
    auto sample = std::make_unique<Sample>();
    sample->argument = scene.string();
    sample->scene = load_scene_file(scene.string());
    compile_meshes(*sample, nullptr);
    samples.push_back(std::move(sample));
  }
  return samples;
}

// Pixels worth tracing: corners, a covered pixel near the middle, and
// covered pixels on a silhouette (an uncovered neighbour), where quads have helpers.
std::vector<std::pair<int, int>> chosen_pixels(const Framebuffer& frame) {
  std::vector<std::pair<int, int>> pixels = {{0, 0}, {frame.width - 1, frame.height - 1}};
  auto covered = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < frame.width && y < frame.height &&
           frame.covered[static_cast<size_t>(y) * frame.width + x] != 0;
  };
  int middle_distance = 1 << 30;
  std::pair<int, int> middle{-1, -1};
  std::vector<std::pair<int, int>> edges;
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      if (!covered(x, y)) continue;
      const int distance = std::abs(x - frame.width / 2) + std::abs(y - frame.height / 2);
      if (distance < middle_distance) {
        middle_distance = distance;
        middle = {x, y};
      }
      if (!covered(x - 1, y) || !covered(x + 1, y) || !covered(x, y - 1) || !covered(x, y + 1)) edges.push_back({x, y});
    }
  }
  if (middle.first >= 0) pixels.push_back(middle);
  // Spread over the silhouette: the first, one a third of the way, two thirds and the last.
  for (size_t k = 0; k < 4 && !edges.empty(); ++k) pixels.push_back(edges[(edges.size() - 1) * k / 3]);
  return pixels;
}

float stored(const json& value) { return static_cast<float>(value.get<double>()); }

float clamp_unit(float value) { return value >= 0.0f ? (value <= 1.0f ? value : 1.0f) : 0.0f; }

TEST(TraceCli, FinalColourIsTheRenderedColourOnEverySample) {
  const std::vector<std::unique_ptr<Sample>> samples = all_samples();
  ASSERT_GE(samples.size(), 5u) << "four page pairs and a scene";
  const fs::path folder = fs::temp_directory_path() / ("glint_trace_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(folder);
  const std::string size = " --size " + std::to_string(kWidth) + "x" + std::to_string(kHeight);
  size_t traced = 0;
  for (size_t s = 0; s < samples.size(); ++s) {
    const Sample& sample = *samples[s];
    SCOPED_TRACE(sample.argument);
    RenderOptions options;
    options.width = kWidth;
    options.height = kHeight;
    const RenderResult rendered = render(sample.scene, sample.scene.cameras.front(), sample.programs, options);
    ASSERT_FALSE(rendered.error.failed()) << rendered.error.message;
    const std::string png = (folder / ("sample" + std::to_string(s) + ".png")).string();
    Outcome render_run = run_glint("render -q '" + sample.argument + "'" + size + " -o " + png, true);
    ASSERT_EQ(render_run.exit_code, 0) << render_run.output;
    int width = 0, height = 0;
    const std::vector<uint8_t> image = read_png(png, width, height);
    ASSERT_EQ(width, kWidth);

    for (const auto& [x, y] : chosen_pixels(rendered.frame)) {
      SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y));
      Outcome run = run_glint("trace '" + sample.argument + "'" + size + " --json --pixel " + std::to_string(x) +
                                  "," + std::to_string(y),
                              false);
      ASSERT_EQ(run.exit_code, 0) << run.output;
      const json trace = json::parse(run.output);
      const size_t pixel = static_cast<size_t>(y) * kWidth + x;
      const float* expected = &rendered.frame.color[pixel * 4];
      ASSERT_TRUE(trace.contains("pixel"));
      for (int c = 0; c < 4; ++c) EXPECT_EQ(stored(trace["pixel"]["framebuffer"][c]), expected[c]) << "component " << c;
      if (!rendered.frame.covered[pixel]) {
        EXPECT_TRUE(trace["pixel"]["visible_layer"].is_null());
        EXPECT_TRUE(trace["steps"].empty());
        continue;
      }
      ASSERT_FALSE(trace["pixel"]["visible_layer"].is_null());
      ASSERT_FALSE(trace["steps"].empty());
      EXPECT_GT(trace["steps"][0]["line"].get<int>(), 0);
      const json& color = trace["outputs"]["gl_FragColor"];
      ASSERT_EQ(color.size(), 4u);
      const size_t mesh = trace["mesh"].get<size_t>();
      ASSERT_LT(mesh, sample.scene.meshes.size());
      if (sample.scene.meshes[mesh].material->transparent) continue;  // blended: the image mixes fragments
      for (int c = 0; c < 4; ++c) {
        const float traced_value = clamp_unit(stored(color[c]));
        EXPECT_EQ(traced_value, expected[c]) << "component " << c;
        EXPECT_EQ(static_cast<int>(std::nearbyint(traced_value * 255.0f)), image[pixel * 4 + c]) << "component " << c;
      }
      ++traced;
    }
  }
  EXPECT_GE(traced, samples.size() * 3) << "most chosen pixels show a fragment";
  fs::remove_all(folder);
}

TEST(TraceCli, VertexTraceMatchesTheVertexStageAndFragmentsNameTheirVertices) {
  const std::string page = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
  Outcome pixel_run = run_glint("trace '" + page + "' --size 100x100 --json --pixel 40,40", false);
  ASSERT_EQ(pixel_run.exit_code, 0) << pixel_run.output;
  const json fragment = json::parse(pixel_run.output);
  ASSERT_EQ(fragment["vertices"].size(), 3u);
  float weights = 0;
  for (int k = 0; k < 3; ++k) weights += stored(fragment["barycentric"]["perspective"][k]);
  EXPECT_NEAR(weights, 1.0f, 1e-4f);
  for (int k = 0; k < 3; ++k) {
    const float weight = stored(fragment["barycentric"]["screen"][k]);
    EXPECT_GE(weight, -1e-3f);
    EXPECT_LE(weight, 1.0f + 1e-3f);
  }
  const std::string command = fragment["vertices"][0]["command"];
  ASSERT_EQ(command.rfind("glint trace ", 0), 0u) << command;
  Outcome vertex_run = run_glint(command.substr(6) + " --json", false);
  ASSERT_EQ(vertex_run.exit_code, 0) << command;
  const json vertex = json::parse(vertex_run.output);
  EXPECT_EQ(vertex["stage"], "vertex");
  EXPECT_EQ(vertex["vertex"], fragment["vertices"][0]["vertex"]);
  ASSERT_EQ(vertex["outputs"]["gl_Position"].size(), 4u);
  EXPECT_FALSE(vertex["steps"].empty());
  // The plain-number form of --vertex picks the same vertex.
  const std::string index = std::to_string(vertex["vertex"].get<int>());
  Outcome short_run = run_glint("trace '" + page + "' --size 100x100 --json --vertex " + index, false);
  ASSERT_EQ(short_run.exit_code, 0);
  EXPECT_EQ(json::parse(short_run.output)["outputs"], vertex["outputs"]);
}

// A point's or a line's fragment names its primitive and only its own
// vertices, with no triangle weights (which would be made up).
TEST(TraceCli, PointsAndLinesNameTheirPrimitiveAndVertices) {
  // The fragment a scene file's trace at one pixel reports, as JSON; null when the trace fails.
  auto fragment_at = [](const std::string& scene, const std::string& size, const std::string& pixel) {
    const Outcome run = run_glint("trace '" + std::string(GLINT_SOURCE_DIR) + "/tests/data/" + scene + "' --size " +
                                  size + " --json --pixel " + pixel, false);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return run.exit_code == 0 ? json::parse(run.output) : json();
  };
  const json point = fragment_at("check/points_domain.json", "48x48", "4,9");
  EXPECT_EQ(point["primitive"], "point");
  EXPECT_FALSE(point.contains("barycentric"));
  ASSERT_EQ(point["vertices"].size(), 1u);
  EXPECT_EQ(point["vertices"][0]["vertex"], 0);
  const std::string points = std::string(GLINT_SOURCE_DIR) + "/tests/data/check/points_domain.json";
  const Outcome point_text = run_glint("trace '" + points + "' --size 48x48 --pixel 4,9", false);
  EXPECT_NE(point_text.output.find("mesh 0 'sprites', point 0\n"), std::string::npos) << point_text.output;
  EXPECT_NE(point_text.output.find("gl_PointCoord = (0.2, 0.400001)"), std::string::npos) << point_text.output;
  EXPECT_EQ(point_text.output.find("barycentric"), std::string::npos) << point_text.output;
  EXPECT_EQ(point_text.output.find("vertex 1 ="), std::string::npos) << point_text.output;

  const json line = fragment_at("scenes/lines_angles.json", "64x64", "12,7");
  EXPECT_EQ(line["primitive"], "line segment");
  EXPECT_FALSE(line.contains("barycentric"));
  ASSERT_EQ(line["vertices"].size(), 2u);
  // LineSegments pair the vertices: segment k joins vertices 2k and 2k + 1.
  const int segment = line["triangle"].get<int>();
  EXPECT_EQ(line["vertices"][0]["vertex"], 2 * segment);
  EXPECT_EQ(line["vertices"][1]["vertex"], 2 * segment + 1);
}

TEST(TraceCli, LayerAllListsEveryFragmentAndBadRequestsExitTwo) {
  // The knot overlaps itself at this pixel: two fragments, the later one in front.
  const std::string page = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
  Outcome all = run_glint("trace '" + page + "' --size 100x100 --json --layer all --pixel 30,50", false);
  ASSERT_EQ(all.exit_code, 0) << all.output;
  const json traces = json::parse(all.output);
  const json& history = traces["pixel"]["history"];
  ASSERT_GE(history.size(), 2u);
  ASSERT_EQ(traces["traces"].size(), history.size());
  for (size_t layer = 0; layer < history.size(); ++layer) {
    EXPECT_EQ(traces["traces"][layer]["layer"], layer);
    EXPECT_EQ(traces["traces"][layer]["triangle"], history[layer]["triangle"]);
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(stored(traces["traces"][layer]["outputs"]["gl_FragColor"][c]), stored(history[layer]["color"][c]));
    }
  }
  const size_t visible = traces["pixel"]["visible_layer"].get<size_t>();
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(clamp_unit(stored(history[visible]["color"][c])), stored(traces["pixel"]["framebuffer"][c]));
  }
  const std::string scene = std::string(GLINT_SOURCE_DIR) + "/samples/scenes/shapes_blinn_phong.json";
  Outcome text = run_glint("trace '" + scene + "' --size 64x64 --pixel 20,32", true);
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("gl_FragColor = ("), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("| "), std::string::npos) << "annotated source lines";
  EXPECT_EQ(run_glint("trace '" + scene + "' --size 64x64 --pixel 64,3", true).exit_code, 2);
  EXPECT_EQ(run_glint("trace '" + scene + "' --pixel nope", true).exit_code, 2);
  EXPECT_EQ(run_glint("trace '" + scene + "'", true).exit_code, 2);
  EXPECT_EQ(run_glint("trace '" + scene + "' --pixel 1,1 --layer 99", true).exit_code, 2);
}

}  // namespace

namespace {

// A page of one vertex and one fragment block, written for a test.
std::string write_page(const std::string& name, const std::string& fragment) {
  const fs::path path = fs::path(GLINT_BINARY_DIR) / "trace_cli_test_data" / name;
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "<script type=\"x-shader/x-vertex\" id=\"v\">\n"
                         "varying vec3 normal_vector;\n"
                         "void main() {\n"
                         "    normal_vector = normalMatrix * normal;\n"
                         "    gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
                         "}\n</script>\n<script type=\"x-shader/x-fragment\" id=\"f\">\n"
                      << fragment << "</script>\n";
  return path.string() + "#v,f";
}

json trace_json(const std::string& page, const std::string& pixel) {
  const Outcome outcome = run_glint("trace " + page + " --size 64x64 --pixel " + pixel + " --json", false);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
  return json::parse(outcome.output, nullptr, false);
}

}  // namespace

// A discarded fragment has no colour, and says where it was discarded.
TEST(TraceCli, ADiscardedFragmentNamesItsDiscardAndHasNoColour) {
  const std::string page = write_page("discard.html",
                                      "varying vec3 normal_vector;\n"
                                      "void main() {\n"
                                      "    gl_FragColor = vec4(normalize(normal_vector), 1.0);\n"
                                      "    if (gl_FragCoord.x < 32.0) discard;\n"
                                      "}\n");
  const json discarded = trace_json(page, "24,30");
  ASSERT_TRUE(discarded.is_object() && discarded.contains("discarded_at")) << discarded.dump();
  EXPECT_EQ(discarded.at("discarded"), true);
  EXPECT_FALSE(discarded.at("outputs").contains("gl_FragColor")) << discarded.at("outputs").dump();
  // The page's line 12 holds the discard (the fragment block's text starts on line 9).
  EXPECT_EQ(discarded.at("discarded_at").at("line"), 12);
  EXPECT_EQ(discarded.value("note", ""), "discarded at line 12");
  const json kept = trace_json(page, "40,30");
  ASSERT_TRUE(kept.is_object() && kept.contains("outputs")) << kept.dump();
  EXPECT_EQ(kept.at("discarded"), false);
  EXPECT_TRUE(kept.at("outputs").contains("gl_FragColor"));
}

// NaN and the infinities are spelled so a reader tells them apart; a
// component the invocation has not assigned is null, never a leftover.
TEST(TraceCli, NonFiniteValuesAreSpelledAndUnassignedOnesAreNull) {
  const std::string page = write_page("nonfinite.html",
                                      "varying vec3 normal_vector;\n"
                                      "void main() {\n"
                                      "    float zero = normal_vector.x - normal_vector.x;\n"
                                      "    vec3 c;\n"
                                      "    c.x = 0.5;\n"
                                      "    gl_FragColor = vec4(zero / zero, 1.0 / zero, -1.0 / zero, c.x);\n"
                                      "}\n");
  const json trace = trace_json(page, "40,30");
  ASSERT_TRUE(trace.is_object() && trace.contains("steps")) << trace.dump();
  EXPECT_EQ(trace.at("schema"), "glint-trace/2");
  EXPECT_EQ(trace.at("outputs").value("gl_FragColor", json()), json::parse(R"(["NaN", "Infinity", "-Infinity", 0.5])"));
  bool saw_partial = false;
  for (const json& step : trace.at("steps")) {
    for (const json& value : step.at("values")) {
      if (value.at("name") != "c") continue;
      EXPECT_EQ(value.at("value"), json::parse("[0.5, null, null]"));
      saw_partial = true;
    }
  }
  EXPECT_TRUE(saw_partial) << trace.at("steps").dump();
}
