// glint grade: the frontend's function signatures it relies on; end to end on
// graded fixtures (a correct solution, the classic mistakes, messy and
// malformed submissions) and on the labelled class in tests/data/grade/labelled;
// results that belong to one submission; batch mode, time limits, the class page.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frontend/frontend.h"
#include "tests/glint_process.h"
#include "tests/grade_files.h"
#include "tools/grade/accepted_set.h"
#include "tools/grade/assignment.h"
#include "tools/grade/fingerprint.h"
#include "tools/grade/function_check.h"
#include "tools/grade/function_listings.h"
#include "tools/grade/reflection_check.h"
#include "tools/grade/reflection_models.h"
#include "tools/grade/scene_probes.h"

namespace fs = std::filesystem;
using namespace glint::testing_support;

namespace {

std::string fresh_folder(const std::string& name) { return fresh_test_folder("grade_test_output", name); }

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
  std::string printed;
};

Graded grade_one(const std::string& name, const std::string& submission, const std::string& assignment = kAssignment) {
  Graded graded;
  graded.folder = fresh_folder(name);
  graded.exit_code = run_command(glint_command("grade " + assignment + " " + submission + " --out " + graded.folder +
                                               " -q 2>&1")).exit_code;
  graded.results = read_json(graded.folder + "/results.json");
  return graded;
}

// Grades into an existing folder (the stale-result cases), keeping what it printed.
Graded grade_into(const std::string& folder, const std::string& submission) {
  Graded graded;
  graded.folder = folder;
  auto run = run_command(glint_command("grade " + kAssignment + " " + submission + " --out " + folder + " 2>&1"));
  graded.exit_code = run.exit_code;
  graded.printed = run.output;
  graded.results = read_json(folder + "/results.json");
  return graded;
}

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

// The fingerprint is of the build ID the linker wrote, found here in the
// file's bytes (a note: name size 4, type NT_GNU_BUILD_ID, "GNU") rather
// than through the mapped program headers the fingerprint reads.
TEST(Fingerprint, ProgramFingerprintIsOfTheExecutablesBuildId) {
  using glint::grade::executable_build_id;
  using glint::grade::hash_bytes;
  using glint::grade::hex_hash;
  using glint::grade::kHashSeed;
  const std::string bytes = glint::grade::read_file_bytes("/proc/self/exe");
  const std::string marker("\x04\0\0\0", 4);
  const std::string type_and_name("\x03\0\0\0GNU\0", 8);
  std::string id_in_file;
  for (size_t at = bytes.find(type_and_name); at != std::string::npos; at = bytes.find(type_and_name, at + 1)) {
    if (at < 8 || bytes.compare(at - 8, 4, marker) != 0) continue;
    const size_t size = static_cast<unsigned char>(bytes[at - 4]);
    id_in_file = bytes.substr(at + 8, size);
    break;
  }
  ASSERT_EQ(id_in_file.size(), 20u) << "the test program has no GNU build ID note";
  EXPECT_EQ(executable_build_id(), id_in_file);
  EXPECT_EQ(glint::grade::program_fingerprint(), hex_hash(hash_bytes(kHashSeed, "build-id:" + id_in_file)));
  EXPECT_NE(glint::grade::program_fingerprint(), hex_hash(hash_bytes(kHashSeed, bytes)));
}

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
  const glint::grade::GenericRun run = glint::grade::run_function(pair, check, samples, 1'000'000);
  ASSERT_TRUE(run.ran) << run.failure;
  ASSERT_EQ(run.results.size(), samples.size());
  // Light and viewer along the normal, white: ka + kd + ks.
  EXPECT_NEAR(run.results[0][0], 0.3f + 0.5f + 0.8f, 1e-4f);
}

TEST(FunctionSignatures, FunctionsThatComputeVInsideGetConsistentInputs) {
  // V from the varying, from a camera uniform, and from three.js's cameraPosition: with the
  // inputs set from one point, each is the V the check passes, never a normalize of zeros.
  for (const char* view : {"normalize( -point_position.xyz )", "normalize( camera_position - point_position.xyz )",
                           "normalize( cameraPosition - point_position.xyz )"}) {
    glint::ShaderPair pair;
    pair.vertex.file = "student.vert";
    pair.vertex.text =
        "varying vec3 point_color;\nvarying vec4 point_position;\nvarying vec3 normal_vector;\n"
        "void main() {\n  point_color = color;\n  point_position = modelViewMatrix * vec4(position, 1.0);\n"
        "  normal_vector = normalMatrix * normal;\n  gl_Position = projectionMatrix * point_position;\n}\n";
    pair.fragment = fragment_source(std::string("varying vec3 point_color;\nvarying vec4 point_position;\n"
                                                "varying vec3 normal_vector;\nuniform vec3 light_position;\n"
                                                "uniform vec3 camera_position;\n"
                                                "vec3 PhongReflection( vec3 C, vec3 L, vec3 N ) {\n"
                                                "  vec3 V = ") + view + ";\n"
                                    "  vec3 R = reflect( -L, N );\n  float dd = max( dot( N, L ), 0.0 );\n"
                                    "  float ds = pow( max( dot( R, V ), 0.0 ), 50.0 );\n"
                                    "  if ( dd <= 0.0 ) ds = 0.0;\n  return C * ( 0.3 + 0.5 * dd + 0.8 * ds );\n}\n"
                                    "void main() {\n  vec3 L = normalize( light_position - point_position.xyz );\n"
                                    "  gl_FragColor = vec4( PhongReflection( point_color, L, normalize( normal_vector ) ), 1.0 );\n}\n");
    const glint::grade::ReflectionFunction function = glint::grade::find_reflection_function(pair, {"PhongReflection"});
    ASSERT_TRUE(function.found) << function.failure;
    EXPECT_EQ(function.call_line, 16u);
    const std::vector<glint::grade::ShadingPoint> points = glint::grade::shading_points(64, 7);
    const glint::grade::FunctionRun run = glint::grade::run_reflection_function(pair, function, points, 1'000'000);
    ASSERT_TRUE(run.ran) << run.failure;
    const glint::grade::ReflectionVariant phong = glint::grade::accepted_variants("phong").front();
    double worst = 0;
    for (size_t p = 0; p < points.size(); ++p) {
      const glm::dvec3 expected = glint::grade::evaluate(phong, {0.3, 0.5, 0.8, 50, 0}, points[p]);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(run.results[p][c] - expected[c]));
    }
    EXPECT_LT(worst, 1e-4) << view;
  }
}

