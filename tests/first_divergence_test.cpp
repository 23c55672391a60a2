// glint diff --first-divergence: the value comparison, the search over a
// synthetic pair of sources, the probe rewrite of a shader's text, and the
// whole command against llvmpipe, both on a deliberate divergence (glint's
// traced re-run with mediump as binary16), a driver-dependent value, and a
// scene where the images agree.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "frontend/probe_rewrite.h"
#include "tools/diff/divergence_search.h"
#include "runtime/pipeline/render.h"
#include "tests/glint_process.h"
#include "runtime/image.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using namespace glint;

// ---- Comparing values -------------------------------------------------

TEST(FloatsAgree, UlpsRelativeNanAndInfinity) {
  const DivergenceTolerance tolerance;  // 4 ulp or 1e-5 relative
  EXPECT_TRUE(floats_agree(1.0f, std::nextafter(1.0f, 2.0f), tolerance));
  EXPECT_TRUE(floats_agree(1000.0f, 1000.005f, tolerance));
  EXPECT_FALSE(floats_agree(1.0f, 1.0001f, tolerance));
  EXPECT_TRUE(floats_agree(0.0f, -0.0f, tolerance));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(floats_agree(nan, nan, tolerance));
  EXPECT_FALSE(floats_agree(nan, 0.0f, tolerance));
  EXPECT_FALSE(floats_agree(inf, std::numeric_limits<float>::max(), tolerance));
  EXPECT_TRUE(floats_agree(-inf, -inf, tolerance));
  DivergenceTolerance loose;
  loose.relative = 1e-3;
  EXPECT_TRUE(floats_agree(1.0f, 1.0001f, loose));
  EXPECT_FALSE(values_agree({1.0f, 2.0f}, {1.0f, 2.5f}, 2, tolerance));
  EXPECT_TRUE(values_agree({1.0f, 2.0f}, {1.0f, 2.5f}, 1, tolerance));
  EXPECT_FALSE(values_agree({1.0f}, {1.0f, 2.0f}, 2, tolerance)) << "a short side never agrees";
}

// ---- The search over synthetic sources ---------------------------------

ValueSource index_values() {
  return [](size_t i) { return std::optional<std::vector<float>>(std::vector<float>{static_cast<float>(i)}); };
}

// The same values as index_values, except where `differs` says.
ValueSource departing_values(std::function<bool(size_t)> differs, std::function<bool(size_t)> missing = {}) {
  return [differs, missing](size_t i) -> std::optional<std::vector<float>> {
    if (missing && missing(i)) return std::nullopt;
    return std::vector<float>{static_cast<float>(i) + (differs(i) ? 0.5f : 0.0f)};
  };
}

// Values that diverge, agree again (a NaN a later max() clears, a value
// that does not depend on the one that differs), then diverge again: the
// first that differs is the one to report, not a later boundary.
TEST(DivergenceSearch, FindsTheFirstValueThatDiffersWhenAgreementReturns) {
  const auto differs = [](size_t i) { return (i >= 5 && i <= 9) || i >= 23; };
  const DivergenceSearchResult result =
      search_first_divergence(37, index_values(), departing_values(differs), DivergenceTolerance{}, 256);
  EXPECT_EQ(result.first_divergent, 5);
  EXPECT_EQ(result.last_agreeing, 4);
  EXPECT_TRUE(result.exhaustive);
  EXPECT_EQ(result.probes, 6) << "the scan stops at the first difference";
}

TEST(DivergenceSearch, ADivergenceThatLaterValuesHideIsStillFound) {
  const DivergenceSearchResult result = search_first_divergence(
      20, index_values(), departing_values([](size_t i) { return i == 7; }), DivergenceTolerance{}, 256);
  EXPECT_EQ(result.first_divergent, 7);
  EXPECT_EQ(search_first_divergence(20, index_values(), index_values(), {}, 256).first_divergent, -1);
  EXPECT_EQ(search_first_divergence(0, index_values(), index_values(), {}, 256).first_divergent, -1);
}

TEST(DivergenceSearch, DivergenceAtTheFirstCandidateHasNoAgreeingOne) {
  const DivergenceSearchResult result =
      search_first_divergence(10, index_values(), departing_values([](size_t) { return true; }), {}, 256);
  EXPECT_EQ(result.first_divergent, 0);
  EXPECT_EQ(result.last_agreeing, -1);
}

