// glint check: planted defects found at their lines, clean shaders clean,
// the JSON form and exit codes, the stress sweep on a student's
// Cook-Torrance, and pruning that changes the work done.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frontend/frontend.h"
#include "frontend/static_checks.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "tests/glint_process.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {
namespace {

namespace fs = std::filesystem;
using testing_support::glint_command;
using testing_support::run_command;

const fs::path kData = fs::path(GLINT_SOURCE_DIR) / "tests" / "data" / "check";

struct Expectation {
  uint32_t line = 0;
  std::string kind;
};

// The kinds named after `marker` on each line of a file ("// expect: a b").
std::vector<Expectation> expectations(const fs::path& file, const std::string& marker) {
  std::vector<Expectation> found;
  std::ifstream in(file);
  std::string text;
  for (uint32_t line = 1; std::getline(in, text); ++line) {
    const size_t at = text.find(marker);
    if (at == std::string::npos) continue;
    std::istringstream kinds(text.substr(at + marker.size()));
    std::string kind;
    while (kinds >> kind) found.push_back({line, kind});
  }
  return found;
}

struct CheckRun {
  int exit_code = -1;
  nlohmann::json findings = nlohmann::json::array();
};

CheckRun run_check(const std::string& arguments) {
  const auto outcome = run_command(glint_command("check --json " + arguments) + " 2>/dev/null");
  CheckRun run;
  run.exit_code = outcome.exit_code;
  const nlohmann::json root = nlohmann::json::parse(outcome.output, nullptr, false);
  if (root.is_object() && root.contains("findings")) run.findings = root["findings"];
  return run;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool reported(const nlohmann::json& findings, const std::string& file, const Expectation& expected) {
  for (const nlohmann::json& finding : findings) {
    if (finding["kind"] == expected.kind && finding["line"] == expected.line &&
        ends_with(finding["file"].get<std::string>(), file)) {
      return true;
    }
  }
  return false;
}

std::string describe(const nlohmann::json& findings) {
  std::string text;
  for (const nlohmann::json& finding : findings) {
    text += "  " + finding["file"].get<std::string>() + ":" + std::to_string(finding["line"].get<int>()) + " " +
            finding["kind"].get<std::string>() + "\n";
  }
  return text;
}

// Every planted defect is reported at its line, with its kind; nothing is
// reported at an unmarked line of either shader, except NaN/Inf that an
// undefined operation produced further on, and what the draw says of the
// scene, which has no line (index_range.vert reads a uniform nobody sets).
TEST(CheckTest, PlantedDefectsAreReportedAtTheirLines) {
  int cases = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(kData)) {
    const fs::path path = entry.path();
    const std::string name = path.filename().string();
    if (name.rfind("base.", 0) == 0 || name == "cook_torrance.frag") continue;
    const bool vertex = path.extension() == ".vert";
    if (!vertex && path.extension() != ".frag") continue;
    const std::string vertex_file = vertex ? path.string() : (kData / "base.vert").string();
    const std::string fragment_file = vertex ? (kData / "base.frag").string() : path.string();
    const CheckRun run = run_check("--size 48x48 --vertex " + vertex_file + " --fragment " + fragment_file);
    const std::vector<Expectation> expected = expectations(path, "// expect:");
    ASSERT_FALSE(expected.empty()) << name << " has no expect annotation";
    for (const Expectation& expectation : expected) {
      EXPECT_TRUE(reported(run.findings, name, expectation))
          << name << ":" << expectation.line << " " << expectation.kind << " not reported; got:\n"
          << describe(run.findings);
    }
    for (const nlohmann::json& finding : run.findings) {
      const std::string file = finding["file"];
      const uint32_t line = finding["line"];
      const bool marked = ends_with(file, name) && std::any_of(expected.begin(), expected.end(), [&](const Expectation& e) {
                            return e.line == line;
                          });
      EXPECT_TRUE(marked || finding["kind"] == "nan-inf" || finding["kind"] == "draw")
          << name << ": unexpected finding " << file << ":" << line << " " << finding["kind"];
    }
    // Exit 1 exactly when some finding is an error; warnings alone exit 0.
    const bool any_error = std::any_of(run.findings.begin(), run.findings.end(),
                                       [](const nlohmann::json& finding) { return finding["severity"] == "error"; });
    EXPECT_EQ(run.exit_code, any_error ? 1 : 0) << name;
    ++cases;
  }
  EXPECT_GE(cases, 25);
}

// The samples and the lecture's own shaders are clean: no finding, exit 0.
TEST(CheckTest, CleanShadersHaveNoFindings) {
  const std::string samples = std::string(GLINT_SOURCE_DIR) + "/samples/";
  const std::vector<std::string> inputs = {
      "",  // the lecture's Task 1 hint, fixed
      samples + "w06_task1_gouraud.html#gouraud_lambert.vert,gouraud_lambert.frag",
      samples + "w06_task1_gouraud.html#gouraud_phong.vert,gouraud_phong.frag",
      samples + "w06_task2_phong.html#phong.vert,phong_lambert.frag",
      samples + "w06_task2_phong.html#phong.vert,phong_phong.frag",
      samples + "scenes/shapes_blinn_phong.json",
      "--vertex " + (kData / "base.vert").string() + " --fragment " + (kData / "base.frag").string(),
  };
  for (const std::string& input : inputs) {
    const CheckRun run = run_check("--size 96x96 " + input);
    EXPECT_EQ(run.exit_code, 0) << input;
    EXPECT_TRUE(run.findings.empty()) << input << ":\n" << describe(run.findings);
  }
}

// The JSON carries the documented fields, and counts and examples for dynamic findings.
TEST(CheckTest, JsonFieldsAndExitCodes) {
  const CheckRun run = run_check("--size 48x48 --vertex " + (kData / "base.vert").string() + " --fragment " +
                                 (kData / "pow_domain.frag").string());
  ASSERT_FALSE(run.findings.empty());
  const nlohmann::json& finding = run.findings[0];
  for (const char* field : {"kind", "severity", "file", "line", "column", "stage", "count", "example", "message"}) {
    EXPECT_TRUE(finding.contains(field)) << field;
  }
  EXPECT_EQ(finding["stage"], "fragment");
  EXPECT_GT(finding["count"].get<int>(), 0);
  EXPECT_NE(finding["example"].get<std::string>().find("pixel ("), std::string::npos);
  EXPECT_NE(finding["example"].get<std::string>().find("pow("), std::string::npos);

  // A warning alone exits 0, or 1 with --strict; bad usage exits 2.
  const std::string warning_only =
      "--size 32x32 --vertex " + (kData / "base.vert").string() + " --fragment " + (kData / "unused_uniform.frag").string();
  EXPECT_EQ(run_check(warning_only).exit_code, 0);
  EXPECT_EQ(run_check("--strict " + warning_only).exit_code, 1);
  EXPECT_EQ(run_check("--threshold -3").exit_code, 2);
  EXPECT_EQ(run_check("--vertex " + (kData / "base.vert").string()).exit_code, 2);
  EXPECT_EQ(run_check("no_such_page.html").exit_code, 2);

  const auto text = run_command(glint_command("check --size 48x48 --vertex " + (kData / "base.vert").string() +
                                              " --fragment " + (kData / "sqrt_domain.frag").string()));
  EXPECT_NE(text.output.find("sqrt_domain.frag:12:"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("[sqrt-domain]"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("hint:"), std::string::npos) << text.output;
}

// A raw fragment shader without a float precision is an error at the declaration.
TEST(CheckTest, MissingPrecisionInRawFragmentShader) {
  ShaderPair pair;
  pair.vertex.file = "raw.vert";
  pair.vertex.text = "attribute vec3 position;\nvoid main() { gl_Position = vec4(position, 1.0); }\n";
  pair.fragment.file = "raw.frag";
  pair.fragment.text = "void main()\n{\n    float level = 0.5;\n    gl_FragColor = vec4(level);\n}\n";
  MaterialOptions options;
  options.raw = true;
  const CompiledPair compiled = compile_pair(pair, options);
  const std::vector<StaticFinding> findings = check_static(pair, options, compiled);
  bool found = false;
  for (const StaticFinding& finding : findings) {
    if (finding.kind == "missing-precision" && finding.file == "raw.frag" && finding.line == 3) found = true;
  }
  EXPECT_TRUE(found);
}

// Several Appendix A violations in one shader are all reported (glslang stops at the first).
TEST(CheckTest, EveryWebGLViolationIsReported) {
  ShaderSource source;
  source.file = "limits.frag";
  source.text =
      "uniform int count;\n"
      "void main() {\n"
      "  float s = 0.0;\n"
      "  for (int i = 0; i < count; i++) { s += 1.0; }\n"
      "  while (s < 3.0) { s += 1.0; }\n"
      "  for (int j = 0; j < 4; j++) { s += 1.0; }\n"
      "  vec4 v = vec4(s);\n"
      "  gl_FragColor = vec4(v[count]);\n"
      "}\n";
  const std::vector<StaticFinding> findings = check_webgl_limitations(source, Stage::Fragment, MaterialOptions{});
  std::set<std::pair<uint32_t, std::string>> seen;
  for (const StaticFinding& finding : findings) seen.insert({finding.line, finding.kind});
  EXPECT_EQ(seen, (std::set<std::pair<uint32_t, std::string>>{
                      {4, "webgl-loop-form"}, {5, "webgl-while-loop"}, {8, "webgl-index"}}));
}

// --stress finds the student Cook-Torrance's instabilities at their lines,
// and explains an amplified departure with its lost digits.
// Points and lines are watched as triangles are: each stage's undefined
// operation is found, with the vertex or the pixel that shows it.
TEST(CheckTest, PointsAreCheckedInBothStages) {
  const CheckRun run = run_check("--size 48x48 " + (kData / "points_domain.json").string());
  EXPECT_EQ(run.exit_code, 1);
  bool vertex_sqrt = false, fragment_pow = false;
  for (const nlohmann::json& finding : run.findings) {
    const std::string example = finding.value("example", "");
    if (finding["kind"] == "sqrt-domain" && finding["stage"] == "vertex" && finding["line"] == 7)
      vertex_sqrt = example.find("vertex ") != std::string::npos;
    if (finding["kind"] == "pow-domain" && finding["stage"] == "fragment" && finding["line"] == 4)
      fragment_pow = example.find("pixel (") != std::string::npos;
  }
  EXPECT_TRUE(vertex_sqrt) << describe(run.findings);
  EXPECT_TRUE(fragment_pow) << describe(run.findings);
}

TEST(CheckTest, StressFindsCookTorranceInstabilities) {
  const fs::path shader = kData / "cook_torrance.frag";
  const auto outcome = run_command(glint_command("check --json --stress --stress-size 64x64 --size 32x32 --vertex " +
                                                 (kData / "base.vert").string() + " --fragment " + shader.string()) +
                                   " 2>/dev/null");
  const nlohmann::json root = nlohmann::json::parse(outcome.output, nullptr, false);
  ASSERT_TRUE(root.is_object()) << outcome.output;
  const nlohmann::json& findings = root["findings"];
  std::vector<Expectation> expected = expectations(shader, "// expect-stress:");
  ASSERT_FALSE(expected.empty());
  for (const Expectation& in_scene : expectations(shader, "// expect:")) expected.push_back(in_scene);
  for (const Expectation& expectation : expected) {
    EXPECT_TRUE(reported(findings, "cook_torrance.frag", expectation))
        << expectation.line << " " << expectation.kind << " not reported; got:\n"
        << describe(findings);
  }
  bool explained = false, named_case = false;
  for (const nlohmann::json& finding : findings) {
    named_case = named_case || finding.contains("case");
    if (finding["kind"] == "precision-loss" && finding["message"].get<std::string>().find("digits") != std::string::npos) {
      explained = true;
    }
  }
  EXPECT_TRUE(explained) << describe(findings);
  EXPECT_TRUE(named_case) << "stress findings name their case";
  EXPECT_EQ(outcome.exit_code, 1);
}

// One operation that several stress cases reach is one finding that lists
// them, not one finding per case.
TEST(CheckTest, AFindingOfSeveralStressCasesIsReportedOnceWithItsCases) {
  const CheckRun run = run_check("--stress " + std::string(GLINT_SOURCE_DIR) +
                                 "/samples/assignments/w06/reference.html#phong.vert,cook_torrance.frag");
  int normalize_findings = 0;
  for (const nlohmann::json& finding : run.findings) {
    if (finding["kind"] != "normalize-zero") continue;
    ++normalize_findings;
    const nlohmann::json cases = finding.value("cases", nlohmann::json::array());
    EXPECT_EQ(finding["case"], cases.empty() ? nlohmann::json() : cases[0]) << finding.dump();
    for (const char* expected : {"degenerate-triangles", "denormal-inputs"})
      EXPECT_NE(std::find(cases.begin(), cases.end(), expected), cases.end()) << expected << ": " << finding.dump();
  }
  EXPECT_EQ(normalize_findings, 1) << describe(run.findings);
}

// A stress finding names the command that opens its invocation in its case,
// and glint debug --stress CASE opens it there: the debugger stops at the
// finding's line in the pixel it names.
TEST(CheckTest, AStressFindingOpensInItsCase) {
  const std::string page =
      std::string(GLINT_SOURCE_DIR) + "/tests/data/stability/cook_torrance_unguarded.html#phong.vert,cook_torrance.frag";
  const CheckRun run = run_check("--stress " + page);
  std::string command, scenario, example;
  for (const nlohmann::json& finding : run.findings) {
    if (finding["kind"] != "near-singular" || finding["line"] != 47 || !finding.contains("command")) continue;
    command = finding["command"];
    scenario = finding["case"];
    example = finding["example"];
  }
  ASSERT_FALSE(command.empty()) << describe(run.findings);
  EXPECT_NE(command.find(" --stress " + scenario), std::string::npos) << command;
  EXPECT_NE(command.find(" --size 160x160"), std::string::npos) << command << ": the stress cases' size";
  ASSERT_EQ(command.rfind("glint debug ", 0), 0u) << command;
  // The example reads "pixel (X, Y): NUMERATOR / DIVISOR = QUOTIENT [case]": the debugger's ds is that quotient.
  const size_t equals = example.find(" = ");
  ASSERT_NE(equals, std::string::npos) << example;
  char quotient[32];
  std::snprintf(quotient, sizeof quotient, "%g", std::stod(example.substr(equals + 3)));
  const auto opened = run_command("printf 'break 47\\nrun\\nnext\\nprint ds\\nquit\\n' | " +
                                  glint_command(command.substr(std::string("glint ").size())) + " 2>&1");
  EXPECT_EQ(opened.exit_code, 0) << opened.output;
  EXPECT_NE(opened.output.find("Breakpoint 1, CookTorranceReflection"), std::string::npos) << opened.output;
  EXPECT_NE(opened.output.find(std::string("= ") + quotient + "\n"), std::string::npos)
      << "ds at the example's pixel is the example's quotient " << quotient << "\n" << opened.output;

  const auto unknown = run_command(glint_command("debug " + page + " --stress no-such-case --pixel 1,1 < /dev/null") +
                                   " 2>&1");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("grazing-view-lit"), std::string::npos) << "the cases are listed: " << unknown.output;
}

// --precision-report --stress measures fp16, fp32 and fp64 on every stress
// case too, with each mode's time.
TEST(CheckTest, PrecisionReportCoversEachStressCase) {
  const auto outcome = run_command(glint_command("check --json --precision-report --stress --stress-size 48x48 --size 32x32 " +
                                                 std::string(GLINT_SOURCE_DIR) +
                                                 "/samples/assignments/w06/reference.html#phong.vert,phong_phong.frag") +
                                   " 2>/dev/null");
  const nlohmann::json root = nlohmann::json::parse(outcome.output, nullptr, false);
  ASSERT_TRUE(root.is_object() && root["precision"].is_array()) << outcome.output;
  std::map<std::string, std::set<std::string>> models_by_case;
  for (const nlohmann::json& row : root["precision"]) {
    models_by_case[row.value("case", "")].insert(row["model"].get<std::string>());
    EXPECT_GE(row["milliseconds"].get<double>(), 0.0);
  }
  for (const char* name : {"", "light-grazing", "camera-orbit-80", "low-tessellation", "near-1e-7-far-1e7"}) {
    EXPECT_EQ(models_by_case[name], (std::set<std::string>{"fp64", "highp", "mediump"})) << "case '" << name << "'";
  }
}

// Every finding whose example is a pixel of the scene gives the command that
// opens it, in image coordinates, and that command reaches the very
// invocation: the same mesh and triangle, through the finding's line.
TEST(CheckTest, EachExamplePixelOpensTheFragmentTheFindingIsAbout) {
  int opened = 0;
  for (const char* shader : {"divide_zero.frag", "normalize_zero.frag", "pow_domain.frag", "cook_torrance.frag"}) {
    const std::string scene = "--size 64x48 --vertex " + (kData / "base.vert").string() + " --fragment " +
                              (kData / shader).string();
    const CheckRun run = run_check(scene);
    for (const nlohmann::json& finding : run.findings) {
      if (!finding.contains("pixel")) continue;
      ASSERT_TRUE(finding.contains("command")) << finding.dump();
      const std::string command = finding["command"];
      const std::string prefix = "glint debug ";
      ASSERT_EQ(command.rfind(prefix, 0), 0u) << command;
      const std::string pixel = std::to_string(finding["pixel"]["x"].get<int>()) + "," +
                                std::to_string(finding["pixel"]["y"].get<int>());
      EXPECT_NE(command.find("--pixel " + pixel), std::string::npos) << command;
      const auto traced = run_command(glint_command("trace " + command.substr(prefix.size()) + " --json") +
                                      " 2>/dev/null");
      ASSERT_EQ(traced.exit_code, 0) << command;
      const nlohmann::json trace = nlohmann::json::parse(traced.output, nullptr, false);
      ASSERT_TRUE(trace.is_object()) << traced.output;
      EXPECT_EQ(trace["triangle"], finding["triangle"]) << command;
      EXPECT_EQ(trace["mesh"], finding["mesh"]) << command;
      bool reaches_line = false;
      for (const nlohmann::json& step : trace["steps"]) reaches_line = reaches_line || step["line"] == finding["line"];
      EXPECT_TRUE(reaches_line) << command << " never reaches line " << finding["line"];
      ++opened;
    }
  }
  EXPECT_GE(opened, 4);
}

// Pruning is real: a varying the fragment shader stops reading is no longer
// interpolated, and --explain says so.
TEST(CheckTest, PruningChangesTheWorkDone) {
  const std::string vertex =
      "varying vec3 point_color;\nvarying vec3 normal_vector;\n"
      "void main() {\n  point_color = color;\n  normal_vector = normal;\n"
      "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n}\n";
  const std::string reads_both = "varying vec3 point_color;\nvarying vec3 normal_vector;\n"
                                 "void main() { gl_FragColor = vec4(point_color * normal_vector.z, 1.0); }\n";
  const std::string reads_one = "varying vec3 point_color;\nvarying vec3 normal_vector;\n"
                                "void main() { gl_FragColor = vec4(point_color, 1.0); }\n";
  RenderStatistics statistics[2];
  for (int i = 0; i < 2; ++i) {
    Scene scene = lecture_scene(0, vertex, i == 0 ? reads_both : reads_one);
    ShaderPair pair;
    pair.vertex.file = "v.vert";
    pair.vertex.text = vertex;
    pair.fragment.file = "f.frag";
    pair.fragment.text = i == 0 ? reads_both : reads_one;
    MaterialOptions options;
    options.vertex_colors = true;
    const CompiledPair compiled = compile_pair(pair, options);
    ASSERT_TRUE(compiled.ok());
    RenderOptions render_options;
    render_options.width = render_options.height = 48;
    const RenderResult result =
        render(scene, scene.cameras.front(), {MeshPrograms{&compiled.vertex, &compiled.fragment}}, render_options);
    statistics[i] = result.statistics;
  }
  ASSERT_GT(statistics[0].fragments_shaded, 0u);
  EXPECT_EQ(statistics[0].fragments_shaded, statistics[1].fragments_shaded);
  // Three of the six components per quad lane are no longer interpolated.
  EXPECT_EQ(statistics[1].varying_components_interpolated * 2, statistics[0].varying_components_interpolated);

  const fs::path folder = fs::path(GLINT_BINARY_DIR) / "check_test_data";
  fs::create_directories(folder);
  std::ofstream(folder / "pruned.vert") << vertex;
  std::ofstream(folder / "pruned.frag") << reads_one;
  const auto explained = run_command(glint_command("check --explain --json --size 32x32 --vertex " +
                                                   (folder / "pruned.vert").string() + " --fragment " +
                                                   (folder / "pruned.frag").string()));
  const nlohmann::json root = nlohmann::json::parse(explained.output, nullptr, false);
  ASSERT_TRUE(root.is_object()) << explained.output;
  const nlohmann::json& material = root["explain"]["materials"][0];
  EXPECT_EQ(material["varyings_not_interpolated"], nlohmann::json::array({"normal_vector"}));
  const nlohmann::json& attributes = material["attributes_not_generated"];
  EXPECT_NE(std::find(attributes.begin(), attributes.end(), "uv"), attributes.end());
  EXPECT_EQ(std::find(attributes.begin(), attributes.end(), "position"), attributes.end());
  EXPECT_EQ(root["explain"]["statistics"]["varying_components_interpolated"].get<uint64_t>() % 3, 0u);
}

// --precision-report prints one row per float model, measured against fp64.
TEST(CheckTest, PrecisionReportHasEveryModel) {
  const auto outcome = run_command(glint_command("check --json --precision-report --size 32x32") + " 2>/dev/null");
  const nlohmann::json root = nlohmann::json::parse(outcome.output, nullptr, false);
  ASSERT_TRUE(root.is_object()) << outcome.output;
  ASSERT_TRUE(root["precision"].is_array());
  std::set<std::string> models;
  for (const nlohmann::json& row : root["precision"]) {
    models.insert(row["model"]);
    EXPECT_GE(row["milliseconds"].get<double>(), 0.0);
    if (row["model"] == "fp64") {
      EXPECT_EQ(row["max_levels"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(models, (std::set<std::string>{"fp64", "highp", "mediump"}));
}

// Findings show their line with a caret under the column, as compile errors
// do, and the tally has one spelling.
TEST(CheckTest, FindingsShowTheirLineWithACaret) {
  const fs::path shader = kData / "sqrt_domain.frag";
  const auto text = run_command(glint_command("check --size 48x48 --vertex " + (kData / "base.vert").string() +
                                              " --fragment " + shader.string()) +
                                " 2>/dev/null");
  std::smatch where;
  ASSERT_TRUE(std::regex_search(text.output, where, std::regex(R"(sqrt_domain\.frag:12:(\d+): error: \[sqrt-domain\])")))
      << text.output;
  std::ifstream in(shader);
  std::string line;
  for (int number = 1; number <= 12; ++number) std::getline(in, line);
  const size_t column = std::stoul(where[1]);
  const size_t header_end = text.output.find('\n', where.position());
  ASSERT_NE(header_end, std::string::npos);
  EXPECT_EQ(text.output.substr(header_end + 1, line.size() + 1), line + "\n") << text.output;
  EXPECT_EQ(text.output.substr(header_end + 1 + line.size() + 1, column + 1), std::string(column - 1, ' ') + "^\n")
      << text.output;
  EXPECT_NE(text.output.find("\n1 error\n"), std::string::npos) << text.output;

  const auto clean = run_command(glint_command("check --size 32x32") + " 2>/dev/null");
  EXPECT_EQ(clean.output, "no findings\n");
  const auto two = run_command(glint_command("check --static-only --vertex " + (kData / "varying_unused.vert").string() +
                                             " --fragment " + (kData / "unused_uniform.frag").string()) +
                               " 2>/dev/null");
  EXPECT_NE(two.output.find("\n2 warnings\n"), std::string::npos) << two.output;
}

}  // namespace
}  // namespace glint