TEST(FunctionSignatures, NaNIsNamedWhereItComesFrom) {
  const glint::grade::Assignment assignment = glint::grade::load_assignment(kAssignment);
  glint::ShaderPair pair;
  pair.vertex.file = "student.vert";
  pair.vertex.text = "varying vec3 n;\nvoid main() { n = normal; gl_Position = vec4(position, 1.0); }\n";
  pair.fragment = fragment_source(
      "varying vec3 n;\nvec3 PhongReflection( vec3 C, vec3 L, vec3 N, vec3 V ) {\n"
      "  vec3 R = reflect( -L, N );\n"
      "  float ds = pow( dot( R, V ), 50.0 );\n"
      "  return C * ( 0.3 + 0.5 * max( dot( N, L ), 0.0 ) + 0.8 * ds );\n}\n"
      "void main() { gl_FragColor = vec4( PhongReflection( vec3(1.0), n, n, n ), 1.0 ); }\n");
  const glint::grade::ReflectionAnalysis analysis =
      glint::grade::analyse_reflection(pair, assignment.tasks[1], 2e-3, 1'000'000);
  ASSERT_TRUE(analysis.ran) << analysis.failure;
  const glint::grade::Verdict verdict = glint::grade::judge_reflection(analysis, assignment.tasks[1]);
  EXPECT_FALSE(verdict.passed);
  // pow of a negative R·V: said as glint check says it, with the student's line; never "-nan".
  EXPECT_TRUE(contains(verdict.text, "returns NaN or Inf")) << verdict.text;
  EXPECT_TRUE(contains(verdict.text, "student.frag:4:")) << verdict.text;
  EXPECT_TRUE(contains(verdict.text, "[pow-domain]")) << verdict.text;
  EXPECT_FALSE(contains(verdict.text, "-nan")) << verdict.text;
  EXPECT_FALSE(contains(verdict.text, "nan,")) << verdict.text;
}

TEST(CallCapture, EachInvocationKeepsItsOwnValuesAndAMissingVariableShiftsNoOther) {
  // Keys come in the order the batches ran, not sorted; a variable the
  // program lacks takes no room, so the one after it is read where it is.
  glint::grade::CallCapture capture;
  capture.names = {"N", "missing", "L"};
  capture.sizes = {3, 0, 3};
  capture.values.set_stride(6);
  const uint32_t keys[] = {25599, 7, 160};
  for (uint32_t key : keys) {
    float* values = capture.values.add(key);
    for (int i = 0; i < 6; ++i) values[i] = float(key) + 0.25f * float(i);
  }
  EXPECT_EQ(capture.values.keys(), (std::vector<uint32_t>{7, 160, 25599}));
  EXPECT_FALSE(capture.values.contains(8));
  EXPECT_EQ(capture.values.find(8), nullptr);
  EXPECT_EQ(capture.values.find(1u << 20), nullptr);
  for (uint32_t key : keys) {
    const float* values = capture.values.find(key);
    ASSERT_NE(values, nullptr);
    EXPECT_EQ(capture.find(values, "missing"), nullptr);
    EXPECT_EQ(capture.find(values, "nothing"), nullptr);
    EXPECT_EQ(capture.find(values, "N")[0], float(key));
    EXPECT_EQ(capture.find(values, "L")[0], float(key) + 0.75f);
    EXPECT_EQ(capture.find(values, "L")[2], float(key) + 1.25f);
  }
}

TEST(FunctionListings, AKeptListingIsTheOneItsOwnSourceGives) {
  // Kept by everything the listing depends on: the same text at another
  // line, in the other stage or with other options is listed afresh.
  glint::ShaderSource source;
  source.file = "task2.html";
  source.text = "precision mediump float;\nvec3 Shade(vec3 N) { return N; }\nvoid main() { gl_FragColor = vec4(Shade(vec3(1.0)), 1.0); }\n";
  source.first_line = 10;
  glint::MaterialOptions options;
  options.vertex_colors = true;
  auto lines = [](const glint::FunctionListing& listing) {
    std::vector<uint32_t> found;
    for (const glint::FunctionDefinition& function : listing.functions) found.push_back(function.line);
    return found;
  };
  const glint::FunctionListing direct = glint::list_functions(source, glint::Stage::Fragment, options);
  ASSERT_EQ(lines(direct), (std::vector<uint32_t>{11, 12}));
  EXPECT_EQ(lines(glint::grade::listed_functions(source, glint::Stage::Fragment, options)), lines(direct));
  EXPECT_EQ(lines(glint::grade::listed_functions(source, glint::Stage::Fragment, options)), lines(direct));
  glint::ShaderSource moved = source;
  moved.first_line = 40;
  EXPECT_EQ(lines(glint::grade::listed_functions(moved, glint::Stage::Fragment, options)),
            (std::vector<uint32_t>{41, 42}));
  glint::ShaderSource renamed = source;
  renamed.text.replace(renamed.text.find("Shade("), 6, "Light(");
  renamed.text.replace(renamed.text.find("Shade("), 6, "Light(");
  const glint::FunctionListing other = glint::grade::listed_functions(renamed, glint::Stage::Fragment, options);
  ASSERT_EQ(other.functions.size(), 2u);
  EXPECT_EQ(other.functions[0].name, "Light");
  // As a vertex shader gl_FragColor is no variable: the listing says the stage does not compile.
  EXPECT_TRUE(glint::grade::listed_functions(source, glint::Stage::Fragment, options).error.empty());
  EXPECT_FALSE(glint::grade::listed_functions(source, glint::Stage::Vertex, options).error.empty());
}

