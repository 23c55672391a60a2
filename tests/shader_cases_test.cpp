// One runner for the shader cases in tests/shader_cases/: each .frag is a raw
// fragment shader with its expectations written inline:
//   // expect: gl_FragColor = (1.0, 0.5, 0.25, 1.0)     value in lane 0, within 1e-5
//                                                     (gl_FragData[0] when the shader writes that)
//   // expect discard                                    lane 0 discards
//   // expect error line N: <substring>                  compiling fails with that message
//   // uniform: name = (v0, v1, ...)                     float uniform values
//   // frag_coord: (x, y)                                gl_FragCoord.xy of lane 0 (default 0.5, 0.5)
//   // expect compiles                                   both stages compile and link; nothing runs
// A .vert is a vertex shader, paired with a trivial fragment shader; it may
// only state `expect error` or `expect compiles`. A .frag and a .vert with the
// same stem are one program (the .vert replaces the trivial vertex shader),
// for link checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "frontend/frontend.h"
#include "interp/executor.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::vector<float> parse_numbers(const std::string& text) {
  std::vector<float> numbers;
  std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) {
    numbers.push_back(std::stof(it->str()));
  }
  return numbers;
}

struct Case {
  std::string name;
  fs::path path;          // the .frag, or the .vert of a vertex-only case
  fs::path vertex_path;   // a .vert paired with the .frag; empty for the trivial one
  bool vertex_only = false;
};

// Names the case in gtest's messages instead of dumping its bytes.
void PrintTo(const Case& shader_case, std::ostream* out) { *out << shader_case.name; }

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  fs::path folder = fs::path(GLINT_SOURCE_DIR) / "tests" / "shader_cases";
  for (const auto& entry : fs::directory_iterator(folder)) {
    const fs::path& path = entry.path();
    bool vertex = path.extension() == ".vert";
    if (path.extension() != ".frag" && !vertex) continue;
    fs::path partner = fs::path(path).replace_extension(vertex ? ".frag" : ".vert");
    if (vertex && fs::exists(partner)) continue;  // the .frag's case runs it
    std::string name = path.stem().string() + (vertex ? "_vert" : "");
    std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    Case shader_case{name, path, {}, vertex};
    if (!vertex && fs::exists(partner)) shader_case.vertex_path = partner;
    cases.push_back(shader_case);
  }
  std::sort(cases.begin(), cases.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return cases;
}

const char* kTrivialVertexShader =
    "attribute vec4 corner;\n"
    "void main() { gl_Position = corner; }\n";

const char* kTrivialFragmentShader =
    "precision mediump float;\n"
    "void main() { gl_FragColor = vec4(1.0); }\n";

class ShaderCase : public ::testing::TestWithParam<Case> {};

