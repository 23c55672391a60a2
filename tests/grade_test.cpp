// glint grade end to end: graded fixtures (a correct solution, the classic
// mistakes, messy and malformed submissions), batch mode, resuming, time limits.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frontend/frontend.h"
#include "tests/glint_process.h"
#include "tools/grade/assignment.h"
#include "tools/grade/function_check.h"

namespace fs = std::filesystem;
using glint::testing_support::glint_command;
using glint::testing_support::run_command;

namespace {

const std::string kAssignment = std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/assignment.toml";
const std::string kFixtures = std::string(GLINT_SOURCE_DIR) + "/tests/data/grade";

std::string fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(GLINT_BINARY_DIR) / "grade_test_output" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder.string();
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

// The test entry whose name holds all the given words.
const nlohmann::json& find_test(const nlohmann::json& results, const std::string& task, const std::string& check) {
  for (const nlohmann::json& test : results.at("tests")) {
    const std::string name = test.at("name").get<std::string>();
    if (name.find(task) != std::string::npos && name.find(check) != std::string::npos) return test;
  }
  static const nlohmann::json none = {{"name", "missing"}, {"score", -1}, {"max_score", -1}, {"output", ""}};
  ADD_FAILURE() << "no test '" << task << "' / '" << check << "'";
  return none;
}

double task_score(const nlohmann::json& results, const std::string& task) {
  double total = 0;
  for (const nlohmann::json& test : results.at("tests"))
    if (test.at("name").get<std::string>().find(task) != std::string::npos) total += test.at("score").get<double>();
  return total;
}

struct Graded {
  int exit_code = -1;
  nlohmann::json results;
  std::string folder;
};

Graded grade_one(const std::string& name, const std::string& submission, const std::string& assignment = kAssignment) {
  Graded graded;
  graded.folder = fresh_folder(name);
  graded.exit_code = run_command(glint_command("grade " + assignment + " " + submission + " --out " + graded.folder +
                                               " -q 2>&1")).exit_code;
  graded.results = read_json(graded.folder + "/results.json");
  return graded;
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

glint::ShaderSource fragment_source(const std::string& text) {
  glint::ShaderSource source;
  source.file = "student.frag";
  source.text = text;
  return source;
}

glint::MaterialOptions shader_material() {
  glint::MaterialOptions options;
  options.vertex_colors = true;
  return options;
}

const glint::FunctionDefinition* find_definition(const glint::FunctionListing& listing, const std::string& name,
                                                 size_t parameters) {
  for (const glint::FunctionDefinition& function : listing.functions)
    if (function.name == name && function.parameters.size() == parameters) return &function;
  return nullptr;
}

// A Phong shader a student might write: every piece of a definition where
// the regex over raw text did not look for it.
const char* const kAwkwardShader = R"(varying vec3 point_color;
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;
vec3 PhongReflection( vec3 C, vec3 L, vec3 N, vec3 V );
float Shine( const in float x ) /* the shininess */ { return pow( max( x, 0.0 ), 50.0 ); }
vec3
PhongReflection(
    vec3 C,   // colour
    vec3 L,
    vec3 N,
    vec3 V )  // 視線
// the body follows
{
    vec3 R = reflect( -L, N );
    float dd = max( dot( N, L ), 0.0 );
    return C * ( 0.3 + 0.5 * dd + 0.8 * Shine( dot( R, V ) ) * step( 0.0, dd ) );
}
vec3 PhongReflection( vec3 C, vec3 L, vec3 N )
{
    return PhongReflection( C, L, N, normalize( -point_position.xyz ) );
}
// void main() { gl_FragColor = vec4( 1.0 ); }
void /* entry */ main
( )
{
    vec3 L = normalize( light_position - point_position.xyz );
    gl_FragColor = vec4( PhongReflection( point_color, L, normalize( normal_vector ) ), 1.0 );
}
)";

}  // namespace