TEST(LeastSquares, TheFixedAndVaryingPartsSumAsAddChannelsDoes) {
  // A search over n adds the constant and diffuse features once and the
  // specular ones per value: the solution and residual are the same, bit for bit.
  auto solve_both_ways = [](auto unknowns_constant) {
    constexpr size_t kUnknowns = decltype(unknowns_constant)::value;
    glint::grade::LeastSquares whole(kUnknowns), fixed(kUnknowns);
    std::vector<std::array<double, 7>> rows;
    uint64_t state = 12345;
    auto next = [&] {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return double(state >> 11) / double(1ull << 53);
    };
    for (int r = 0; r < 500; ++r) {
      const double d = next(), x = std::pow(next(), 1.0 + 60.0 * next()), y = 0.3 * x + 0.01 * next();
      const double colour = next() + 0.3;
      const double target = colour * (0.2 + 0.5 * d + 0.8 * x + 0.1 * y) + 0.01 * (next() - 0.5);
      rows.push_back({1.0, d, x, y, colour * colour, colour * target, target * target});
    }
    for (const auto& row : rows) {
      whole.add_channels<kUnknowns>(row.data(), row[4], row[5], row[6]);
      fixed.add_fixed_channels<kUnknowns, 2>(row.data(), row[4], row[5], row[6]);
    }
    glint::grade::LeastSquares trial = fixed;
    for (const auto& row : rows) trial.add_varying_channels<kUnknowns, 2>(row.data(), row[4], row[5]);
    double whole_residual = -1, split_residual = -2;
    const std::vector<double> expected = whole.solve_nonnegative(whole_residual);
    const std::vector<double> split = trial.solve_nonnegative(split_residual);
    EXPECT_EQ(split, expected) << kUnknowns;
    EXPECT_EQ(split_residual, whole_residual) << kUnknowns;
    // The fixed part alone is not the whole: the varying entries matter.
    double fixed_residual = -3;
    EXPECT_NE(fixed.solve_nonnegative(fixed_residual), expected) << kUnknowns;
  };
  solve_both_ways(std::integral_constant<size_t, 3>{});
  solve_both_ways(std::integral_constant<size_t, 4>{});
}

TEST(Fingerprint, AFileIsReadWholeAndAProcFileToo) {
  const std::string folder = fresh_folder("read_file_bytes");
  const std::string path = folder + "/bytes.bin";
  std::string written;
  for (int i = 0; i < 300000; ++i) written += static_cast<char>((i * 7919) & 0xff);
  std::ofstream(path, std::ios::binary) << written;
  EXPECT_EQ(glint::grade::read_file_bytes(path), written);
  std::ofstream(path, std::ios::binary | std::ios::trunc);
  EXPECT_EQ(glint::grade::read_file_bytes(path), "");
  EXPECT_EQ(glint::grade::read_file_bytes(folder + "/missing"), "");
  // /proc files report no size, yet have bytes.
  const std::string status = glint::grade::read_file_bytes("/proc/self/status");
  EXPECT_NE(status.find("VmPeak:"), std::string::npos) << status.size();
}

// The shininess search steps each point's power along its grid by products
// rather than pow; the fit still lands on the shininess that drew the
// outputs, on the grid, between its points and on its coarse tail, for a
// highlight cut where N·L <= 0 and one that is not.
TEST(ReflectionFit, ShininessIsFoundOnAndBetweenTheGridsPoints) {
  std::vector<glint::grade::ShadingPoint> points;
  for (int i = 0; i < 400; ++i) {
    glint::grade::ShadingPoint point;
    const double a = 0.05 + 0.0037 * i, b = 0.3 * std::sin(0.71 * i);
    point.N = glm::normalize(glm::dvec3(std::sin(a) * std::cos(b), std::sin(b), std::cos(a)));
    point.L = glm::normalize(glm::dvec3(0.3, 0.5 * std::cos(0.13 * i), 1.0));
    point.V = glm::normalize(glm::dvec3(-0.2, 0.1, 1.0));
    point.C = glm::dvec3(0.9, 0.6, 0.3);
    points.push_back(point);
  }
  for (const glint::grade::ReflectionVariant& variant : glint::grade::reflection_variants()) {
    if (variant.model != "phong" && variant.model != "blinn_phong") continue;
    for (double n : {1.0, 7.0, 83.4, 200.0, 455.0}) {
      const glint::grade::Coefficients given{0.1, 0.5, 0.6, n, 0};
      std::vector<glm::dvec3> outputs;
      for (const glint::grade::ShadingPoint& point : points) outputs.push_back(glint::grade::evaluate(variant, given, point));
      const std::vector<glint::grade::VariantFit> fits = glint::grade::fit_variants({variant}, points, outputs, 1e-6);
      ASSERT_EQ(fits.size(), 1u);
      EXPECT_EQ(fits[0].wrong, 0u) << variant.description << " at n " << n;
      // (N·R)^1 is N·L, and H·V barely changes over these points, so only
      // R·V and N·H pin n and ks down.
      if (variant.specular != glint::grade::SpecularTerm::RdotV && variant.specular != glint::grade::SpecularTerm::NdotH)
        continue;
      EXPECT_NEAR(fits[0].coefficients.n, n, 1e-3 * n) << variant.description;
      EXPECT_NEAR(fits[0].coefficients.ks, 0.6, 1e-3) << variant.description << " at n " << n;
    }
  }
}

