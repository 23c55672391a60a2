// The dEQP shader-library runner: parser units on inline snippets, the
// specialisation, single cases end to end, and the whole GLES2 suite
// against tests/conform_expectations.txt.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "tools/conform/case_runner.h"
#include "tools/conform/deqp_parser.h"

namespace glint {
namespace {

DeqpCase only_case(const std::string& text) {
  DeqpFile file = parse_deqp_text(text, "snippet.test");
  EXPECT_EQ(file.cases.size(), 1u);
  return file.cases.empty() ? DeqpCase{} : file.cases[0];
}

std::string parse_error_of(const std::string& text) {
  try {
    parse_deqp_text(text, "snippet.test");
  } catch (const DeqpParseError& error) {
    return error.what();
  }
  return "(no error)";
}

const char* const kAddOne = R"(
group arithmetic "Arithmetic"
  case add_one
    desc "adds one"
    values
    {
      input float in0 = [ 0.5 | -2.0 | 1.0e1 ];
      output float out0 = [ 1.5 | -1.0 | 11.0 ];
    }
    both ""
      precision mediump float;
      ${DECLARATIONS}
      void main()
      {
        ${SETUP}
        out0 = in0 + 1.0;
        ${OUTPUT}
      }
    ""
  end
end
)";

TEST(DeqpParser, ReadsGroupsValuesAndSources) {
  DeqpCase spec = only_case(kAddOne);
  EXPECT_EQ(spec.full_name(), "arithmetic.add_one");
  EXPECT_EQ(spec.description, "adds one");
  EXPECT_EQ(spec.expect, DeqpExpect::Pass);
  ASSERT_EQ(spec.values.size(), 2u);
  EXPECT_EQ(spec.values[0].kind, DeqpValue::Kind::Input);
  EXPECT_EQ(spec.values[0].type, "float");
  EXPECT_EQ(spec.values[0].name, "in0");
  ASSERT_EQ(spec.values[0].elements.size(), 3u);
  EXPECT_DOUBLE_EQ(spec.values[0].elements[1][0], -2.0);
  EXPECT_DOUBLE_EQ(spec.values[0].elements[2][0], 10.0);
  EXPECT_TRUE(spec.has_both);
  // The first line's indentation is removed from every line.
  EXPECT_EQ(spec.both_source.rfind("precision mediump float;\n${DECLARATIONS}\nvoid main()\n{\n  ${SETUP}", 0), 0u);
  EXPECT_EQ(spec.both_line, 11u);  // the line after `both ""`
}

TEST(DeqpParser, ReadsVectorsMatricesBoolsAndItems) {
  DeqpCase spec = only_case(R"(
case typed   # a comment
  expect compile_fail
  version 100 es
  require full_glsl_es_100_support
  values {
    uniform mat2 m = mat2(1.0, 2.0, 3.0, 4.0);
    input bvec2 flags = [ bvec2(true, false) | bvec2(false, false) ];
    output ivec2 "quoted" = ivec2(-3, 7);
    uniform float val.a = 2.0;
  }
  vertex ""
void main() {}
""
  fragment ""void main() { gl_FragColor = vec4(1.0); }""
end
)");
  EXPECT_EQ(spec.expect, DeqpExpect::CompileFail);
  EXPECT_EQ(spec.version, "100 es");
  EXPECT_TRUE(spec.has_requirement("full_glsl_es_100_support"));
  ASSERT_EQ(spec.values.size(), 4u);
  EXPECT_EQ(spec.values[0].elements[0], (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(spec.values[1].elements[0], (std::vector<double>{1, 0}));
  EXPECT_EQ(spec.values[2].name, "quoted");
  EXPECT_EQ(spec.values[2].elements[0], (std::vector<double>{-3, 7}));
  EXPECT_EQ(spec.values[3].name, "val.a");
  ASSERT_EQ(spec.vertex_sources.size(), 1u);
  EXPECT_EQ(spec.vertex_sources[0], "void main() {}\n");
  EXPECT_EQ(spec.fragment_sources[0], "void main() { gl_FragColor = vec4(1.0); }");
}

TEST(DeqpParser, ReportsErrorsWithFileAndLine) {
  // A float value needs a float literal.
  EXPECT_NE(parse_error_of("case a\n  values {\n    input float x = 1;\n  }\n  both \"\"x\"\"\nend\n")
                .find("snippet.test:3: expected a float literal"),
            std::string::npos);
  EXPECT_NE(parse_error_of("case a\n  both \"\"void main() {}\n").find("snippet.test:2: unterminated shader source"),
            std::string::npos);
  EXPECT_NE(parse_error_of("case a\n  both \"\"x\"\"\n  vertex \"\"y\"\"\nend\n").find("snippet.test:1: case 'a' mixes"),
            std::string::npos);
  EXPECT_NE(parse_error_of("group g \"G\"\n case a\n both \"\"x\"\"\n end\n").find("group 'g' has no 'end'"),
            std::string::npos);
  EXPECT_NE(parse_error_of("case a\n expect sometimes\nend\n").find("snippet.test:2: unknown expectation"),
            std::string::npos);
  EXPECT_NE(parse_error_of("case a\n values { input vec2 v = vec2(1.0); }\n both \"\"x\"\"\nend\n")
                .find("snippet.test:2: vec2 needs 2 components"),
            std::string::npos);
}

TEST(DeqpSpecialisation, BuildsBothVariantsAsDeqpDoes) {
  DeqpCase spec = only_case(R"(
case convert
  values {
    input int in0 = 3;
    output bool out0 = true;
  }
  both ""
    ${DECLARATIONS}
    void main() { ${SETUP} out0 = bool(in0); ${OUTPUT} }
  ""
end
)");
  ShaderPair vertex = specialise_variant(spec, ShaderVariant::Vertex, "x.test");
  EXPECT_NE(vertex.vertex.text.find("attribute float a_in0;"), std::string::npos);
  EXPECT_NE(vertex.vertex.text.find("int in0 = int(a_in0);"), std::string::npos);
  EXPECT_NE(vertex.vertex.text.find("varying float v_out0;"), std::string::npos);
  EXPECT_NE(vertex.vertex.text.find("v_out0 = float(out0);"), std::string::npos);
  EXPECT_EQ(vertex.fragment.text.rfind("#version 100\n", 0), 0u);
  EXPECT_NE(vertex.fragment.text.find("bool isOk (float a, bool b)"), std::string::npos);
  EXPECT_NE(vertex.fragment.text.find("bool RES = isOk(v_out0, ref_out0);"), std::string::npos);

  ShaderPair fragment = specialise_variant(spec, ShaderVariant::Fragment, "x.test");
  EXPECT_NE(fragment.fragment.text.find("int in0 = int(v_in0 * 1.0025);"), std::string::npos);
  EXPECT_NE(fragment.fragment.text.find("bool isOk (bool a, bool b) { return (a == b); }"), std::string::npos);
  EXPECT_NE(fragment.fragment.text.find("gl_FragColor = vec4(RES, RES, RES, 1.0);"), std::string::npos);
  EXPECT_NE(fragment.vertex.text.find("v_in0 = a_in0;"), std::string::npos);
  EXPECT_EQ(variant_test_name(spec, ShaderVariant::Fragment), "convert_fragment");
}

TEST(DeqpSpecialisation, UnknownTemplateParameterIsAnError) {
  EXPECT_EQ(substitute_template("a ${X} b ${X}", {{"X", "1"}}), "a 1 b 1");
  EXPECT_THROW(substitute_template("${NOPE}", {{"X", "1"}}), DeqpTemplateError);
}

TEST(DeqpRunner, PassesACorrectCaseAndFailsAWrongOne) {
  ConformOptions options;
  for (const CaseResult& result : run_deqp_case(only_case(kAddOne), "add.test", options)) {
    EXPECT_EQ(result.status, CaseStatus::Pass) << result.name << ": " << result.reason;
  }
  std::string wrong = kAddOne;
  wrong.replace(wrong.find("[ 1.5 |"), 7, "[ 1.9 |");
  for (const CaseResult& result : run_deqp_case(only_case(wrong), "add.test", options)) {
    EXPECT_EQ(result.status, CaseStatus::Fail) << result.name;
    EXPECT_NE(result.reason.find("pass 1/3: "), std::string::npos) << result.reason;
    EXPECT_NE(result.reason.find("not white"), std::string::npos) << result.reason;
  }
}

TEST(DeqpRunner, HonoursCompileFailAndUniforms) {
  const std::string uniform_case = R"(
case uniform_scale
  values {
    uniform float scale = [ 2.0 | 3.0 ];
    output float out0 = [ 4.0 | 6.0 ];
  }
  vertex ""
    precision mediump float;
    ${VERTEX_DECLARATIONS}
    void main() { ${VERTEX_OUTPUT} }
  ""
  fragment ""
    precision mediump float;
    ${FRAGMENT_DECLARATIONS}
    void main() { out0 = 2.0 * scale; ${FRAGMENT_OUTPUT} }
  ""
end
)";
  ConformOptions options;
  std::vector<CaseResult> results = run_deqp_case(only_case(uniform_case), "u.test", options);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].status, CaseStatus::Pass) << results[0].reason;