TEST(FunctionSignatures, FromTheAstWhateverTheLayout) {
  const glint::FunctionListing listing =
      glint::list_functions(fragment_source(kAwkwardShader), glint::Stage::Fragment, shader_material());
  ASSERT_TRUE(listing.error.empty()) << listing.error;
  // The prototype is no definition: four functions, each defined once.
  ASSERT_EQ(listing.functions.size(), 4u);

  const glint::FunctionDefinition* shine = find_definition(listing, "Shine", 1);
  ASSERT_NE(shine, nullptr);
  EXPECT_EQ(shine->return_type, "float");
  EXPECT_EQ(shine->parameters[0].qualifier, "const in");
  EXPECT_EQ(shine->parameters[0].type, "float");
  EXPECT_EQ(shine->signature(), "float Shine(const in float x)");
  EXPECT_EQ(shine->line, 6u);

  // Split over lines, with comments between ) and { and in the parameter list.
  const glint::FunctionDefinition* phong = find_definition(listing, "PhongReflection", 4);
  ASSERT_NE(phong, nullptr);
  EXPECT_EQ(phong->signature(), "vec3 PhongReflection(vec3 C, vec3 L, vec3 N, vec3 V)");
  EXPECT_EQ(phong->line, 8u);
  EXPECT_EQ(phong->first_line, 7u);
  EXPECT_EQ(phong->last_line, 18u);
  const std::string text = kAwkwardShader;
  EXPECT_EQ(text.substr(phong->begin, 4), "vec3");
  EXPECT_EQ(text.substr(phong->end - 1, 1), "}");
  EXPECT_EQ(text.substr(phong->name_offset, 15), "PhongReflection");
  bool calls_shine = false, calls_pow = false;
  for (const glint::FunctionCall& call : phong->calls) {
    calls_shine = calls_shine || (call.name == "Shine" && call.line == 17);
    calls_pow = calls_pow || call.name == "pow";
  }
  EXPECT_TRUE(calls_shine);
  EXPECT_FALSE(calls_pow) << "pow is Shine's call, not PhongReflection's";

  // The overload that computes V itself reads the varying (and Shine reads nothing).
  const glint::FunctionDefinition* overload = find_definition(listing, "PhongReflection", 3);
  ASSERT_NE(overload, nullptr);
  EXPECT_EQ(overload->line, 19u);
  ASSERT_EQ(overload->globals.size(), 1u);
  EXPECT_EQ(overload->globals[0].name, "point_position");
  EXPECT_EQ(overload->globals[0].storage, "varying");
  EXPECT_TRUE(shine->globals.empty());
}

TEST(FunctionSignatures, MainIsRenamedWhereGlslangSeesIt) {
  const glint::RenamedMain renamed =
      glint::rename_main(fragment_source(kAwkwardShader), glint::Stage::Fragment, shader_material(), "student_main");
  ASSERT_TRUE(renamed.error.empty()) << renamed.error;
  const std::string original = kAwkwardShader;
  // The commented-out main stays as it was; the real one is renamed; every line kept.
  EXPECT_NE(renamed.text.find("// void main() { gl_FragColor"), std::string::npos);
  EXPECT_NE(renamed.text.find("void /* entry */ student_main\n( )"), std::string::npos) << renamed.text;
  EXPECT_EQ(std::count(renamed.text.begin(), renamed.text.end(), '\n'),
            std::count(original.begin(), original.end(), '\n'));
  const glint::RenamedMain missing = glint::rename_main(fragment_source("float f() { return 1.0; }\n"),
                                                        glint::Stage::Fragment, shader_material(), "student_main");
  EXPECT_NE(missing.error.find("no main()"), std::string::npos) << missing.error;
}

TEST(FunctionSignatures, FunctionCheckCallsTheAwkwardDefinition) {
  glint::grade::Check check;
  check.name = "PhongReflection";
  check.function = "PhongReflection";
  check.return_type = "vec3";
  check.arguments = {{"vec3", "C", "color"}, {"vec3", "L", "direction"}, {"vec3", "N", "direction"},
                     {"vec3", "V", "direction"}};
  check.samples = 16;
  glint::ShaderPair pair;
  pair.vertex.file = "student.vert";
  pair.vertex.text =
      "varying vec3 point_color;\nvarying vec4 point_position;\nvarying vec3 normal_vector;\n"
      "void main() {\n  point_color = color;\n  point_position = modelViewMatrix * vec4(position, 1.0);\n"
      "  normal_vector = normalMatrix * normal;\n  gl_Position = projectionMatrix * point_position;\n}\n";
  pair.fragment = fragment_source(kAwkwardShader);
  const std::vector<glint::grade::FunctionSample> samples = glint::grade::function_samples(check);
  const glint::grade::FunctionRun run = glint::grade::run_function(pair, check, samples, 1'000'000);
  ASSERT_TRUE(run.ran) << run.failure;
  ASSERT_EQ(run.results.size(), samples.size());
  // Light and viewer along the normal, white: ka + kd + ks.
  EXPECT_NEAR(run.results[0][0], 0.3f + 0.5f + 0.8f, 1e-4f);
}