TEST(AcceptedSet, CoefficientsAreFittedToAnImage) {
  // Without a function of the student's, the coefficients come from the image: an answer
  // drawn with coefficients of its own gives them back.
  const glint::grade::Assignment assignment = glint::grade::load_assignment(kAssignment);
  glint::grade::AcceptedDrawer drawer(assignment);
  struct Case {
    const char* model;
    bool per_vertex;
    glint::grade::Coefficients coefficients;
  };
  for (const Case& given : {Case{"phong", false, {0.2, 0.6, 0.7, 30, 0}}, Case{"blinn_phong", true, {0.25, 0.55, 0.9, 40, 0}},
                            Case{"cook_torrance", false, {0.3, 0.5, 0.8, 0.3, 0.8}}}) {
    glint::grade::AcceptedAnswer drawn;
    drawn.model = given.model;
    drawn.per_vertex = given.per_vertex;
    drawn.camera_view = true;
    drawn.coefficients = given.coefficients;
    const glint::Framebuffer image = *drawer.frame(drawn, "lecture");
    glint::grade::AcceptedAnswer fitted = drawn;
    fitted.coefficients = {};
    ASSERT_TRUE(glint::grade::fit_to_image(drawer, image, "lecture", fitted)) << given.model;
    EXPECT_NEAR(fitted.coefficients.ka, given.coefficients.ka, 0.01) << given.model;
    EXPECT_NEAR(fitted.coefficients.kd, given.coefficients.kd, 0.01) << given.model;
    EXPECT_NEAR(fitted.coefficients.ks, given.coefficients.ks, 0.05 * given.coefficients.ks) << given.model;
    EXPECT_NEAR(fitted.coefficients.n, given.coefficients.n, 0.05 * given.coefficients.n) << given.model;
  }
}

TEST(AcceptedSet, ToonBandsAreJudgedFromAnImage) {
  const glint::grade::Assignment assignment = glint::grade::load_assignment(kAssignment);
  glint::grade::AcceptedDrawer drawer(assignment);
  glint::grade::AcceptedAnswer toon, lambert;
  toon.model = "toon";
  lambert.model = "lambert";
  lambert.coefficients = {0.3, 0.7, 0, 0, 0};
  const glint::grade::AcceptedDrawer::SharedFrame terms = drawer.terms(lambert, "lecture");
  const glint::grade::Verdict banded = glint::grade::judge_toon_image(*drawer.frame(toon, "lecture"), *terms);
  EXPECT_EQ(banded.fraction, 1.0) << banded.text;
  const glint::grade::Verdict smooth = glint::grade::judge_toon_image(*drawer.frame(lambert, "lecture"), *terms);
  EXPECT_EQ(smooth.fraction, 0.0) << smooth.text;
  EXPECT_TRUE(contains(smooth.text, "a continuous gradient")) << smooth.text;
}

TEST(AcceptedSet, TheKeptAcceptedCompileIsOfTheFilesAsTheyAreNow) {
  // A spawner compiles the accepted pair before its children fork; a child
  // reads the page again and compiles what it holds now, not what was kept.
  const std::string folder = fresh_folder("accepted_kept");
  std::filesystem::copy(std::filesystem::path(kAssignment).parent_path(), folder,
                        std::filesystem::copy_options::recursive);
  const std::string page = folder + "/reference.html";
  const std::string original = read_text(page);
  const glint::grade::Assignment assignment = glint::grade::load_assignment(folder + "/assignment.toml");
  ASSERT_NO_THROW(glint::grade::compile_accepted(assignment));
  std::string broken = original;
  const size_t main_at = broken.find("void main()", broken.find("id=\"accepted.frag\""));
  ASSERT_NE(main_at, std::string::npos);
  broken.replace(main_at, 11, "void main(");
  write_text(page, broken);
  try {
    glint::grade::compile_accepted(assignment);
    ADD_FAILURE() << "the kept compile of the page before its change was used";
  } catch (const glint::grade::AssignmentError& error) {
    EXPECT_TRUE(contains(error.what(), "the accepted pair does not compile")) << error.what();
  }
  write_text(page, original);
  EXPECT_NO_THROW(glint::grade::compile_accepted(assignment));
}

TEST(AcceptedSet, AFrameHeldOutlivesTheKeptOnesAndIsDrawnAgainTheSame) {
  const glint::grade::Assignment assignment = glint::grade::load_assignment(kAssignment);
  glint::grade::AcceptedDrawer drawer(assignment);
  auto answer = [](int index) {
    glint::grade::AcceptedAnswer phong;
    phong.coefficients = {0.1 + 0.02 * index, 0.5, 0.8, 20, 0};
    return phong;
  };
  const glint::grade::AcceptedDrawer::SharedFrame first = drawer.frame(answer(0), "lecture");
  const std::vector<float> first_colour = first->color;
  EXPECT_EQ(drawer.frame(answer(0), "lecture"), first);  // kept: the same frame, not drawn again
  EXPECT_EQ(drawer.drawn_frames(), 1u);
  EXPECT_EQ(drawer.kept_frames_found(), 1u);
  const size_t others = glint::grade::AcceptedDrawer::kKeptFrames + 1;
  for (size_t index = 1; index <= others; ++index) {
    const glint::grade::AcceptedDrawer::SharedFrame other = drawer.frame(answer(int(index)), "lecture");
    EXPECT_NE(other->color, first_colour) << index;
  }
  EXPECT_EQ(drawer.drawn_frames(), 1 + others);
  // No longer kept, yet the frame held is untouched, and drawing it again gives the same colours.
  EXPECT_EQ(first->color, first_colour);
  const glint::grade::AcceptedDrawer::SharedFrame again = drawer.frame(answer(0), "lecture");
  EXPECT_EQ(drawer.drawn_frames(), 2 + others);
  EXPECT_NE(again, first);
  EXPECT_EQ(again->color, first_colour);
  EXPECT_EQ(again->covered, first->covered);
}