TEST(DivergenceSearch, LeavesOutCandidatesTheReferenceCannotGive) {
  const DivergenceSearchResult result =
      search_first_divergence(40, index_values(), departing_values([](size_t i) { return i >= 23; },
                                                                   [](size_t i) { return i == 22 || i == 39; }),
                              DivergenceTolerance{}, 256);
  EXPECT_EQ(result.first_divergent, 23);
  EXPECT_EQ(result.last_agreeing, 21) << "22 could not be probed";
  EXPECT_NE(std::find(result.unavailable.begin(), result.unavailable.end(), 22u), result.unavailable.end());
}

// Past the linear limit the rest is bisected, in few probes, and the result
// says that an earlier divergence there may have been missed.
TEST(DivergenceSearch, BisectsPastTheLinearLimitAndSaysSo) {
  const DivergenceSearchResult result = search_first_divergence(
      1000, index_values(), departing_values([](size_t i) { return i >= 623; }), DivergenceTolerance{}, 16);
  EXPECT_EQ(result.first_divergent, 623);
  EXPECT_EQ(result.last_agreeing, 622);
  EXPECT_FALSE(result.exhaustive);
  EXPECT_LE(result.probes, 16 + 12);
}

// Within the linear limit the result is the first available candidate that
// differs; past it, a disagreeing candidate right after an agreeing one.
TEST(DivergenceSearch, AnyPatternGivesTheFirstDifferenceOrAnAgreeToDisagreeBoundary) {
  std::mt19937 random(12345);
  for (int pattern = 0; pattern < 300; ++pattern) {
    const size_t count = 1 + random() % 60;
    const size_t linear_limit = pattern % 2 == 0 ? 256 : random() % 20;
    std::vector<bool> differs(count), missing(count);
    for (size_t i = 0; i < count; ++i) {
      differs[i] = random() % 3 == 0;
      missing[i] = random() % 7 == 0;
    }
    const DivergenceSearchResult result = search_first_divergence(
        count, index_values(), departing_values([&](size_t i) { return differs[i]; }, [&](size_t i) { return missing[i]; }),
        DivergenceTolerance{}, linear_limit);
    long first = -1;
    for (size_t i = 0; i < count && first < 0; ++i)
      if (differs[i] && !missing[i]) first = static_cast<long>(i);
    if (first >= 0 && first < static_cast<long>(linear_limit)) {
      EXPECT_EQ(result.first_divergent, first) << "pattern " << pattern;
      EXPECT_TRUE(result.exhaustive);
      continue;
    }
    if (result.first_divergent < 0) continue;
    const size_t found = static_cast<size_t>(result.first_divergent);
    ASSERT_TRUE(differs[found] && !missing[found]) << "pattern " << pattern;
    if (result.last_agreeing >= 0) {
      EXPECT_FALSE(differs[static_cast<size_t>(result.last_agreeing)]) << "pattern " << pattern;
      EXPECT_LT(result.last_agreeing, result.first_divergent);
    }
  }
}

// ---- The probe rewrite ------------------------------------------------

const char* const kShader = R"(varying vec3 v;
float helper(float x) {
  float y = x * 2.0;
  return y;
}
void main() {
  float a = helper(v.x); // a comment; with a semicolon
  if (a > 0.5) a = 0.0;
  for (int i = 0; i < 3; i++) {
    a += 1.0;
  }
  if (a < 0.0) discard;
  gl_FragColor = vec4(a);
}
)";

TEST(ProbeRewrite, StoresRightAfterTheStatementAndWrapsABracelessBody) {
  ProbePoint after_a{7, 9, "vec4(a)"};
  const std::string declared = rewrite_for_probe(kShader, after_a);
  EXPECT_NE(declared.find("float a = helper(v.x); glint_probe_value = vec4(a); // a comment"), std::string::npos)
      << declared;
  EXPECT_NE(declared.find("void glint_student_main() {"), std::string::npos);
  EXPECT_NE(declared.find("void main() { glint_probe_value = vec4(0.0); glint_probe_executions = 0; "
                          "glint_student_main(); gl_FragColor = glint_probe_value; }"),
            std::string::npos)
      << declared;
  EXPECT_NE(declared.find("if (a < 0.0) return;"), std::string::npos) << "discard in main becomes return";

  const std::string body = rewrite_for_probe(kShader, ProbePoint{8, 16, "vec4(a)"});
  EXPECT_NE(body.find("if (a > 0.5) { a = 0.0; glint_probe_value = vec4(a); }"), std::string::npos) << body;

  const std::string in_function = rewrite_for_probe(kShader, ProbePoint{3, 9, "vec4(y)"});
  EXPECT_NE(in_function.find("float y = x * 2.0; glint_probe_value = vec4(y);"), std::string::npos);

  ProbePoint input;
  input.capture = "vec4(v, 0.0)";
  input.output = "gl_FragData[0]";
  EXPECT_NE(rewrite_for_probe(kShader, input)
                .find("glint_probe_executions = 0; glint_probe_value = vec4(v, 0.0); glint_student_main(); "
                      "gl_FragData[0] ="),
            std::string::npos);
  // One execution of a statement the pixel runs several times: the store
  // counts the executions and keeps the one asked for.
  ProbePoint second_iteration{10, 5, "vec4(a)"};
  second_iteration.execution = 2;
  const std::string counted = rewrite_for_probe(kShader, second_iteration);
  EXPECT_NE(counted.find("a += 1.0; { glint_probe_executions += 1; if (glint_probe_executions == 2) "
                         "glint_probe_value = vec4(a); }"),
            std::string::npos)
      << counted;
  // Line numbers stay the student's: only the appended main adds lines.
  const std::string original = kShader;
  EXPECT_EQ(std::count(declared.begin(), declared.end(), '\n'), std::count(original.begin(), original.end(), '\n') + 2);
}