TEST(Grade, CorrectSolutionScoresFullMarks) {
  Graded graded = grade_one("correct", kFixtures + "/correct");
  const nlohmann::json& results = graded.results;
  EXPECT_EQ(results.at("max_score").get<double>(), 31.0);
  for (const nlohmann::json& test : results.at("tests")) {
    EXPECT_EQ(test.at("score"), test.at("max_score")) << test.at("name") << ": " << test.at("output");
    EXPECT_EQ(test.at("visibility"), "visible");
  }
  EXPECT_EQ(results.at("score").get<double>(), 31.0);
  EXPECT_EQ(graded.exit_code, 0);
  // The pairs were chosen by the lecture's ids from one page holding all five tasks.
  EXPECT_NE(results.at("output").get<std::string>().find("w06.html#phong.vert with w06.html#phong.frag"),
            std::string::npos)
      << results.at("output");
  EXPECT_TRUE(fs::exists(graded.folder + "/report.html"));
}

TEST(Grade, ClassicMistakesLosePointsWithTheReasonNamed) {
  Graded graded = grade_one("mistakes", kFixtures + "/mistakes");
  const nlohmann::json& results = graded.results;
  EXPECT_EQ(graded.exit_code, 1);

  // Task 1, normal in object space: right at frame 0 (no rotation yet), wrong later.
  EXPECT_EQ(find_test(results, "Task 1", "frame 0").at("score"), 2);
  const nlohmann::json& rotated = find_test(results, "Task 1", "light on the left");
  EXPECT_EQ(rotated.at("score"), 0);
  EXPECT_NE(rotated.at("output").get<std::string>().find("view space"), std::string::npos);
  EXPECT_EQ(find_test(results, "Task 1", "LambertianReflection").at("score"), 2);

  // Task 2, Gouraud instead of Phong: the per-fragment property fails.
  const nlohmann::json& per_fragment = find_test(results, "Task 2", "per fragment");
  EXPECT_EQ(per_fragment.at("score"), 0);
  EXPECT_NE(per_fragment.at("output").get<std::string>().find("per-vertex lighting"), std::string::npos);
  EXPECT_EQ(find_test(results, "Task 2", "PhongReflection").at("score"), 2);

  // Task 3, the interpolated normal not normalized: the image is off, the function is right.
  const nlohmann::json& coarse = find_test(results, "Task 3", "coarse sphere");
  EXPECT_EQ(coarse.at("score"), 0);
  EXPECT_NE(coarse.at("output").get<std::string>().find("normalize the interpolated normal"), std::string::npos);
  EXPECT_EQ(find_test(results, "Task 3", "BlinnPhongReflection").at("score"), 2);

  // Task 4, a compile error: every check 0, the diagnostic once, on the student's own line.
  EXPECT_EQ(task_score(results, "Task 4"), 0);
  const std::string compile_output = find_test(results, "Task 4", "compile").at("output").get<std::string>();
  EXPECT_NE(compile_output.find("w06.html:138:18"), std::string::npos) << compile_output;
  for (const nlohmann::json& test : results.at("tests"))
    if (contains(test.at("name").get<std::string>(), "Task 4") && !contains(test.at("name").get<std::string>(), "compile"))
      EXPECT_EQ(test.at("output").get<std::string>(),
                "not graded: the shaders do not compile in a browser (the errors are under 'shaders compile')");

  // Task 5, a while loop: WebGL 1 refuses it, so it does not compile.
  const std::string loop_output = find_test(results, "Task 5", "compile").at("output").get<std::string>();
  EXPECT_TRUE(contains(loop_output, "w06.html:177:5: error: while loops are not allowed in WebGL 1")) << loop_output;
  EXPECT_EQ(task_score(results, "Task 5"), 0);

  const double score = results.at("score").get<double>();
  EXPECT_LT(score, 24.0);
  EXPECT_GT(score, 8.0);
  // Failed image checks come with the student's image, the reference and a heat map.
  std::ifstream report(graded.folder + "/report.html");
  const std::string html((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("_difference.png"), std::string::npos);
  EXPECT_TRUE(fs::exists(graded.folder + "/images"));
}

TEST(Grade, MessySubmissionIsFound) {
  Graded graded = grade_one("messy", kFixtures + "/messy/student_042");
  const nlohmann::json& results = graded.results;
  const std::string notes = results.at("output").get<std::string>();
  // An id with a typo, template strings in a .js file, separate files; the __MACOSX copy ignored.
  EXPECT_NE(notes.find("task1/index.html#gourand.vert"), std::string::npos) << notes;
  EXPECT_NE(notes.find("task2/main.js#phongVertexShader"), std::string::npos) << notes;
  EXPECT_NE(notes.find("task3/blinn.frag"), std::string::npos) << notes;
  EXPECT_EQ(notes.find("__MACOSX"), std::string::npos) << notes;
  EXPECT_EQ(task_score(results, "Task 1"), 7);
  EXPECT_EQ(task_score(results, "Task 2"), 9);
  EXPECT_EQ(task_score(results, "Task 3"), 7);
  EXPECT_EQ(task_score(results, "Task 4"), 0);
  // No pair is no compile error, and the other checks say why they did not run.
  const std::string missing = find_test(results, "Task 4", "compile").at("output").get<std::string>();
  EXPECT_TRUE(contains(missing, "no shader pair")) << missing;
  EXPECT_FALSE(contains(missing, "compile errors")) << missing;
  EXPECT_EQ(find_test(results, "Task 4", "image, frame 120").at("output"), "not graded: no shader pair was found for this task");
  EXPECT_NE(notes.find("each hold one stage"), std::string::npos) << notes;
}

TEST(Grade, WebGLInvalidLoopsFailCompiles) {
  const std::string folder = fresh_folder("webgl_loops");
  // Compiles as GLSL ES 1.00, but WebGL 1 wants a constant loop bound (Appendix A §4).
  const std::string page =
      "<script type=\"x-shader/x-vertex\" id=\"phong.vert\">\nvarying vec3 n;\nvoid main() {\n"
      "  n = normalMatrix * normal;\n  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n}\n"
      "</script>\n<script type=\"x-shader/x-fragment\" id=\"phong.frag\">\nvarying vec3 n;\nuniform int steps;\n"
      "void main() {\n  float sum = 0.0;\n  for (int i = 0; i < steps; i++) { sum += 0.1; }\n"
      "  gl_FragColor = vec4(normalize(n) * sum, 1.0);\n}\n</script>\n";
  write_text(fs::path(folder) / "student" / "task2.html", page);
  Graded graded = grade_one("webgl_loops_out", folder + "/student");
  const nlohmann::json& compiles = find_test(graded.results, "Task 2", "compile");
  EXPECT_EQ(compiles.at("score"), 0);
  EXPECT_TRUE(contains(compiles.at("output").get<std::string>(), "task2.html:13:3")) << compiles.at("output");
  EXPECT_TRUE(contains(compiles.at("output").get<std::string>(), "[webgl-loop-form]")) << compiles.at("output");
  EXPECT_EQ(task_score(graded.results, "Task 2"), 0);
}

TEST(Grade, APairComesFromOnePageAndEarnsPointsInOneTask) {
  const std::string folder = fresh_folder("pairs");
  const std::string vertex = "varying vec3 point_color;\nvoid main() { point_color = color; "
                             "gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }\n";
  const std::string fragment = "varying vec3 point_color;\nvoid main() { gl_FragColor = vec4(point_color, 1.0); }\n";
  auto block = [](const char* stage, const char* id, const std::string& text) {
    return std::string("<script type=\"x-shader/x-") + stage + "\" id=\"" + id + "\">\n" + text + "</script>\n";
  };
  // The lecture's Task 2 ids, but on two pages that each hold a pair of their own.
  write_text(fs::path(folder) / "student" / "a.html", block("vertex", "phong.vert", vertex) + block("fragment", "test.frag", fragment));
  write_text(fs::path(folder) / "student" / "b.html", block("vertex", "gouraud.vert", vertex) + block("fragment", "phong.frag", fragment));
  Graded graded = grade_one("pairs_out", folder + "/student");
  const std::string notes = graded.results.at("output").get<std::string>();
  EXPECT_FALSE(contains(notes, "a.html#phong.vert with b.html#phong.frag")) << notes;
  EXPECT_TRUE(contains(notes, "Task 2: Phong shading: graded b.html#gouraud.vert with b.html#phong.frag")) << notes;
  // The one Gouraud pair is graded as Task 2 (where its ids fit) and nowhere else.
  EXPECT_TRUE(contains(notes, "Task 1: Gouraud shading: no shader pair found")) << notes;
}

TEST(Grade, MalformedPagesGradeWithoutCrashing) {
  for (const char* name : {"broken.html", "not_a_page.html", "empty_folder"}) {
    Graded graded = grade_one(std::string("malformed_") + name, kFixtures + "/malformed/" + name);
    EXPECT_EQ(graded.exit_code, 1) << name;
    EXPECT_EQ(graded.results.at("score").get<double>(), 0.0) << name;
    for (const nlohmann::json& test : graded.results.at("tests")) {
      EXPECT_EQ(test.at("score"), 0) << name;
      EXPECT_FALSE(test.at("output").get<std::string>().empty()) << name;
      EXPECT_EQ(test.at("output").get<std::string>().find("crashed"), std::string::npos) << name;
    }
  }
  Graded broken = grade_one("malformed_broken_again", kFixtures + "/malformed/broken.html");
  // The broken page's fragment shader pairs with the unclosed vertex one and fails to compile.
  EXPECT_NE(find_test(broken.results, "Task 2", "compile").at("output").get<std::string>().find("broken.html:"),
            std::string::npos);
}

TEST(Grade, BatchWritesSummaryAndResumes) {
  const std::string folder = fresh_folder("batch");
  const std::string submissions = kFixtures + "/correct " + kFixtures + "/mistakes " + kFixtures + "/malformed/broken.html";
  auto run = run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 --out " + folder + " 2>&1"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  std::ifstream csv(folder + "/summary.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "submission,score,max_score,task1,task2,task3,task4,task5,failed_checks");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].substr(0, 16), "correct,31,31,7,");
  EXPECT_EQ(read_json(folder + "/mistakes/results.json").at("score"),
            grade_one("mistakes_single", kFixtures + "/mistakes").results.at("score"));

  // A second run keeps finished results; --force grades again, to the same scores.
  const auto written = fs::last_write_time(folder + "/correct/results.json");
  run = run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 --out " + folder + " 2>&1"));
  EXPECT_EQ(fs::last_write_time(folder + "/correct/results.json"), written);
  const nlohmann::json before = read_json(folder + "/mistakes/results.json");
  run = run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 --force --out " + folder + " 2>&1"));
  EXPECT_NE(fs::last_write_time(folder + "/correct/results.json"), written);
  EXPECT_EQ(read_json(folder + "/mistakes/results.json"), before);
}