TEST(AcceptedSet, AnAnswersVectorsAreKeptAndAreTheOnesADrawGives) {
  const glint::grade::Assignment assignment = glint::grade::load_assignment(kAssignment);
  glint::grade::AcceptedDrawer drawer(assignment), fresh(assignment);
  glint::grade::AcceptedAnswer answer;
  answer.coefficients = {0.3, 0.5, 0.8, 50, 0};
  const auto first = drawer.vectors(answer, "rotated");
  ASSERT_TRUE(first->capture.found);
  ASSERT_FALSE(first->capture.values.empty());
  EXPECT_EQ(drawer.vectors(answer, "rotated"), first);
  EXPECT_NE(drawer.vectors(answer, "lecture"), first);
  glint::grade::AcceptedAnswer per_vertex = answer;
  per_vertex.per_vertex = true;
  const auto vertices = drawer.vectors(per_vertex, "rotated");
  EXPECT_EQ(vertices->capture.stage, glint::Stage::Vertex);
  // The kept capture holds what a drawer of its own captures, value for value.
  const auto own = fresh.vectors(answer, "rotated");
  ASSERT_EQ(own->capture.values.keys(), first->capture.values.keys());
  for (const uint32_t key : first->capture.values.keys())
    for (uint32_t i = 0; i < first->capture.values.stride(); ++i)
      ASSERT_EQ(first->capture.values.find(key)[i], own->capture.values.find(key)[i]) << key;
}

TEST(Grade, CorrectSolutionScoresFullMarks) {
  Graded graded = grade_one("correct", kFixtures + "/correct");
  const nlohmann::json& results = graded.results;
  const double most = glint::grade::load_assignment(kAssignment).max_score();
  EXPECT_EQ(results.at("extra_data").at("max_score").get<double>(), most);
  for (const nlohmann::json& test : results.at("tests")) {
    EXPECT_EQ(test.at("score"), test.at("max_score")) << test.at("name") << ": " << test.at("output");
    EXPECT_EQ(test.at("visibility"), "visible");
  }
  EXPECT_EQ(results.at("score").get<double>(), most);
  EXPECT_EQ(graded.exit_code, 0);
  // The pairs were chosen by the lecture's ids from one page holding all five tasks.
  EXPECT_NE(results.at("output").get<std::string>().find("w06.html#phong.vert with w06.html#phong.frag"),
            std::string::npos)
      << results.at("output");
  EXPECT_TRUE(fs::exists(graded.folder + "/report.html"));
  // One submission writes the class files too.
  EXPECT_TRUE(contains(read_text(graded.folder + "/summary.csv"), "\ncorrect,"));
  EXPECT_TRUE(contains(read_text(graded.folder + "/index.html"), ">correct</a>"));
}