TEST(ProbeRewrite, RefusesPlacesWithoutRoomForTheStore) {
  EXPECT_THROW(rewrite_for_probe(kShader, ProbePoint{9, 26, "vec4(i)"}), ProbeRewriteError) << "loop increment";
  EXPECT_THROW(rewrite_for_probe(kShader, ProbePoint{9, 12, "vec4(i)"}), ProbeRewriteError) << "loop initializer";
  EXPECT_THROW(rewrite_for_probe(kShader, ProbePoint{9, 3, "vec4(a)"}), ProbeRewriteError) << "a compound statement";
  EXPECT_THROW(rewrite_for_probe(kShader, ProbePoint{40, 1, "vec4(a)"}), ProbeRewriteError);
  EXPECT_THROW(rewrite_for_probe("float f() { return 1.0; }\n", ProbePoint{}), ProbeRewriteError) << "no main";
}

// ---- The whole command against llvmpipe -------------------------------

using testing_support::Outcome;

class FirstDivergenceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("glint_first_divergence_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
    write("plain.vert",
          "varying vec3 vPosition;\n"
          "void main() {\n"
          "  vPosition = position;\n"
          "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
          "}\n");
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = folder_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  Outcome diff(const std::string& fragment, const std::string& arguments) {
    return testing_support::run_command(testing_support::glint_command(
        "diff --vertex " + path("plain.vert") + " --fragment " + path(fragment) + " --size 64x64 --frames 1 " +
        arguments + " 2>/dev/null"));
  }

  // The JSON of `diff --first-divergence` on the fragment shader; null when it fails.
  json first_divergence_json(const std::string& fragment) {
    const Outcome run = diff(fragment, "--first-divergence --json");
    EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.output;
    const json parsed = json::parse(run.output, nullptr, false);
    return parsed.is_object() && parsed.contains("first_divergence") ? parsed["first_divergence"] : json();
  }

  fs::path folder_;
};

const char* const kMediumpShader =
    "varying vec3 vPosition;\n"
    "void main() {\n"
    "  float a = vPosition.x * 0.25 + 0.5;\n"
    "  float b = a * 1.5;\n"
    "  mediump float c = b / 3.0 + 0.123456;\n"
    "  float d = c * 2.0;\n"
    "  gl_FragColor = vec4(a, b, d, 1.0);\n"
    "}\n";

// Measured: Mesa 22.3's llvmpipe evaluates `c * 2.0` with the mediump
// operand in binary16 (d = 0.62939453125 where glint's fp32 gives
// 0.629543662), a precision-dependent value GLSL ES 1.00 §4.5.2 allows.
void expect_mediump_divergence(const json& divergence) {
  ASSERT_EQ(divergence["status"], "found") << divergence.dump(2);
  EXPECT_EQ(divergence["statement"]["name"], "d");
  EXPECT_EQ(divergence["statement"]["line"], 6);
  EXPECT_EQ(divergence["statement"]["column"], 9);
  EXPECT_EQ(divergence["statement"]["source_line"], "  float d = c * 2.0;");
  const float ours = divergence["statement"]["glint"][0], theirs = divergence["statement"]["driver"][0];
  EXPECT_GT(std::fabs(ours - theirs), 1e-5f);
  EXPECT_LT(std::fabs(ours - theirs), 1e-3f) << "binary16 rounding, not a different value";
  EXPECT_EQ(divergence["previous_agreeing"]["name"], "c");
  EXPECT_EQ(divergence["previous_agreeing"]["line"], 5);
  EXPECT_EQ(divergence["statements"].get<int>(), 5);
  for (const json& input : divergence["inputs"]) EXPECT_TRUE(input["agrees"].get<bool>()) << input.dump();
}