TEST_P(ShaderCase, MeetsItsExpectations) {
  const Case& shader_case = GetParam();
  std::string text = read_text(shader_case.path);
  ShaderPair pair;
  pair.vertex.file = "trivial.vert";
  pair.vertex.text = kTrivialVertexShader;
  pair.fragment.file = shader_case.path.filename().string();
  pair.fragment.text = text;
  if (shader_case.vertex_only) {
    pair.vertex.file = pair.fragment.file;
    pair.vertex.text = text;
    pair.fragment.file = "trivial.frag";
    pair.fragment.text = kTrivialFragmentShader;
  } else if (!shader_case.vertex_path.empty()) {
    pair.vertex.file = shader_case.vertex_path.filename().string();
    pair.vertex.text = read_text(shader_case.vertex_path);
    text += pair.vertex.text;  // its expectations count too
  }
  MaterialOptions options;
  options.raw = true;
  CompiledPair compiled = compile_pair(pair, options);
  std::string all_diagnostics;
  for (const Diagnostic& diagnostic : compiled.diagnostics) all_diagnostics += format_diagnostic(diagnostic) + "\n";

  std::smatch match;
  std::regex error_expectation(R"(// expect error line (\d+): (.*))");
  if (std::regex_search(text, match, error_expectation)) {
    uint32_t line = static_cast<uint32_t>(std::stoul(match[1].str()));
    std::string substring = match[2].str();
    while (!substring.empty() && std::isspace(static_cast<unsigned char>(substring.back()))) substring.pop_back();
    EXPECT_FALSE(compiled.ok()) << "expected a compile error";
    bool found = false;
    for (const Diagnostic& diagnostic : compiled.diagnostics) {
      found = found || (diagnostic.severity == Diagnostic::Severity::Error && diagnostic.line == line &&
                        diagnostic.message.find(substring) != std::string::npos);
    }
    EXPECT_TRUE(found) << "no error on line " << line << " containing '" << substring << "'; got:\n" << all_diagnostics;
    return;
  }

  ASSERT_TRUE(compiled.ok()) << all_diagnostics;
  if (text.find("// expect compiles") != std::string::npos) return;
  ASSERT_FALSE(shader_case.vertex_only) << "a .vert case states 'expect error' or 'expect compiles'";
  const Program& program = compiled.fragment;
  // The case runs whole, and as the pipeline runs it (copies elided), from the same inputs.
  Executor executor(program), as_pipeline(program);
  float frag_x = 0.5f, frag_y = 0.5f;
  std::regex frag_coord_line(R"(// frag_coord: (.*))");
  if (std::regex_search(text, match, frag_coord_line)) {
    std::vector<float> xy = parse_numbers(match[1].str());
    ASSERT_EQ(xy.size(), 2u);
    frag_x = xy[0];
    frag_y = xy[1];
  }
  for (Executor* run : {&executor, &as_pipeline}) {
    // One 2x2 quad, lanes ordered (x,y) (x+1,y) (x,y+1) (x+1,y+1).
    if (program.builtins.frag_coord != kNoRegister) {
      for (int lane = 0; lane < 4; ++lane) {
        run->lanes(program.builtins.frag_coord)[lane].f = frag_x + static_cast<float>(lane % 2);
        run->lanes(program.builtins.frag_coord + 1)[lane].f = frag_y + static_cast<float>(lane / 2);
        run->lanes(program.builtins.frag_coord + 2)[lane].f = 0.5f;
        run->lanes(program.builtins.frag_coord + 3)[lane].f = 1.0f;
      }
    }
    if (program.builtins.front_facing != kNoRegister) run->broadcast(program.builtins.front_facing, Scalar{.i = 1});
    std::regex uniform_line(R"(// uniform: (\w+) = (.*))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), uniform_line); it != std::sregex_iterator(); ++it) {
      const Variable* uniform = program.find_uniform((*it)[1].str());
      ASSERT_NE(uniform, nullptr) << "no uniform " << (*it)[1].str();
      if (uniform->first_register == kNoRegister) continue;  // pruned: the shader never reads it
      std::vector<float> values = parse_numbers((*it)[2].str());
      ASSERT_EQ(values.size(), uniform->type.register_count()) << "values for " << uniform->name;
      for (size_t i = 0; i < values.size(); ++i) {
        run->broadcast(uniform->first_register + static_cast<uint32_t>(i), Scalar{.f = values[i]});
      }
    }
  }
  ExecutionError error = executor.run(0xF, ExecutionOptions{});
  ASSERT_FALSE(error.failed()) << error.message;
  const ExecutionError pipeline_error = as_pipeline.run_for_outputs(0xF, ExecutionOptions{});
  ASSERT_FALSE(pipeline_error.failed()) << pipeline_error.message;
  EXPECT_EQ(as_pipeline.discarded(), executor.discarded());
  EXPECT_EQ(as_pipeline.steps(), executor.steps());
  const uint32_t output = program.builtins.frag_color != kNoRegister ? program.builtins.frag_color : program.builtins.frag_data;
  if (output != kNoRegister) {
    for (uint32_t c = 0; c < 4; ++c) {
      for (int lane = 0; lane < 4; ++lane) {
        if ((executor.discarded() >> lane) & 1u) continue;
        EXPECT_EQ(as_pipeline.lanes(output + c)[lane].u, executor.lanes(output + c)[lane].u)
            << "run_for_outputs differs in component " << c << ", lane " << lane;
      }
    }
  }

  bool expects_discard = text.find("// expect discard") != std::string::npos;
  EXPECT_EQ((executor.discarded() & 1) != 0, expects_discard);
  std::regex value_expectation(R"(// expect: gl_FragColor = (.*))");
  int checked = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), value_expectation); it != std::sregex_iterator(); ++it) {
    std::vector<float> expected = parse_numbers((*it)[1].str());
    ASSERT_EQ(expected.size(), 4u) << (*it)[0].str();
    uint32_t color = program.builtins.frag_color != kNoRegister ? program.builtins.frag_color : program.builtins.frag_data;
    ASSERT_NE(color, kNoRegister);
    for (uint32_t i = 0; i < 4; ++i) {
      float actual = executor.lanes(color + i)[0].f;
      EXPECT_NEAR(actual, expected[i], 1e-5 * std::max(1.0f, std::fabs(expected[i])))
          << "gl_FragColor component " << i;
    }
    ++checked;
  }
  EXPECT_TRUE(checked > 0 || expects_discard) << "the case states no expectation";
}

INSTANTIATE_TEST_SUITE_P(Cases, ShaderCase, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace glint