TEST(Grade, ClassicMistakesLosePointsWithTheReasonNamed) {
  Graded graded = grade_one("mistakes", kFixtures + "/mistakes");
  const nlohmann::json& results = graded.results;
  EXPECT_EQ(graded.exit_code, 1);

  // Task 1, normal in object space: right at frame 0 (no rotation yet), wrong later, and the vector named.
  EXPECT_EQ(find_test(results, "Task 1", "frame 0").at("score"), 1);
  const nlohmann::json& rotated = find_test(results, "Task 1", "light on the left");
  EXPECT_EQ(rotated.at("score"), 0);
  EXPECT_TRUE(contains(rotated.at("output").get<std::string>(), "view space"));
  const std::string vectors = find_test(results, "Task 1", "N, L and V").at("output").get<std::string>();
  EXPECT_TRUE(contains(vectors, "N points another way than the interpolated normal (normalMatrix * normal)")) << vectors;
  EXPECT_EQ(find_test(results, "Task 1", "reflection model").at("score"), 2);

  // Task 2, Gouraud instead of Phong: said so, with the line where the colour is computed.
  const nlohmann::json& per_fragment = find_test(results, "Task 2", "per fragment");
  EXPECT_EQ(per_fragment.at("score"), 0);
  EXPECT_TRUE(contains(per_fragment.at("output").get<std::string>(),
                       "this is Gouraud shading: the colour is computed per vertex (line 82)"))
      << per_fragment.at("output");
  EXPECT_EQ(find_test(results, "Task 2", "reflection model").at("score"), 2);

  // Task 3, the interpolated normal not normalized and an already shaded colour (its vertex
  // shader is Task 2's Gouraud one): both named at the call, the function itself right.
  const std::string inputs = find_test(results, "Task 3", "N, L and V").at("output").get<std::string>();
  EXPECT_TRUE(contains(inputs, "normalize the interpolated normal")) << inputs;
  EXPECT_TRUE(contains(inputs, "C is not the vertex colour")) << inputs;
  EXPECT_EQ(find_test(results, "Task 3", "reflection model").at("score"), 2);

  // Task 4, a compile error: every check 0, the diagnostic once, on the student's own line.
  EXPECT_EQ(task_score(results, "Task 4"), 0);
  const std::string compile_output = find_test(results, "Task 4", "compile").at("output").get<std::string>();
  EXPECT_TRUE(contains(compile_output, "w06.html:138:18")) << compile_output;
  for (const nlohmann::json& test : results.at("tests")) {
    const std::string name = test.at("name").get<std::string>();
    if (contains(name, "Task 4") && !contains(name, "compile")) {
      EXPECT_EQ(test.at("output").get<std::string>(),
                "not graded: the shaders do not compile in a browser (the errors are under 'shaders compile')");
    }
  }

  // Task 5, a while loop: WebGL 1 refuses it, so it does not compile.
  const std::string loop_output = find_test(results, "Task 5", "compile").at("output").get<std::string>();
  EXPECT_TRUE(contains(loop_output, "w06.html:177:5: error: while loops are not allowed in WebGL 1")) << loop_output;
  EXPECT_EQ(task_score(results, "Task 5"), 0);

  // Failed image checks come with the student's image, the reference and a heat map, and their pixel.
  std::ifstream report(graded.folder + "/report.html");
  const std::string html((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(html, "_difference.png"));
  EXPECT_TRUE(fs::exists(graded.folder + "/images"));
  EXPECT_EQ(rotated.at("extra_data").at("pixels").at(0).at("pixel").size(), 2u);

  // The pixel opens in glint debug on the very frame the grader judged: its scene's light and camera are
  // spelled out, and the colour a trace of that command finds is the one the feedback calls "yours".
  const nlohmann::json& note = rotated.at("extra_data").at("pixels").at(0);
  const std::string command = note.at("command").get<std::string>();
  const std::string pixel = std::to_string(note.at("pixel").at(0).get<int>()) + "," +
                            std::to_string(note.at("pixel").at(1).get<int>());
  EXPECT_TRUE(command.starts_with("glint debug w06.html#")) << command;
  EXPECT_TRUE(contains(command, " --size 160x160 --frame 60 --light-position -5,3,5 --camera-position 0,0,5 ")) << command;
  EXPECT_TRUE(command.ends_with(" --pixel " + pixel)) << command;
  const std::string output = rotated.at("output").get<std::string>();
  EXPECT_TRUE(contains(output, "open it in the submission's folder: " + command)) << output;
  std::smatch yours;
  ASSERT_TRUE(std::regex_search(output, yours, std::regex(R"(yours \((\d+), (\d+), (\d+)\))"))) << output;
  const std::string arguments = command.substr(std::string("glint debug ").size());
  auto traced = run_command("cd " + kFixtures + "/mistakes && " + glint_command("trace " + arguments + " --json -q"));
  ASSERT_EQ(traced.exit_code, 0) << traced.output;
  const nlohmann::json trace = nlohmann::json::parse(traced.output, nullptr, false);
  ASSERT_TRUE(trace.is_object()) << traced.output;
  for (int c = 0; c < 3; ++c) {
    const double stored = trace.at("pixel").at("framebuffer").at(c).get<double>();
    EXPECT_EQ(std::lround(stored * 255.0), std::stol(yours[c + 1].str())) << "component " << c << "\n" << traced.output;
  }
}

TEST(Grade, MessySubmissionIsFound) {
  Graded graded = grade_one("messy", kFixtures + "/messy/student_042");
  const nlohmann::json& results = graded.results;
  const std::string notes = results.at("output").get<std::string>();
  // An id with a typo, template strings in a .js file, separate files; the __MACOSX copy ignored.
  EXPECT_NE(notes.find("task1/index.html#gourand.vert"), std::string::npos) << notes;
  EXPECT_NE(notes.find("task2/main.js#phongVertexShader"), std::string::npos) << notes;
  EXPECT_NE(notes.find("task3/blinn.frag"), std::string::npos) << notes;
  EXPECT_NE(notes.find("each hold one stage"), std::string::npos) << notes;
  EXPECT_EQ(notes.find("__MACOSX"), std::string::npos) << notes;
  const glint::grade::Assignment assignment = glint::grade::load_assignment(kAssignment);
  for (int task = 0; task < 3; ++task)
    EXPECT_EQ(task_score(results, "Task " + std::to_string(task + 1)), assignment.tasks[task].max_score()) << task;
  EXPECT_EQ(task_score(results, "Task 4"), 0);
  // No pair is no compile error, and the other checks say why they did not run.
  const std::string missing = find_test(results, "Task 4", "compile").at("output").get<std::string>();
  EXPECT_TRUE(contains(missing, "no shader pair")) << missing;
  EXPECT_FALSE(contains(missing, "compile errors")) << missing;
  EXPECT_EQ(find_test(results, "Task 4", "reflection model").at("output"), "not graded: no shader pair was found for this task");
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
  Graded graded = grade_into(folder + "/out", folder + "/student");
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
  Graded graded = grade_into(folder + "/out", folder + "/student");
  const std::string notes = graded.results.at("output").get<std::string>();
  EXPECT_FALSE(contains(notes, "a.html#phong.vert with b.html#phong.frag")) << notes;
  EXPECT_TRUE(contains(notes, "Task 2: Phong shading: graded b.html#gouraud.vert with b.html#phong.frag")) << notes;
  // The one Gouraud pair is graded as Task 2 (where its ids fit) and nowhere else.
  EXPECT_TRUE(contains(notes, "Task 1: Gouraud shading: no shader pair found")) << notes;
}

TEST(Grade, LabelledClassGradesAsATeacherJudged) {
  const std::string labelled = kFixtures + "/labelled";
  const std::string out = fresh_folder("labelled");
  std::string submissions;
  size_t count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(labelled))
    if (entry.is_directory()) {
      submissions += " " + entry.path().string();
      ++count;
    }
  ASSERT_GE(count, 60u);
  auto run = run_command(glint_command("grade " + kAssignment + submissions + " -j 2 -q --out " + out + " 2>&1"));
  ASSERT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json manifest = read_json(labelled + "/manifest.json");
  std::map<std::string, int> labels_of;
  for (const nlohmann::json& entry : manifest.at("labels")) ++labels_of[entry.at("submission").get<std::string>()];
  std::string misgraded;
  for (const nlohmann::json& entry : manifest.at("labels")) {
    const std::string name = entry.at("submission"), task = entry.at("task"), label = entry.at("label");
    const nlohmann::json results = read_json(out + "/" + name + "/results.json");
    const std::string title = "Task " + task.substr(4) + ":";
    double score = 0, most = 0;
    for (const nlohmann::json& test : results.at("tests"))
      if (test.at("name").get<std::string>().rfind(title, 0) == 0) {
        score += test.at("score").get<double>();
        most += test.at("max_score").get<double>();
      }
    const double fraction = score / most;
    const bool right = label == "correct" ? fraction >= 0.9 : label == "wrong" ? fraction <= 0.6 : fraction > 0.6 && fraction < 0.9;
    if (!right) misgraded += "\n  " + name + " (" + task + ", " + label + "): " + std::to_string(fraction * 100) + "%";
    // A pair earns points in one task only: a one-task submission scores nothing elsewhere.
    if (labels_of[name] == 1)
      for (const nlohmann::json& test : results.at("tests"))
        if (test.at("name").get<std::string>().rfind(title, 0) != 0 && test.at("score").get<double>() > 0)
          misgraded += "\n  " + name + ": points outside " + task + " in " + test.at("name").get<std::string>();
  }
  EXPECT_TRUE(misgraded.empty()) << "graded against the labels:" << misgraded;

  // The feedback names the real cause, with the student's line.
  auto output_of = [&](const std::string& name, const std::string& task, const std::string& check) {
    return find_test(read_json(out + "/" + name + "/results.json"), task, check).at("output").get<std::string>();
  };
  EXPECT_TRUE(contains(output_of("t2_phong_RdotL", "Task 2", "reflection model"), "your specular uses R·L where the lecture uses R·V (line 29)"));
  EXPECT_TRUE(contains(output_of("t3_blinn_is_phong", "Task 3", "reflection model"), "it implements Phong reflection, not Blinn-Phong"));
  EXPECT_TRUE(contains(output_of("t1_phong_not_zeroed", "Task 1", "reflection model"), "your highlight is not removed where N·L <= 0"));
  EXPECT_TRUE(contains(output_of("t4_cook_fresnel_minus", "Task 4", "reflection model"), "c(g − c) − 1 in the denominator"));
  EXPECT_TRUE(contains(output_of("t2_phong_constant_V", "Task 2", "N, L and V"), "V is the same everywhere"));
  EXPECT_TRUE(contains(output_of("t2_gouraud_as_phong", "Task 2", "per fragment"), "this is Gouraud shading"));
  EXPECT_TRUE(contains(output_of("t5_toon_gradient_bands", "Task 5", "quantized"), "bands that keep a gradient"));
  EXPECT_TRUE(contains(output_of("t1_lambert_own_coefficients", "Task 1", "coefficients"), "ka 0.2, kd 0.8"));
  // The shading a task does not name is drawn only while it could beat the
  // named shading's best; here it does, and is named.
  EXPECT_TRUE(contains(output_of("t1_per_fragment", "Task 1", "frame 0"),
                       "the image is closer to Lambert reflection per fragment"));
  EXPECT_TRUE(contains(output_of("t2_gouraud_as_phong", "Task 2", "frame 0"),
                       "the image is closer to Phong reflection per vertex, V = normalize(-p), ka 0.3, kd 0.5, ks 0.8, "
                       "n 50 (100.0% within), which Task 2: Phong shading does not accept"));

  // The class page: every student, a link to each report, a histogram per task.
  const std::string index = read_text(out + "/index.html");
  for (const auto& [name, labels] : labels_of)
    EXPECT_TRUE(contains(index, "<a href=\"" + name + "/report.html\">" + name + "</a>")) << name;
  size_t charts = 0;
  for (size_t at = index.find("<svg"); at != std::string::npos; at = index.find("<svg", at + 1)) ++charts;
  EXPECT_EQ(charts, 5u);
}