TEST_F(FirstDivergenceCli, FindsWhereLlvmpipeRoundsMediumpToHalf) {
  write("mediump.frag", kMediumpShader);
  const Outcome run = diff("mediump.frag", "--first-divergence --json");
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.output;
  expect_mediump_divergence(json::parse(run.output).at("first_divergence"));
  const Outcome text = diff("mediump.frag", "--first-divergence");
  EXPECT_NE(text.output.find("  diverges at " + path("mediump.frag") + ":6:9: 'd' = glint"), std::string::npos)
      << text.output;
}

// The test hook: glint's traced re-run rounding mediump to binary16. glint's
// fp16 model also rounds the store into the mediump variable `c` (as a
// mobile GPU's half register does), which llvmpipe does not, so the search
// moves up to line 5 and finds glint's value to be the driver's, rounded.
TEST_F(FirstDivergenceCli, GlintRoundingMediumpMovesTheDivergenceToTheStore) {
  write("mediump.frag", kMediumpShader);
  const Outcome run = diff("mediump.frag", "--first-divergence --divergence-float-model mediump-fp16 --json");
  const json divergence = json::parse(run.output).at("first_divergence");
  ASSERT_EQ(divergence["status"], "found") << divergence.dump(2);
  EXPECT_EQ(divergence["statement"]["line"], 5);
  EXPECT_EQ(divergence["statement"]["name"], "c");
  const float ours = divergence["statement"]["glint"][0], theirs = divergence["statement"]["driver"][0];
  // binary16 has 11 significant bits: the rounding error is below 2^-11 relative.
  EXPECT_NE(ours, theirs);
  EXPECT_LT(std::fabs(ours - theirs), std::fabs(theirs) * 0x1p-11f);
  EXPECT_EQ(divergence["previous_agreeing"]["line"], 4);
}

// llvmpipe's binary16 product makes `d` differ; `e` and the values after
// it agree again, and `m` differs once more. The first value that differs is
// `d`, where a bisection from the end lands on `m`.
TEST_F(FirstDivergenceCli, ReportsTheFirstStatementThatDiffersNotALaterOne) {
  write("twice.frag",
        "varying vec3 vPosition;\n"
        "void main() {\n"
        "  float a = vPosition.x * 0.25 + 0.5;\n"
        "  mediump float c = a / 3.0 + 0.123456;\n"
        "  float d = c * 2.0;\n"
        "  float e = floor(d * 0.0);\n"
        "  float f = e + a;\n"
        "  float g = f * 1.5;\n"
        "  mediump float k = g / 3.0 + 0.1;\n"
        "  float m = k * 2.0;\n"
        "  gl_FragColor = vec4(d, m, f, 1.0);\n"
        "}\n");
  const json divergence = first_divergence_json("twice.frag");
  ASSERT_EQ(divergence["status"], "found") << divergence.dump(2);
  EXPECT_EQ(divergence["statement"]["name"], "d");
  EXPECT_EQ(divergence["statement"]["line"], 5);
  EXPECT_EQ(divergence["previous_agreeing"]["name"], "c");
  EXPECT_TRUE(divergence["exhaustive"].get<bool>());
}

// A statement the pixel runs three times differs only on its second run:
// the probe stores after that execution alone, so the first agrees and the
// second is reported as such.
TEST_F(FirstDivergenceCli, NamesTheExecutionOfAStatementInALoop) {
  write("loop.frag",
        "varying vec3 vPosition;\n"
        "void main() {\n"
        "  float s = vPosition.x * 0.25 + 0.5;\n"
        "  for (int i = 0; i < 3; i++) {\n"
        "    mediump float t = s / 3.0 + 0.123456;\n"
        "    s = i == 1 ? t * 2.0 : s + 0.25;\n"
        "  }\n"
        "  gl_FragColor = vec4(s, 0.0, 0.0, 1.0);\n"
        "}\n");
  const json divergence = first_divergence_json("loop.frag");
  ASSERT_EQ(divergence["status"], "found") << divergence.dump(2);
  EXPECT_EQ(divergence["statement"]["name"], "s");
  EXPECT_EQ(divergence["statement"]["line"], 6);
  EXPECT_EQ(divergence["statement"]["execution"], 2);
  EXPECT_EQ(divergence["statement"]["executions"], 3);
  EXPECT_EQ(divergence["previous_agreeing"]["name"], "t");
  EXPECT_EQ(divergence["previous_agreeing"]["execution"], 2);
  const Outcome text = diff("loop.frag", "--first-divergence");
  EXPECT_NE(text.output.find("(its 2nd of 3 executions)"), std::string::npos) << text.output;
}