  const std::string bad_source = "case broken\n expect compile_fail\n both \"\"void main() { int x = 1.0; }\"\"\nend\n";
  for (const CaseResult& result : run_deqp_case(only_case(bad_source), "b.test", options)) {
    EXPECT_EQ(result.status, CaseStatus::Pass) << result.name << ": " << result.reason;
  }
  const std::string good_source =
      "case fine\n expect compile_fail\n both \"\"precision mediump float;\n${DECLARATIONS}\nvoid main() { "
      "${OUTPUT} }\"\"\nend\n";
  for (const CaseResult& result : run_deqp_case(only_case(good_source), "g.test", options)) {
    EXPECT_EQ(result.status, CaseStatus::Fail) << result.name;
    EXPECT_NE(result.reason.find("expected a compile error"), std::string::npos);
  }
}

TEST(DeqpRunner, RunawayLoopFailsInsteadOfHanging) {
  const std::string endless =
      "case endless\n both \"\"precision mediump float;\nuniform float u;\n${DECLARATIONS}\nvoid main() { float x = "
      "0.0; for (int i = 0; i < 2; i += 0) { x += u; } ${OUTPUT} }\"\"\nend\n";
  ConformOptions options;
  options.step_budget = 20000;
  for (const CaseResult& result : run_deqp_case(only_case(endless), "e.test", options)) {
    EXPECT_EQ(result.status, CaseStatus::Fail) << result.name;
    EXPECT_NE(result.reason.find("step budget of 20000"), std::string::npos) << result.reason;
  }
}