TEST(Grade, ClassPageRendersAndSortsInChromium) {
  const fs::path modules = fs::path(GLINT_SOURCE_DIR) / "tests" / "browser" / "node_modules" / "playwright-core";
  ASSERT_TRUE(fs::exists(modules)) << "playwright-core is not installed: run scripts/setup-browser.sh";
  const std::string folder = fresh_folder("class_page");
  const std::string submissions = kFixtures + "/labelled/t2_phong_eye " + kFixtures + "/labelled/t2_phong_RdotL " +
                                  kFixtures + "/labelled/t5_toon_floor";
  ASSERT_EQ(run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 -q --out " + folder + " 2>&1")).exit_code, 1);
  // Click "Total" twice (highest first), then read the first row; a screenshot for people to look at.
  const std::string script =
      "import { chromium } from '" + (modules / "index.mjs").string() + "';\n"
      "const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: "
      "['--no-sandbox', '--disable-gpu', '--disable-background-networking'] });\n"
      "const page = await browser.newPage({ viewport: { width: 1100, height: 800 } });\n"
      "await page.goto('file://" + folder + "/index.html');\n"
      "const header = page.locator('#scores th', { hasText: 'Total' });\n"
      "await header.click(); await header.click();\n"
      "const first = await page.locator('#scores tbody tr').first().locator('td').first().innerText();\n"
      "const charts = await page.locator('svg rect').count();\n"
      "await page.screenshot({ path: '" + folder + "/index.png', fullPage: true });\n"
      "console.log(JSON.stringify({ first, charts }));\nawait browser.close();\n";
  write_text(fs::path(folder) / "check.mjs", script);
  auto run = run_command("timeout 120 node " + folder + "/check.mjs 2>&1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json seen = nlohmann::json::parse(run.output.substr(run.output.find('{')));
  EXPECT_EQ(seen.at("first"), "t2_phong_eye");
  EXPECT_EQ(seen.at("charts").get<int>(), 50);
  EXPECT_TRUE(fs::exists(folder + "/index.png"));
}

TEST(Grade, EachStudentGetsTheirOwnResult) {
  const std::string folder = fresh_folder("stale");
  const std::string out = folder + "/out";
  // A correct submission, then another student's that does not compile, into the same --out.
  Graded first = grade_into(out, kFixtures + "/labelled/t2_phong_eye");
  EXPECT_EQ(task_score(first.results, "Task 2"), glint::grade::load_assignment(kAssignment).tasks[1].max_score());
  Graded second = grade_into(out, kFixtures + "/malformed/broken.html");
  EXPECT_EQ(second.results.at("score").get<double>(), 0.0);
  EXPECT_FALSE(contains(second.printed, "reused")) << second.printed;
  EXPECT_TRUE(contains(read_text(out + "/summary.csv"), "\nbroken.html,0,")) << read_text(out + "/summary.csv");

  // One student's resubmissions: unchanged is reused (and says so); changed is graded again.
  const fs::path alice = fs::path(folder) / "class" / "alice";
  fs::create_directories(alice);
  fs::copy(kFixtures + "/labelled/t2_phong_eye", alice, fs::copy_options::recursive);
  const std::string student_out = folder + "/alice_out";
  Graded good = grade_into(student_out, alice.string());
  const double full = task_score(good.results, "Task 2");
  Graded again = grade_into(student_out, alice.string());
  EXPECT_TRUE(contains(again.printed, "alice: ")) << again.printed;
  EXPECT_TRUE(contains(again.printed, "(reused: nothing it was graded from has changed since")) << again.printed;
  EXPECT_TRUE(contains(read_text(student_out + "/summary.csv"), ",reused\n"));
  std::string page = read_text((alice / "task2.html").string());
  page.replace(page.find("float ka = 0.3;"), 15, "float ka = 0.1;");
  write_text(alice / "task2.html", page);
  Graded changed = grade_into(student_out, alice.string());
  EXPECT_FALSE(contains(changed.printed, "reused")) << changed.printed;
  EXPECT_LT(task_score(changed.results, "Task 2"), full);
  EXPECT_EQ(find_test(changed.results, "Task 2", "coefficients").at("score"), 0);
  // Then a version that does not compile: nothing of the good one's score is left.
  page.replace(page.find("float kd = 0.5;"), 15, "float kd = 0.5 ");
  write_text(alice / "task2.html", page);
  Graded broken = grade_into(student_out, alice.string());
  EXPECT_EQ(task_score(broken.results, "Task 2"), 0);
  EXPECT_TRUE(contains(find_test(broken.results, "Task 2", "compile").at("output").get<std::string>(), "task2.html:"));
}

TEST(Grade, BatchNamesStudentsAndResumes) {
  const std::string folder = fresh_folder("batch");
  // Two students both called alice in two sections, and a clone whose owner names it.
  for (const char* section : {"section1", "section2"}) {
    fs::create_directories(fs::path(folder) / "class" / section / "alice");
    fs::copy(kFixtures + "/labelled/t1_lambert_hint", fs::path(folder) / "class" / section / "alice",
             fs::copy_options::recursive);
  }
  const fs::path clone = fs::path(folder) / "class" / "repo-w06";
  fs::create_directories(clone);
  fs::copy(kFixtures + "/labelled/t5_toon_step", clone, fs::copy_options::recursive);
  write_text(clone / ".git" / "config", "[remote \"origin\"]\n\turl = git@github.com:bobsmith/w06.git\n");
  fs::copy(kFixtures + "/malformed/broken.html", fs::path(folder) / "class" / "broken.html");
  const std::string submissions = folder + "/class/section1/alice " + folder + "/class/section2/alice " + clone.string() +
                                  " " + folder + "/class/broken.html";
  const std::string out = folder + "/out";
  auto run = run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 --out " + out + " 2>&1"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  std::ifstream csv(out + "/summary.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "submission,score,max_score,task1,task2,task3,task4,task5,failed_checks,graded");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line.substr(0, line.find(',')));
  // Names below the folder all submissions are in, not basename-2; the clone by its owner.
  EXPECT_EQ(rows, (std::vector<std::string>{"section1/alice", "section2/alice", "bobsmith", "broken.html"}));
  EXPECT_TRUE(fs::exists(out + "/section1/alice/results.json"));
  EXPECT_TRUE(fs::exists(out + "/section2/alice/results.json"));
  EXPECT_TRUE(fs::exists(out + "/bobsmith/results.json"));

  // A second run keeps finished results and says so; --force grades again, to the same scores.
  const std::string result = out + "/section1/alice/results.json";
  const auto written = fs::last_write_time(result);
  const nlohmann::json before = read_json(result);
  run = run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 --out " + out + " 2>&1"));
  EXPECT_EQ(fs::last_write_time(result), written);
  EXPECT_TRUE(contains(run.output, "section1/alice: ")) << run.output;
  EXPECT_TRUE(contains(run.output, "(reused")) << run.output;
  run = run_command(glint_command("grade " + kAssignment + " " + submissions + " -j 2 --force --out " + out + " 2>&1"));
  EXPECT_NE(fs::last_write_time(result), written);
  EXPECT_FALSE(contains(run.output, "(reused")) << run.output;
  const nlohmann::json after = read_json(result);
  ASSERT_EQ(after.at("tests").size(), before.at("tests").size());
  for (size_t i = 0; i < after.at("tests").size(); ++i)
    EXPECT_EQ(after.at("tests")[i].at("score"), before.at("tests")[i].at("score")) << after.at("tests")[i].at("name");
}

