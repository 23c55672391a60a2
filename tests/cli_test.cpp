// Runs the real glint binary as a user would, and checks exit codes, messages
// and output files.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "runtime/pipeline/render.h"
#include "tests/glint_process.h"
#include "runtime/image.h"

namespace fs = std::filesystem;

namespace {

using glint::testing_support::Outcome;

// Standard output and standard error together.
Outcome run_glint(const std::string& arguments) {
  return glint::testing_support::run_command(glint::testing_support::glint_command(arguments) + " 2>&1");
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder = fs::temp_directory_path() / ("glint_cli_test_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(folder);
  }
  void TearDown() override { fs::remove_all(folder); }

  std::string write(const std::string& name, const std::string& text) {
    fs::path path = folder / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  std::string path(const std::string& name) const { return (folder / name).string(); }

  fs::path folder;
};

std::string samples(const std::string& name) { return std::string(GLINT_SOURCE_DIR) + "/samples/" + name; }
std::string data(const std::string& name) { return std::string(GLINT_SOURCE_DIR) + "/tests/data/" + name; }

// Standard output alone, standard error thrown away.
Outcome run_glint_output(const std::string& arguments) {
  return glint::testing_support::run_command(glint::testing_support::glint_command(arguments) + " 2>/dev/null");
}

// Both streams, as a terminal shows them: glint runs under script(1)'s pseudo-terminal.
Outcome run_glint_on_terminal(const std::string& arguments, const std::string& environment = "") {
  const std::string command = environment + " " + glint::testing_support::glint_command(arguments);
  return glint::testing_support::run_command("script -qec '" + command + "' /dev/null");
}

size_t line_count(const std::string& text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

TEST_F(CliTest, RendersTheLectureSceneToAPng) {
  Outcome run = run_glint("render -o " + path("lecture.png"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba = glint::read_png(path("lecture.png"), width, height);
  EXPECT_EQ(width, 500);
  EXPECT_EQ(height, 500);
  // The knot sits in the middle on a black background.
  size_t centre = (250 * 500 + 250) * 4, corner = 0;
  EXPECT_EQ(rgba[corner], 0);
  EXPECT_EQ(rgba[corner + 3], 255);
  size_t lit = 0;
  for (size_t i = 0; i < rgba.size(); i += 4) lit += rgba[i] > 0;
  EXPECT_GT(lit, 500u * 500u / 20) << "too few pixels of the knot are lit";
  EXPECT_LT(lit, 500u * 500u / 2);
  (void)centre;
}

TEST_F(CliTest, SizeAndFrameChangeTheImage) {
  ASSERT_EQ(run_glint("render --size 64x48 --frame 0 -o " + path("a.png")).exit_code, 0);
  ASSERT_EQ(run_glint("render --size 64x48 --frame 30 -o " + path("b.png")).exit_code, 0);
  int width = 0, height = 0;
  auto a = glint::read_png(path("a.png"), width, height);
  EXPECT_EQ(width, 64);
  EXPECT_EQ(height, 48);
  auto b = glint::read_png(path("b.png"), width, height);
  EXPECT_NE(a, b);
}

// An earlier image may be replaced; any other existing file is the user's.
TEST_F(CliTest, NeverOverwritesAFileThatIsNotAPng) {
  const std::string notes = path("notes.txt");
  std::ofstream(notes) << "my notes\n";
  Outcome run = run_glint("render --size 16x16 -o " + notes);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("is not a PNG"), std::string::npos) << run.output;
  std::ifstream kept(notes);
  std::string text((std::istreambuf_iterator<char>(kept)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "my notes\n");
  ASSERT_EQ(run_glint("render --size 16x16 -o " + path("again.png")).exit_code, 0);
  EXPECT_EQ(run_glint("render --size 16x16 --frame 5 -o " + path("again.png")).exit_code, 0);
}

TEST_F(CliTest, RendersEverySamplePage) {
  for (const char* spec : {"w06_task1_gouraud.html#gouraud_lambert.vert,gouraud_lambert.frag",
                           "w06_task1_gouraud.html#gouraud_phong.vert,gouraud_phong.frag",
                           "w06_task2_phong.html#phong.vert,phong_lambert.frag",
                           "w06_task2_phong.html#phong.vert,phong_phong.frag"}) {
    Outcome run = run_glint("render --size 100x100 " + samples(spec) + " -o " + path("page.png"));
    EXPECT_EQ(run.exit_code, 0) << spec << "\n" << run.output;
  }
}

TEST_F(CliTest, RendersTheSampleScene) {
  Outcome run = run_glint("render " + samples("scenes/shapes_blinn_phong.json") + " --size 120x90 -o " + path("s.png"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  int width = 0, height = 0;
  auto rgba = glint::read_png(path("s.png"), width, height);
  EXPECT_EQ(width, 120);
  EXPECT_EQ(height, 90);
}

TEST_F(CliTest, PageWithSeveralPairsListsTheIds) {
  Outcome run = run_glint("render " + samples("w06_task2_phong.html") + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("phong_lambert.frag"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("phong_phong.frag"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("x.png")));
}

TEST_F(CliTest, MissingFileIsUsageError) {
  Outcome run = run_glint("render " + path("nowhere.json") + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("nowhere.json"), std::string::npos) << run.output;
  EXPECT_LE(line_count(run.output), 2u) << run.output;
}

TEST_F(CliTest, MalformedAndTruncatedJsonAreUsageErrors) {
  std::string truncated = write("truncated.json", R"({"metadata":{"version":4.5,"type":"Object"},"geometries":[{"uu)");
  Outcome run = run_glint("render " + truncated + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_LE(line_count(run.output), 2u) << run.output;
  std::string not_json = write("garbage.json", "this is not json at all");
  run = run_glint("render " + not_json + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

TEST_F(CliTest, UnknownGeometryTypeIsReported) {
  std::string scene = write("unknown.json", R"({"metadata":{"version":4.5,"type":"Object"},
    "geometries":[{"uuid":"G","type":"TeapotGeometry"}],
    "materials":[{"uuid":"M","type":"ShaderMaterial","vertexShader":"void main(){gl_Position=vec4(position,1.0);}",
                  "fragmentShader":"void main(){gl_FragColor=vec4(1.0);}"}],
    "object":{"uuid":"S","type":"Scene","matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],"children":[
      {"uuid":"C","type":"PerspectiveCamera","matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,5,1],"fov":45,"aspect":1,"near":1,"far":100},
      {"uuid":"X","type":"Mesh","matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],"geometry":"G","material":"M"}]}})");
  Outcome run = run_glint("render " + scene + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("TeapotGeometry"), std::string::npos) << run.output;
}

TEST_F(CliTest, AbsurdSizeIsRefusedBeforeAllocating) {
  Outcome run = run_glint("render --size 100000x100000 -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--size"), std::string::npos) << run.output;
  EXPECT_EQ(run_glint("render --size 0x10 -o " + path("x.png")).exit_code, 2);
  EXPECT_EQ(run_glint("render --size banana -o " + path("x.png")).exit_code, 2);
}

TEST_F(CliTest, NonCompilingShaderExitsOneWithTheStudentsLine) {
  std::string vertex = write("bad.vert", "void main()\n{\n    gl_Position = vec4( position, 1.0 ) + W;\n}\n");
  std::string fragment = write("ok.frag", "void main()\n{\n    gl_FragColor = vec4( 1.0 );\n}\n");
  Outcome run = run_glint("render --vertex " + vertex + " --fragment " + fragment + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("bad.vert:3:"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("x.png")));
}

TEST_F(CliTest, EndlessLoopStopsWithItsLine) {
  std::string vertex = write("v.vert", "void main()\n{\n    gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 );\n}\n");
  std::string fragment = write("loop.frag",
                               "uniform vec3 light_position;\n"
                               "void main()\n{\n    float x = 0.0;\n"
                               "    while ( light_position.x > 0.0 )\n    {\n        x += 1.0;\n    }\n"
                               "    gl_FragColor = vec4( x );\n}\n");
  Outcome run = run_glint("render --size 32x32 --step-budget 200000 --vertex " + vertex + " --fragment " + fragment +
                      " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("loop.frag:5"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("x.png")));
}

TEST_F(CliTest, NeverOverwritesAnInput) {
  std::string vertex = write("v.vert", "void main(){ gl_Position = vec4( position, 1.0 ); }\n");
  std::string fragment = write("f.frag", "void main(){ gl_FragColor = vec4( 1.0 ); }\n");
  Outcome run = run_glint("render --vertex " + vertex + " --fragment " + fragment + " -o " + fragment);
  EXPECT_EQ(run.exit_code, 2);
  std::ifstream kept(fragment);
  std::stringstream text;
  text << kept.rdbuf();
  EXPECT_EQ(text.str(), "void main(){ gl_FragColor = vec4( 1.0 ); }\n");
}

TEST_F(CliTest, BadUsageExitsTwo) {
  EXPECT_EQ(run_glint("").exit_code, 2);
  EXPECT_EQ(run_glint("render --no-such-flag").exit_code, 2);
  EXPECT_EQ(run_glint("render --vertex only.vert").exit_code, 2);
  // A value outside an option's list names the option, the value and the list.
  const auto precision = run_glint("render --precision mediump -o never.png");
  EXPECT_EQ(precision.exit_code, 2);
  EXPECT_NE(precision.output.find("--precision: mediump not in {fp32,fp64,fp16}"), std::string::npos)
      << precision.output;
  EXPECT_NE(run_glint("render --driver gpu -o never.png").output.find("--driver: gpu not in {interp,"), std::string::npos);
}

// --- quiet by default, one source of warnings ---------------------------------

// The first command a student runs says where the image went and nothing
// about the lecture's own shaders; -q says nothing at all.
TEST_F(CliTest, TheLectureSceneRendersQuietly) {
  Outcome run = run_glint("render --size 64x64 -o " + path("a.png"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(line_count(run.output), 1u) << run.output;
  EXPECT_EQ(run.output.rfind("wrote " + path("a.png") + " (64x64, ", 0), 0u) << run.output;
  run = run_glint("render --size 64x64 -q -o " + path("b.png"));
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.output, "");
  EXPECT_TRUE(fs::exists(path("b.png")));
}

TEST_F(CliTest, TraceAndDebugOnTheLectureSceneAreQuiet) {
  Outcome trace = run_glint("trace --pixel 135,103");
  ASSERT_EQ(trace.exit_code, 0) << trace.output;
  EXPECT_EQ(trace.output.find("warning"), std::string::npos) << trace.output;
  Outcome debug = glint::testing_support::run_command(
      "printf 'quit\\n' | " + glint::testing_support::glint_command("debug --pixel 135,103") + " 2>&1");
  EXPECT_EQ(debug.exit_code, 0) << debug.output;
  EXPECT_EQ(debug.output.find("warning"), std::string::npos) << debug.output;
}

// render counts in one line what glint check reports in full: the static
// findings and what the draw says (a uniform nobody sets).
TEST_F(CliTest, RenderCountsWhatCheckReportsInOneLine) {
  const std::string vertex = write("fog.vert",
                                   "varying vec3 point_color;\n"
                                   "varying float fog_depth;\n"
                                   "void main()\n{\n    point_color = color;\n    fog_depth = 1.0;\n"
                                   "    gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 );\n}\n");
  const std::string fragment = write("unset.frag",
                                     "varying vec3 point_color;\n"
                                     "uniform float shininess;\n"
                                     "uniform float unused;\n"
                                     "void main()\n{\n    gl_FragColor = vec4( point_color * shininess, 1.0 );\n}\n");
  const std::string scene = "--vertex " + vertex + " --fragment " + fragment + " --size 48x48";
  Outcome run = run_glint("render " + scene + " -o " + path("x.png"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("3 warnings: run glint check " + scene + " --frame 0\n"), std::string::npos)
      << run.output;
  EXPECT_EQ(line_count(run.output), 2u) << "the count and where the image went:\n" << run.output;

  // debug, like trace, says in full what explains its values and counts the rest.
  Outcome debug = glint::testing_support::run_command("printf 'quit\\n' | " + glint::testing_support::glint_command("debug " + scene + " --pixel 24,20") + " 2>&1");
  ASSERT_EQ(debug.exit_code, 0) << debug.output;
  EXPECT_NE(debug.output.find("uniform 'shininess' is not set by the material; it reads 0"), std::string::npos)
      << debug.output;
  EXPECT_NE(debug.output.find("2 warnings: run glint check " + scene + " --frame 0\n"), std::string::npos)
      << debug.output;

  Outcome check = run_glint_output("check --json " + scene);
  const nlohmann::json root = nlohmann::json::parse(check.output, nullptr, false);
  ASSERT_TRUE(root.is_object()) << check.output;
  std::multiset<std::string> kinds;
  for (const nlohmann::json& finding : root["findings"]) kinds.insert(finding["kind"].get<std::string>());
  EXPECT_EQ(kinds, (std::multiset<std::string>{"draw", "uniform-unused", "varying-unused"})) << root.dump(2);
  for (const nlohmann::json& finding : root["findings"]) {
    if (finding["kind"] != "draw") continue;
    EXPECT_EQ(finding["message"], "uniform 'shininess' is not set by the material; it reads 0");
    EXPECT_TRUE(finding["stage"].is_null());
  }
}

// A student's Phong without max() on R·V: pow of a negative base is NaN on
// part of the knot, which the image shows as black. render says how many,
// and the command it gives opens a fragment that wrote NaN.
TEST_F(CliTest, RenderSaysWhereFragmentsWroteNaN) {
  const std::string page = data("render/nan_specular.html");
  Outcome run = run_glint("render " + page + " --size 120x120 -o " + path("nan.png"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::smatch counted, shaded, opened;
  ASSERT_TRUE(std::regex_search(run.output, counted,
                                std::regex(R"(warning: (\d+) fragments wrote NaN or Inf to gl_FragColor)")))
      << run.output;
  ASSERT_TRUE(std::regex_search(run.output, shaded, std::regex(R"(\(120x120, (\d+) fragments)"))) << run.output;
  const long nan_fragments = std::stol(counted[1]), all_fragments = std::stol(shaded[1]);
  EXPECT_GT(nan_fragments, 0);
  EXPECT_LT(nan_fragments, all_fragments) << "only part of the knot";
  ASSERT_TRUE(std::regex_search(run.output, opened, std::regex(R"(open it: glint debug (.*) --pixel (\d+),(\d+)\n)")))
      << run.output;
  EXPECT_EQ(opened[1].str(), page + " --size 120x120 --frame 0");
  EXPECT_NE(run.output.find("glint check " + page + " --size 120x120 --frame 0"), std::string::npos) << run.output;

  Outcome trace = run_glint_output("trace " + opened[1].str() + " --json --pixel " + opened[2].str() + "," +
                                   opened[3].str());
  const nlohmann::json traced = nlohmann::json::parse(trace.output, nullptr, false);
  ASSERT_TRUE(traced.is_object()) << trace.output;
  EXPECT_EQ(traced["outputs"]["gl_FragColor"][0], "NaN") << traced["outputs"].dump();
  // glint check names the operation that made it.
  Outcome check = run_glint_output("check " + page + " --size 120x120");
  EXPECT_NE(check.output.find("nan_specular.html:38:45: error: [pow-domain]"), std::string::npos) << check.output;
}

// WebGL 1 refuses a while loop, so the page draws nothing: neither does
// render, unless told to.
TEST_F(CliTest, RenderRefusesWhatABrowserRefuses) {
  const std::string scene =
      "--vertex " + data("check/base.vert") + " --fragment " + data("check/while_loop.frag") + " --size 32x32";
  Outcome run = run_glint("render " + scene + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("while_loop.frag:13:5: error: [webgl-while-loop]"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("    while ( s < d ) {"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("a browser refuses to compile this shader"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("--draw-anyway"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("x.png")));
  run = run_glint("render " + scene + " --draw-anyway -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(path("x.png")));
  EXPECT_NE(run.output.find("1 error: run glint check " + scene), std::string::npos) << run.output;
}

// Every command takes -q, and it leaves nothing but errors and the
// command's own output.
TEST_F(CliTest, QuietWorksOnEveryCommand) {
  for (const char* command : {"render", "trace", "debug", "diff", "check", "conform", "grade", "bench"}) {
    Outcome help = run_glint(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.output.find("-q,--quiet"), std::string::npos) << command << ":\n" << help.output;
  }
  const std::string warned = "--vertex " + data("check/varying_unused.vert") + " --fragment " +
                             data("check/unused_uniform.frag") + " --size 32x32";
  EXPECT_EQ(run_glint("render -q " + warned + " -o " + path("q.png")).output, "");
  Outcome trace = run_glint("trace -q " + warned + " --pixel 16,16");
  EXPECT_EQ(trace.exit_code, 0) << trace.output;
  EXPECT_EQ(trace.output.find("warning"), std::string::npos) << trace.output;
  EXPECT_NE(trace.output.find("pixel (16, 16)"), std::string::npos) << trace.output;
  // check -q keeps what decides its exit code: errors, and warnings only with --strict.
  Outcome check = run_glint("check -q " + warned);
  EXPECT_EQ(check.exit_code, 0);
  EXPECT_EQ(check.output, "");
  check = run_glint("check -q --strict " + warned);
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_NE(check.output.find("[uniform-unused]"), std::string::npos) << check.output;
  EXPECT_EQ(check.output.find("note:"), std::string::npos) << check.output;
  // conform -q leaves out the cases it skips, and keeps the count.
  const std::string cases = write("cases.test",
                                  "case passes\n"
                                  "  values { output float out0 = 1.0; }\n"
                                  "  both \"\"\n"
                                  "    precision mediump float;\n"
                                  "    ${DECLARATIONS}\n"
                                  "    void main() { out0 = 1.0; ${OUTPUT} }\n"
                                  "  \"\"\n"
                                  "end\n"
                                  "case needs_300_es\n"
                                  "  version 300 es\n"
                                  "  values { output float out0 = 1.0; }\n"
                                  "  both \"\"\n"
                                  "    #version 300 es\n"
                                  "    precision mediump float;\n"
                                  "    ${DECLARATIONS}\n"
                                  "    void main() { out0 = 1.0; ${OUTPUT} }\n"
                                  "  \"\"\n"
                                  "end\n");
  Outcome conform = run_glint("conform " + cases);
  EXPECT_NE(conform.output.find("SKIP"), std::string::npos) << conform.output;
  conform = run_glint("conform -q " + cases);
  EXPECT_EQ(conform.output.find("SKIP"), std::string::npos) << conform.output;
  EXPECT_NE(conform.output.find("passed, 0 failed, "), std::string::npos) << conform.output;
}

// --- smaller things -------------------------------------------------------------

TEST_F(CliTest, AShaderGivenAsTheSceneNamesItsOption) {
  const std::string fragment = write("my.frag", "void main() { gl_FragColor = vec4(1.0); }\n");
  Outcome run = run_glint("render " + fragment + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--fragment " + fragment), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("JSON"), std::string::npos) << run.output;
  EXPECT_EQ(line_count(run.output), 1u) << run.output;
  const std::string vertex = write("my.vert", "void main() { gl_Position = vec4(position, 1.0); }\n");
  run = run_glint("render " + vertex + " -o " + path("x.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--vertex " + vertex + " --fragment " + fragment), std::string::npos) << run.output;
}

TEST_F(CliTest, AMistypedCommandGetsTheListAndAGuess) {
  Outcome run = run_glint("rendr");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("did you mean 'render'?"), std::string::npos) << run.output;
  for (const char* command : {"render", "trace", "debug", "diff", "check", "conform", "grade", "bench"})
    EXPECT_NE(run.output.find(command), std::string::npos) << command << " is not listed:\n" << run.output;
  run = run_glint("help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* command : {"render", "trace", "debug", "diff", "check", "conform", "grade", "bench"})
    EXPECT_NE(run.output.find("  " + std::string(command) + " "), std::string::npos) << command << ":\n" << run.output;
  run = run_glint("help render");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.output.find("--output"), std::string::npos) << run.output;
  EXPECT_NE(run_glint("help chek").output.find("did you mean 'check'?"), std::string::npos);
}

TEST_F(CliTest, OnlyPngIsWrittenAndSaidSo) {
  Outcome run = run_glint("render --size 16x16 -o " + path("x.jpg"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("PNG"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(path("x.png")), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(path("x.jpg")));
  EXPECT_EQ(run_glint("render --size 16x16 -o " + path("upper.PNG")).exit_code, 0);
}

// The error names the user's path and the system's reason, never glint's temporary file.
TEST_F(CliTest, AnUnwritableFolderIsNamedWithTheReason) {
  const fs::path locked = folder / "locked";
  fs::create_directories(locked);
  ::chmod(locked.c_str(), 0555);
  // Permissions do not stop root; sysfs refuses new files even to root.
  const std::string target = ::geteuid() == 0 ? std::string("/sys/glint_cli_test.png") : (locked / "x.png").string();
  Outcome run = run_glint("render --size 16x16 -o " + target);
  ::chmod(locked.c_str(), 0755);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("cannot write '" + target + "': Permission denied"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find(".tmp"), std::string::npos) << run.output;
}

TEST_F(CliTest, FrameIsSaidToBeIgnoredForASceneFile) {
  const std::string scene = samples("scenes/shapes_blinn_phong.json");
  Outcome run = run_glint("render " + scene + " --size 32x24 --frame 3 -o " + path("a.png"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("warning: --frame 3 is ignored"), std::string::npos) << run.output;
  run = run_glint("render " + scene + " --size 32x24 -o " + path("b.png"));
  EXPECT_EQ(run.output.find("ignored"), std::string::npos) << run.output;
}

// The lecture's page sets the camera's aspect from its canvas: on a wide
// canvas the knot keeps its shape, as wide as it is on a square one.
TEST_F(CliTest, AWideCanvasKeepsTheLectureKnotsShape) {
  ASSERT_EQ(run_glint("render -q --size 200x100 -o " + path("wide.png")).exit_code, 0);
  ASSERT_EQ(run_glint("render -q --size 100x100 -o " + path("square.png")).exit_code, 0);
  struct Box {
    int left = 1 << 30, right = -1, top = 1 << 30, bottom = -1;
  };
  auto lit_box = [](const std::string& file) {
    int width = 0, height = 0;
    const std::vector<uint8_t> rgba = glint::read_png(file, width, height);
    Box box;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (rgba[(static_cast<size_t>(y) * width + x) * 4] > 0) {
          box.left = std::min(box.left, x);
          box.right = std::max(box.right, x);
          box.top = std::min(box.top, y);
          box.bottom = std::max(box.bottom, y);
        }
    return box;
  };
  const Box wide = lit_box(path("wide.png")), square = lit_box(path("square.png"));
  EXPECT_NEAR(wide.right - wide.left, square.right - square.left, 1);
  EXPECT_NEAR(wide.bottom - wide.top, square.bottom - square.top, 1);
  EXPECT_NEAR(wide.left + wide.right, square.left + square.right + 100, 1) << "centred on the wide canvas";
}

TEST_F(CliTest, SwappedShaderIdsAreNamedInOrder) {
  const std::string page = samples("w06_task2_phong.html");
  Outcome run = run_glint("render " + page + "#phong_phong.frag,phong.vert --size 16x16 -o " + path("a.png"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("names the fragment shader first"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(": " + page + "#phong.vert,phong_phong.frag\n"), std::string::npos) << run.output;
  run = run_glint("render --vertex " + page + "#phong_phong.frag --fragment " + page + "#phong.vert --size 16x16 -o " +
                  path("b.png"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("--vertex " + page + "#phong.vert --fragment " + page + "#phong_phong.frag"),
            std::string::npos)
      << run.output;
}

// The commit is the one the binary was built from, which may be an earlier
// commit than the checkout's when glint was not built again since.
TEST_F(CliTest, VersionNamesTheCommitGlslangAndMesa) {
  Outcome run = run_glint("--version");
  EXPECT_EQ(run.exit_code, 0);
  std::smatch commit;
  const std::regex first_line(R"(^glint 0\.1 \(commit ([0-9a-f]{12}|unknown)(-modified)?\)\n)");
  ASSERT_TRUE(std::regex_search(run.output, commit, first_line)) << run.output;
  const std::string git = "git -C " + std::string(GLINT_SOURCE_DIR);
  if (glint::testing_support::run_command(git + " rev-parse HEAD >/dev/null 2>&1").exit_code == 0) {
    EXPECT_EQ(glint::testing_support::run_command(git + " cat-file -e " + commit[1].str() + "^{commit} 2>&1").exit_code,
              0)
        << commit[1] << " is no commit of " << GLINT_SOURCE_DIR;
  } else {
    EXPECT_EQ(commit[1], "unknown");
  }
  EXPECT_TRUE(std::regex_search(run.output, std::regex(R"(\nglslang \d+\.\d+\.\d+)"))) << run.output;
  EXPECT_TRUE(std::regex_search(run.output, std::regex(R"(\nMesa (\d+\.\d+|: not asked))"))) << run.output;
}

TEST_F(CliTest, AConformFilterThatMatchesNothingFails) {
  const std::string suite = std::string(GLINT_SHARED_DIR) + "/deqp-gles2/swizzles.test";
  Outcome run = run_glint("conform " + suite + " --filter 'no_such_case*'");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--filter 'no_such_case*' matches no case"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("'swizzles.*'"), std::string::npos) << run.output;
}

// Colour on a terminal only, and never with NO_COLOR set.
TEST_F(CliTest, ErrorsAreColouredOnATerminalOnly) {
  const std::string bad = write("bad.vert", "void main()\n{\n    gl_Position = vec4( position, 1.0 ) + W;\n}\n");
  const std::string good = write("ok.frag", "void main()\n{\n    gl_FragColor = vec4( 1.0 );\n}\n");
  const std::string arguments = "render --vertex " + bad + " --fragment " + good + " -o " + path("x.png");
  Outcome terminal = run_glint_on_terminal(arguments);
  EXPECT_NE(terminal.output.find("\033[1;31merror:\033[0m"), std::string::npos) << terminal.output;
  EXPECT_NE(terminal.output.find("bad.vert:3:"), std::string::npos) << terminal.output;
  Outcome piped = run_glint(arguments);
  EXPECT_NE(piped.output.find("bad.vert:3:"), std::string::npos) << piped.output;
  EXPECT_EQ(piped.output.find('\033'), std::string::npos) << piped.output;
  Outcome no_colour = run_glint_on_terminal(arguments, "NO_COLOR=1");
  EXPECT_NE(no_colour.output.find("bad.vert:3:"), std::string::npos) << no_colour.output;
  EXPECT_EQ(no_colour.output.find('\033'), std::string::npos) << no_colour.output;
  // glint check colours its report when standard output is a terminal.
  Outcome check = run_glint_on_terminal("check --static-only --vertex " + data("check/base.vert") + " --fragment " +
                                        data("check/while_loop.frag"));
  EXPECT_NE(check.output.find("\033[1;31merror:\033[0m [webgl-while-loop]"), std::string::npos) << check.output;
}

}  // namespace