// One listed case: "file case fail|skip reason…".
struct Expectation {
  std::string status;
  std::string reason;
  bool seen = false;
};

std::map<std::string, Expectation> read_expectations(const std::string& path) {
  std::map<std::string, Expectation> expectations;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, name, status;
    fields >> file >> name >> status;
    std::string reason;
    std::getline(fields, reason);
    EXPECT_TRUE(status == "fail" || status == "skip") << "bad line: " << line;
    EXPECT_FALSE(reason.empty()) << "a listed case needs a reason: " << line;
    expectations[file + " " + name] = {status, reason};
  }
  return expectations;
}

TEST(DeqpConformance, WholeGles2SuiteMatchesExpectations) {
  const std::string folder = std::string(GLINT_SHARED_DIR) + "/deqp-gles2";
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".test") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 19u);
  std::map<std::string, Expectation> expectations =
      read_expectations(std::string(GLINT_SOURCE_DIR) + "/tests/conform_expectations.txt");

  ConformOptions options;
  int total = 0;
  for (const std::string& path : files) {
    const FileResult file = run_deqp_file(path, "", options);
    int expected_passes = 0;
    for (const CaseResult& result : file.cases) {
      ++total;
      auto listed = expectations.find(file.file + " " + result.name);
      const char* status = result.status == CaseStatus::Pass ? "pass" : result.status == CaseStatus::Fail ? "fail" : "skip";
      if (listed == expectations.end()) {
        ++expected_passes;
        EXPECT_EQ(result.status, CaseStatus::Pass)
            << file.file << " " << result.name << " " << status << " " << result.reason;
      } else {
        listed->second.seen = true;
        // A listed case that passes now must leave the list, so it stays honest.
        EXPECT_EQ(status, listed->second.status)
            << file.file << " " << result.name << " is listed as " << listed->second.status << " but is " << status
            << (result.reason.empty() ? "" : ": " + result.reason);
      }
    }
    EXPECT_GE(file.passed, expected_passes) << file.file << ": fewer passes than the expectations allow";
  }
  for (const auto& [key, expectation] : expectations) {
    EXPECT_TRUE(expectation.seen) << "listed case does not exist: " << key;
  }
  EXPECT_GE(total, 2700);
}

TEST(DeqpConformCommand, PrintsFailuresAndTheClosingLine) {
  const std::string path = std::string(GLINT_BINARY_DIR) + "/conform_test_snippet.test";
  {
    std::string text = kAddOne;
    text += "case wrong\n values { output float out0 = 2.0; }\n both \"\"precision mediump float;\n"
            "${DECLARATIONS}\nvoid main() { out0 = 1.0; ${OUTPUT} }\"\"\nend\n";
    std::ofstream out(path);
    out << text;
  }
  const std::string command = std::string(GLINT_BINARY_DIR) + "/glint conform " + path + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  size_t count;
  while ((count = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, count);
  const int status = pclose(pipe);
  EXPECT_NE(status, 0);
  EXPECT_NE(output.find("FAIL conform_test_snippet.test: wrong_vertex: "), std::string::npos) << output;
  EXPECT_NE(output.find("FAIL conform_test_snippet.test: wrong_fragment: "), std::string::npos) << output;
  EXPECT_TRUE(std::regex_search(output, std::regex("\n2 passed, 2 failed, 0 skipped\n$"))) << output;

  FILE* json_pipe = popen((std::string(GLINT_BINARY_DIR) + "/glint conform --json --filter '*add_one*' " + path).c_str(), "r");
  ASSERT_NE(json_pipe, nullptr);
  std::string json_text;
  while ((count = fread(buffer, 1, sizeof buffer, json_pipe)) > 0) json_text.append(buffer, count);
  EXPECT_EQ(pclose(json_pipe), 0);
  const nlohmann::json report = nlohmann::json::parse(json_text);
  EXPECT_EQ(report["passed"], 2);
  EXPECT_EQ(report["failed"], 0);
  ASSERT_EQ(report["files"].size(), 1u);
  EXPECT_EQ(report["files"][0]["file"], "conform_test_snippet.test");
  EXPECT_TRUE(report["failures"].empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace glint