TEST(Grade, AnAssignmentCopiedElsewhereKeepsItsResults) {
  // The assignment's files count by their names below its folder and their bytes, not by where the
  // folder is: a copy grades nothing again, a changed reference grades again.
  const std::string folder = fresh_folder("copied_assignment");
  const fs::path copy = fs::path(folder) / "elsewhere" / "w06";
  fs::create_directories(copy.parent_path());
  fs::copy(fs::path(kAssignment).parent_path(), copy);
  const std::string out = folder + "/out", submission = kFixtures + "/labelled/t1_lambert_hint";
  auto run = run_command(glint_command("grade " + kAssignment + " " + submission + " --out " + out + " 2>&1"));
  EXPECT_FALSE(contains(run.output, "(reused")) << run.output;
  run = run_command(glint_command("grade " + (copy / "assignment.toml").string() + " " + submission + " --out " + out + " 2>&1"));
  EXPECT_TRUE(contains(run.output, "(reused")) << run.output;
  write_text(copy / "reference.html", read_text(copy / "reference.html") + "\n");
  run = run_command(glint_command("grade " + (copy / "assignment.toml").string() + " " + submission + " --out " + out + " 2>&1"));
  EXPECT_FALSE(contains(run.output, "(reused")) << run.output;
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
  // A visibility Gradescope does not know would fail there on every submission; it fails here, once.
  std::string toml = read_text(kAssignment);
  toml.replace(toml.find("kind = \"compiles\""), 17, "kind = \"compiles\"\nvisibility = \"visble\"");
  write_text(fs::path(folder) / "w06" / "assignment.toml", toml);
  fs::copy_file(fs::path(kAssignment).parent_path() / "reference.html", fs::path(folder) / "w06" / "reference.html");
  run = run_command(glint_command("grade " + folder + "/w06/assignment.toml " + kFixtures + "/correct --out " + folder + " 2>&1"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(contains(run.output, "tasks[0].checks[0].visibility: must be hidden, after_due_date, after_published or visible"))
      << run.output;
}