TEST(Grade, WallClockLimitStopsOneCheckAndTheRestStillRun) {
  Graded graded = grade_one("timeout", kFixtures + "/timeout/endless", kFixtures + "/timeout/assignment.toml");
  const nlohmann::json& image = find_test(graded.results, "Endless", "image");
  EXPECT_EQ(image.at("score"), 0);
  EXPECT_NE(image.at("output").get<std::string>().find("at most 2 s"), std::string::npos) << image.at("output");
  EXPECT_EQ(find_test(graded.results, "Endless", "Shade").at("score"), 1);
}

TEST(Grade, BadAssignmentIsAUsageError) {
  const std::string folder = fresh_folder("bad_assignment");
  const std::string bad = folder + "/bad.toml";
  std::ofstream(bad) << "name = \"x\"\n[references]\nr = { vertex = \"a.vert\", fragment = \"a.frag\" }\n"
                        "[[tasks]]\nreference = \"r\"\n[[tasks.checks]]\nname = \"c\"\nkind = \"colour\"\n";
  auto run = run_command(glint_command("grade " + bad + " " + kFixtures + "/correct --out " + folder + " 2>&1"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("tasks[0].checks[0].kind"), std::string::npos) << run.output;
  run = run_command(glint_command("grade " + kAssignment + " " + folder + "/no_such_folder --out " + folder + " 2>&1"));
  EXPECT_EQ(run.exit_code, 2);
}
