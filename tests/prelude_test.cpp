// The three.js r92 ShaderMaterial prelude (frontend/prelude.cpp), checked
// against the prefixes r92 itself wrote (shared/threejs-r92/*.prefix).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <string>

#include "frontend/frontend.h"
#include "frontend/prelude.h"

namespace glint {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  EXPECT_TRUE(stream.good()) << path;
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

MaterialOptions with_colors(bool vertex_colors) {
  MaterialOptions options;
  options.vertex_colors = vertex_colors;
  return options;
}

// What a GLSL text declares: "#define NAME", "uniform TYPE NAME", "attribute
// TYPE NAME", "function TYPE NAME", "const TYPE NAME", "precision ...".
std::set<std::string> declarations(const std::string& text) {
  std::set<std::string> found;
  static const std::regex kPatterns[] = {
      std::regex(R"(#define\s+(\w+))"),
      std::regex(R"((uniform|attribute|varying)\s+(\w+)\s+(\w+)\s*;)"),
      std::regex(R"((?:^|\n)\s*(vec[234]|float|mat[234])\s+(\w+)\s*\()"),
      std::regex(R"(const\s+(\w+)\s+(\w+)\s*=)"),
      std::regex(R"(precision\s+(\w+)\s+(\w+)\s*;)"),
      std::regex(R"(#ifn?def\s+(\w+))"),
  };
  const char* const kKinds[] = {"define", "interface", "function", "const", "precision", "ifdef"};
  for (size_t k = 0; k < std::size(kPatterns); ++k) {
    for (std::sregex_iterator it(text.begin(), text.end(), kPatterns[k]), end; it != end; ++it) {
      std::string entry = kKinds[k];
      for (size_t group = 1; group < it->size(); ++group) {
        entry.append(" ").append((*it)[group].str());
      }
      found.insert(entry);
    }
  }
  return found;
}

TEST(Prelude, RawShaderMaterialGetsNothing) {
  MaterialOptions options;
  options.raw = true;
  options.vertex_colors = true;
  EXPECT_EQ(prelude_text(Stage::Vertex, options), "");
  EXPECT_EQ(prelude_text(Stage::Fragment, options), "");
}

TEST(Prelude, VertexDeclaresWhatR92Declares) {
  std::string r92 = read_text(std::string(GLINT_SHARED_DIR) + "/threejs-r92/shadermaterial_vertexcolors.vert.prefix");
  std::set<std::string> expected = declarations(r92);
  ASSERT_GT(expected.size(), 20u);
  EXPECT_EQ(declarations(prelude_text(Stage::Vertex, with_colors(true))), expected);
}

TEST(Prelude, FragmentDeclaresWhatR92Declares) {
  std::string r92 = read_text(std::string(GLINT_SHARED_DIR) + "/threejs-r92/shadermaterial_vertexcolors.frag.prefix");
  std::set<std::string> expected = declarations(r92);
  ASSERT_GT(expected.size(), 25u);
  EXPECT_EQ(declarations(prelude_text(Stage::Fragment, with_colors(true))), expected);
}

TEST(Prelude, UseColorOnlyWithVertexColors) {
  for (Stage stage : {Stage::Vertex, Stage::Fragment}) {
    EXPECT_NE(prelude_text(stage, with_colors(true)).find("#define USE_COLOR\n"), std::string::npos);
    EXPECT_EQ(prelude_text(stage, with_colors(false)).find("#define USE_COLOR"), std::string::npos);
  }
  // The attribute itself sits under #ifdef USE_COLOR, as in r92.
  std::string vertex = prelude_text(Stage::Vertex, with_colors(false));
  size_t guard = vertex.find("#ifdef USE_COLOR");
  ASSERT_NE(guard, std::string::npos);
  EXPECT_LT(guard, vertex.find("attribute vec3 color;"));
}

TEST(Prelude, StagesDifferWhereR92Differs) {
  std::string vertex = prelude_text(Stage::Vertex, with_colors(false));
  std::string fragment = prelude_text(Stage::Fragment, with_colors(false));
  EXPECT_EQ(fragment.find("attribute"), std::string::npos);
  EXPECT_EQ(fragment.find("modelViewMatrix"), std::string::npos);
  EXPECT_EQ(vertex.find("toneMapping"), std::string::npos);
  EXPECT_EQ(vertex.find("LinearToLinear"), std::string::npos);
  EXPECT_NE(vertex.find("#define BONE_TEXTURE"), std::string::npos);
  EXPECT_EQ(fragment.find("#define BONE_TEXTURE"), std::string::npos);
  EXPECT_EQ(fragment.find("#define MAX_BONES"), std::string::npos);
}

TEST(Prelude, StartsWithHighPrecisionAndEndsWithANewline) {
  for (Stage stage : {Stage::Vertex, Stage::Fragment}) {
    std::string text = prelude_text(stage, with_colors(false));
    EXPECT_EQ(text.rfind("precision highp float;\nprecision highp int;\n", 0), 0u);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n');
    // No #version: it must stay possible for glslang's defaults to apply.
    EXPECT_EQ(text.find("#version"), std::string::npos);
  }
}

TEST(Prelude, IsGlintsOwnText) {
  // Same names, not r92's text: no line longer than a few tokens is copied verbatim.
  std::string r92 = read_text(std::string(GLINT_SHARED_DIR) + "/threejs-r92/shadermaterial_vertexcolors.frag.prefix");
  std::string ours = prelude_text(Stage::Fragment, with_colors(true));
  size_t copied = 0, long_lines = 0;
  size_t begin = 0;
  while (begin < r92.size()) {
    size_t end = r92.find('\n', begin);
    std::string line = r92.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    begin = end == std::string::npos ? r92.size() : end + 1;
    if (line.size() >= 40) {
      ++long_lines;
      copied += ours.find(line) != std::string::npos ? 1 : 0;
    }
  }
  ASSERT_GT(long_lines, 20u);
  EXPECT_LT(copied * 4, long_lines);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Every name of the prelude, used by a student shader, compiles through glslang.
TEST(Prelude, EveryNameCompilesThroughCompilePair) {
  ShaderPair pair;
  pair.vertex.file = "all.vert";
  pair.vertex.text =
      "void main() {\n"
      "  vec4 p = modelMatrix * vec4(position + color + normal + vec3(uv, 0.0), 1.0);\n"
      "  gl_Position = projectionMatrix * modelViewMatrix * p + viewMatrix * vec4(normalMatrix * cameraPosition, 0.0);\n"
      "}\n";
  pair.fragment.file = "all.frag";
  pair.fragment.text =
      "void main() {\n"
      "  vec3 t = toneMapping(vec3(0.5)) + ReinhardToneMapping(vec3(0.5)) + Uncharted2ToneMapping(vec3(0.5))\n"
      "         + OptimizedCineonToneMapping(vec3(0.5)) + LinearToneMapping(vec3(0.5)) + saturate(vec3(2.0));\n"
      "  vec4 c = vec4(t, 1.0);\n"
      "  c += GammaToLinear(c, float(GAMMA_FACTOR)) + LinearToGamma(c, 2.0) + sRGBToLinear(c) + LinearTosRGB(c);\n"
      "  c += RGBEToLinear(c) + LinearToRGBE(c) + RGBMToLinear(c, 8.0) + LinearToRGBM(c, 8.0);\n"
      "  c += RGBDToLinear(c, 8.0) + LinearToRGBD(c, 8.0) + LinearToLogLuv(c) + LogLuvToLinear(c);\n"
      "  c += mapTexelToLinear(c) + envMapTexelToLinear(c) + emissiveMapTexelToLinear(c) + linearToOutputTexel(c);\n"
      "  gl_FragColor = c + viewMatrix * vec4(cameraPosition, toneMappingExposure + toneMappingWhitePoint);\n"
      "}\n";
  CompiledPair compiled = compile_pair(pair, with_colors(true));
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    ADD_FAILURE() << format_diagnostic(diagnostic);
  }
  EXPECT_TRUE(compiled.ok());
  // The student's lines stay the student's: the prelude is not counted.
  ASSERT_NE(compiled.vertex.find_attribute("position"), nullptr);
  EXPECT_TRUE(compiled.vertex.find_attribute("position")->from_prelude);

  // Without vertexColors `color` is not declared, as in r92.
  CompiledPair without = compile_pair(pair, with_colors(false));
  ASSERT_FALSE(without.ok());
  EXPECT_NE(without.diagnostics[0].message.find("'color'"), std::string::npos) << without.diagnostics[0].message;
  EXPECT_EQ(without.diagnostics[0].line, 2u);
}

}  // namespace
}  // namespace glint