TEST_F(FirstDivergenceCli, APixelGlintDoesNotShadeIsCoverage) {
  write("mediump.frag", kMediumpShader);
  const json divergence =
      json::parse(diff("mediump.frag", "--first-divergence --divergence-pixel 0,0 --json").output)
          .at("first_divergence");
  EXPECT_EQ(divergence["status"], "not_shaded");
  EXPECT_EQ(divergence["pixel"]["x"], 0);
}

TEST_F(FirstDivergenceCli, SaysSoWhenTheImagesAgree) {
  write("flat.frag",
        "varying vec3 vPosition;\n"
        "void main() {\n"
        "  vec3 colour = vec3(1.0, 0.0, 1.0);\n"
        "  gl_FragColor = vec4(colour, 1.0);\n"
        "}\n");
  const Outcome text = diff("flat.frag", "--first-divergence");
  EXPECT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("first divergence: the images agree: there is no divergence to follow"),
            std::string::npos)
      << text.output;
  const Outcome run = diff("flat.frag", "--first-divergence --json");
  EXPECT_EQ(run.exit_code, 0);
  const json output = json::parse(run.output);
  EXPECT_EQ(output["shading"]["max_difference"], 0);
  EXPECT_EQ(output["first_divergence"]["status"], "images_agree");
  // Without the flag the JSON has no such object.
  EXPECT_FALSE(json::parse(diff("flat.frag", "--json").output).contains("first_divergence"));
}

// ---- The EGL backend --------------------------------------------------

// llvmpipe through EGL's surfaceless platform draws what llvmpipe through
// OSMesa draws: the same driver, only a framebuffer object instead of
// OSMesa's buffer.
TEST_F(FirstDivergenceCli, EglDrawsTheLectureSceneAsOsmesaDoes) {
  const std::string osmesa = path("osmesa.png"), egl = path("egl.png");
  for (const auto& [driver, file] : {std::pair{std::string("llvmpipe"), osmesa}, std::pair{std::string("egl"), egl}}) {
    const Outcome run = testing_support::run_command(
        testing_support::glint_command("render --driver " + driver + " --size 200x150 -o " + file + " 2>&1"));
    ASSERT_EQ(run.exit_code, 0) << driver << ": " << run.output;
  }
  int width = 0, height = 0, egl_width = 0, egl_height = 0;
  const std::vector<uint8_t> first = read_png(osmesa, width, height);
  const std::vector<uint8_t> second = read_png(egl, egl_width, egl_height);
  ASSERT_EQ(width, 200);
  ASSERT_EQ(egl_width, width);
  ASSERT_EQ(egl_height, height);
  ASSERT_EQ(first.size(), second.size());
  // Measured: 2 of 30000 pixels differ by 1/255 (llvmpipe's RGBA8 framebuffer
  // object rounds a colour near a half level the other way).
  size_t differing = 0;
  int largest = 0;
  for (size_t i = 0; i < first.size(); i += 4) {
    int pixel = 0;
    for (int c = 0; c < 4; ++c) pixel = std::max(pixel, std::abs(int{first[i + c]} - int{second[i + c]}));
    differing += pixel > 0 ? 1 : 0;
    largest = std::max(largest, pixel);
  }
  EXPECT_LE(largest, 1);
  EXPECT_LE(differing, first.size() / 4 / 1000) << "more than 0.1% of the pixels differ";

  const Outcome diff = testing_support::run_command(
      testing_support::glint_command("diff --driver egl --size 200x150 --frames 1 --json 2>/dev/null"));
  ASSERT_EQ(diff.exit_code, 0) << diff.output;
  const json report = json::parse(diff.output);
  EXPECT_EQ(report["coverage"]["only_glint"], 0);
  EXPECT_EQ(report["coverage"]["only_reference"], 0);
  EXPECT_NE(report["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
  EXPECT_GT(report["vertices"][0]["vertices"].get<int>(), 0) << "transform feedback works through EGL too";
}

TEST_F(FirstDivergenceCli, EglFloatTargetFindsTheSameDivergence) {
  write("mediump.frag", kMediumpShader);
  const Outcome run = diff("mediump.frag", "--driver egl --first-divergence --json");
  expect_mediump_divergence(json::parse(run.output).at("first_divergence"));
}

}  // namespace
