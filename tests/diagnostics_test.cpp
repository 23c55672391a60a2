// glslang logs to student diagnostics, hints, and the interface check
// (frontend/diagnostics.cpp, hints.cpp, interface_check.cpp).
//
// The logs below were captured from glslang 12.0.0 (Debian 12) compiling the
// shown sources as string 1 after glint's prelude (string 0), ES profile,
// version 100, default messages: real text, not made up.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "frontend/frontend.h"

namespace glint {
namespace {

const std::string kPages = std::string(GLINT_SOURCE_DIR) + "/tests/data/pages/";

ShaderSource file_source(const std::string& name, const std::string& text) {
  ShaderSource source;
  source.file = name;
  source.text = text;
  return source;
}

std::vector<Diagnostic> diagnose(const std::string& log, const ShaderSource& source, Stage stage, int student_string = 1) {
  std::vector<Diagnostic> diagnostics = parse_glslang_log(log, source, stage, student_string);
  add_hints(diagnostics, source, stage);
  return diagnostics;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Line of `page` on which `needle` first appears.
uint32_t page_line(const ShaderSource& source, const std::string& needle) {
  for (uint32_t line = source.first_line; line <= last_student_line(source); ++line) {
    if (contains(student_line_text(source, line), needle)) {
      return line;
    }
  }
  ADD_FAILURE() << needle;
  return 0;
}

const char* const kLectureVLog =
    "ERROR: 1:16: 'V' : undeclared identifier \n"
    "ERROR: 1:16: 'dot' : no matching overloaded function found \n"
    "ERROR: 1:16: '' : compilation terminated \n"
    "ERROR: 3 compilation errors.  No code generated.\n\n";

TEST(ParseGlslangLog, LectureVIsMappedToThePageLineAndColumn) {
  ShaderPair pair = load_page(kPages + "lecture_hint.html#phong.vert,phong.frag");
  std::vector<Diagnostic> raw = parse_glslang_log(kLectureVLog, pair.fragment, Stage::Fragment, 1);
  // The summary and "compilation terminated" are dropped; the follow-on 'dot' stays until add_hints.
  ASSERT_EQ(raw.size(), 2u);
  uint32_t line = page_line(pair.fragment, "dot( R, V )");
  EXPECT_EQ(raw[0].line, line);
  EXPECT_EQ(raw[0].line, pair.fragment.first_line + 15);
  EXPECT_EQ(raw[0].file, pair.fragment.file);
  EXPECT_EQ(raw[0].message, "'V': undeclared identifier");
  EXPECT_EQ(raw[0].source_line, "         float ds = pow( max( dot( R, V ), 0.0 ), n );");
  EXPECT_EQ(raw[0].column, raw[0].source_line.find("V )") + 1);
  EXPECT_EQ(raw[1].column, raw[1].source_line.find("dot") + 1);
  EXPECT_EQ(raw[0].severity, Diagnostic::Severity::Error);
}

TEST(AddHints, LectureVNamesTheFunctionAndDropsTheCascade) {
  ShaderPair pair = load_page(kPages + "lecture_hint.html#phong.vert,phong.frag");
  std::vector<Diagnostic> diagnostics = diagnose(kLectureVLog, pair.fragment, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].hint.rfind("'V' is used in PhongReflection but never declared: declare it as a parameter or "
                                      "a local, e.g. vec3 V = normalize( -point_position.xyz );",
                                      0),
            0u)
      << diagnostics[0].hint;
}

TEST(AddHints, LectureMainParenPointsAtTheUnclosedParen) {
  ShaderPair pair = load_page(kPages + "lecture_hint.html#shader.vert,shader.frag");
  const char* log =
      "ERROR: 1:3: '' :  syntax error, unexpected LEFT_BRACE, expecting RIGHT_PAREN\n"
      "ERROR: 1 compilation errors.  No code generated.\n\n";
  std::vector<Diagnostic> raw = parse_glslang_log(log, pair.fragment, Stage::Fragment, 1);
  ASSERT_EQ(raw.size(), 1u);
  EXPECT_EQ(raw[0].message, "syntax error, unexpected '{', expecting ')'");
  EXPECT_EQ(raw[0].line, page_line(pair.fragment, "void main(") + 1);  // glslang points at the '{'
  std::vector<Diagnostic> diagnostics = diagnose(log, pair.fragment, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, page_line(pair.fragment, "void main("));
  EXPECT_EQ(diagnostics[0].source_line, "     void main(");
  EXPECT_EQ(diagnostics[0].column, 16u);  // just after the '(' where ')' belongs
  EXPECT_TRUE(contains(diagnostics[0].hint, "add ')'")) << diagnostics[0].hint;
  EXPECT_TRUE(contains(format_diagnostic(diagnostics[0]), "     void main(\n               ^\n"));
}

TEST(AddHints, CascadingLogWithBothLectureBugs) {
  // The same bugs in one shader, as glslang reports them with EShMsgCascadingErrors.
  ShaderSource source = file_source("phong.frag",
                                    "varying vec3 point_color;\n"
                                    "varying vec4 point_position;\n"
                                    "varying vec3 normal_vector;\n"
                                    "uniform vec3 light_position;\n"
                                    "\n"
                                    "vec3 PhongReflection( vec3 C, vec3 L, vec3 N )\n"
                                    "{\n"
                                    "    float ka = 0.3;\n"
                                    "    vec3 R = reflect( -L, N );\n"
                                    "    float ds = pow( max( dot( R, V ), 0.0 ), 50.0 );\n"
                                    "    return C * ( ka + ds );\n"
                                    "}\n"
                                    "\n"
                                    "void main(\n"
                                    "{\n"
                                    "    // 日本語のコメント\n"
                                    "    gl_FragColor = vec4( PhongReflection(point_color, normalize(light_position), normal_vector), 1.0 );\n"
                                    "}\n");
  const char* log =
      "ERROR: 1:10: 'V' : undeclared identifier \n"
      "ERROR: 1:10: 'dot' : no matching overloaded function found \n"
      "ERROR: 1:15: '' :  syntax error, unexpected LEFT_BRACE, expecting RIGHT_PAREN\n"
      "ERROR: 3 compilation errors.  No code generated.\n\n";
  std::vector<Diagnostic> diagnostics = diagnose(log, source, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 2u);
  EXPECT_EQ(diagnostics[0].line, 10u);
  EXPECT_EQ(diagnostics[0].column, 34u);
  EXPECT_EQ(diagnostics[1].line, 14u);
  EXPECT_EQ(diagnostics[1].column, 11u);
  EXPECT_TRUE(contains(diagnostics[1].hint, "add ')'"));
}

TEST(ParseGlslangLog, PreludeMessagesSaySo) {
  ShaderSource source = file_source("a.frag", "void main() { gl_FragColor = vec4(1.0); }\n");
  std::vector<Diagnostic> diagnostics =
      parse_glslang_log("ERROR: 0:12: 'saturate' : redefinition \nERROR: 1 compilation errors.  No code generated.\n",
                        source, Stage::Fragment, 1);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 0u);
  EXPECT_EQ(diagnostics[0].file, "a.frag");
  EXPECT_TRUE(contains(diagnostics[0].message, "in the three.js prelude")) << diagnostics[0].message;
  EXPECT_TRUE(contains(diagnostics[0].message, "'saturate': redefinition"));
}

TEST(ParseGlslangLog, RawMaterialStudentIsStringZero) {
  ShaderSource source = file_source("raw.frag", "varying vec3 point_color;\n\nvoid main()\n{\n    gl_FragColor = vec4( point_color, 1.0 );\n}\n");
  const char* log =
      "ERROR: 0:1: 'float' : type requires declaration of default precision qualifier \n"
      "ERROR: 0:1: '' : compilation terminated \n"
      "ERROR: 2 compilation errors.  No code generated.\n\n";
  std::vector<Diagnostic> diagnostics = diagnose(log, source, Stage::Fragment, 0);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 1u);
  EXPECT_FALSE(contains(diagnostics[0].message, "prelude"));
  EXPECT_TRUE(contains(diagnostics[0].hint, "precision mediump float;")) << diagnostics[0].hint;
}

TEST(ParseGlslangLog, WarningsLinesWithoutLocationAndContinuations) {
  ShaderSource source = file_source("a.frag", "#extension GL_FOO : warn\nvoid main() {}\n");
  std::vector<Diagnostic> diagnostics = parse_glslang_log(
      "WARNING: 1:1: '#extension' : extension not supported: GL_FOO\n"
      "ERROR: #version: statement must appear first in es-profile shader; before comments or newlines\n"
      "  more text\n",
      source, Stage::Fragment, 1);
  ASSERT_EQ(diagnostics.size(), 2u);
  EXPECT_EQ(diagnostics[0].severity, Diagnostic::Severity::Warning);
  EXPECT_EQ(diagnostics[0].line, 1u);
  EXPECT_EQ(diagnostics[0].column, 1u);
  EXPECT_EQ(diagnostics[1].line, 0u);
  EXPECT_EQ(diagnostics[1].message,
            "#version: statement must appear first in es-profile shader; before comments or newlines more text");
}

TEST(ParseGlslangLog, ScriptBlockStartingMidLine) {
  // A shader that starts on the <script> line: columns there are the page's.
  ShaderSource source;
  source.file = "p.html";
  source.text = " float x = V;\nvoid main() {}\n";
  source.first_line = 7;
  source.first_column = 41;
  std::vector<Diagnostic> diagnostics =
      parse_glslang_log("ERROR: 1:1: 'V' : undeclared identifier \n", source, Stage::Fragment, 1);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 7u);
  EXPECT_EQ(diagnostics[0].column, 41u + 11u);
}

TEST(ParseGlslangLog, TokenInsideACommentIsSkipped) {
  ShaderSource source = file_source("a.frag", "/* V is the view */ float x = V;\n");
  std::vector<Diagnostic> diagnostics =
      parse_glslang_log("ERROR: 1:1: 'V' : undeclared identifier \n", source, Stage::Fragment, 1);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].column, 31u);
}

TEST(AddHints, FullWidthSpaceAndSemicolon) {
  ShaderPair pair = load_page(kPages + "fullwidth.html");
  const char* log = "ERROR: 1:4: '\x80' : unexpected token \nERROR: 1:4: '' : compilation terminated \n"
                    "ERROR: 2 compilation errors.  No code generated.\n\n";
  std::vector<Diagnostic> vertex = diagnose(log, pair.vertex, Stage::Vertex);
  ASSERT_EQ(vertex.size(), 1u);
  EXPECT_EQ(vertex[0].line, page_line(pair.vertex, "gl_Position"));
  EXPECT_EQ(vertex[0].column, 78u);
  EXPECT_TRUE(contains(vertex[0].message, "full-width space (U+3000)")) << vertex[0].message;
  EXPECT_TRUE(contains(vertex[0].hint, "ordinary space"));
  std::vector<Diagnostic> fragment = diagnose(log, pair.fragment, Stage::Fragment);
  ASSERT_EQ(fragment.size(), 1u);
  EXPECT_EQ(fragment[0].column, 28u);  // after a tab and "gl_FragColor = vec4( 1.0 )"
  EXPECT_TRUE(contains(fragment[0].hint, "type the ASCII ';'")) << fragment[0].hint;
  EXPECT_EQ(fragment[0].message.find('\x80'), std::string::npos);
}

TEST(AddHints, MissingSemicolonPointsAtTheLineBefore) {
  ShaderSource source = file_source("semicolon.vert",
                                    "void main()\n{\n    vec4 p = modelViewMatrix * vec4( position, 1.0 )\n"
                                    "    gl_Position = projectionMatrix * p;\n}\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:4: '' :  syntax error, unexpected IDENTIFIER, expecting COMMA or SEMICOLON\n"
      "ERROR: 1 compilation errors.  No code generated.\n\n",
      source, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 3u);
  EXPECT_EQ(diagnostics[0].column, 53u);
  EXPECT_EQ(diagnostics[0].message, "syntax error, unexpected identifier, expecting ',' or ';'");
  EXPECT_EQ(diagnostics[0].hint, "add ';' at the end of this line");
}

TEST(AddHints, AssigningToAUniformAnAttributeAndAVarying) {
  ShaderSource uniform = file_source("u.vert", "uniform vec3 light_position;\nvoid main()\n{\n"
                                               "    light_position = normalize( light_position );\n"
                                               "    gl_Position = vec4( position, 1.0 );\n}\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:4: 'assign' :  l-value required \"light_position\" (can't modify a uniform)\n"
      "ERROR: 1:4: '' : compilation terminated \nERROR: 2 compilation errors.  No code generated.\n\n",
      uniform, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].column, 5u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "is a uniform")) << diagnostics[0].hint;
  EXPECT_TRUE(contains(diagnostics[0].hint, "vec3 my_light_position = light_position;"));

  ShaderSource attribute = file_source("a.vert", "void main()\n{\n    position = position * 2.0;\n"
                                                 "    gl_Position = vec4( position, 1.0 );\n}\n");
  diagnostics = diagnose(
      "ERROR: 1:3: 'assign' :  l-value required \"position\" (can't modify shader input)\n"
      "ERROR: 1:3: '' : compilation terminated \nERROR: 2 compilation errors.  No code generated.\n\n",
      attribute, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "is an attribute")) << diagnostics[0].hint;

  ShaderSource varying = file_source("v.frag", "varying vec3 point_color;\nvoid main()\n{\n"
                                               "    point_color = point_color * 0.5;\n"
                                               "    gl_FragColor = vec4( point_color, 1.0 );\n}\n");
  diagnostics = diagnose(
      "ERROR: 1:4: 'assign' :  l-value required \"point_color\" (can't modify shader input)\n"
      "ERROR: 1:4: '' : compilation terminated \nERROR: 2 compilation errors.  No code generated.\n\n",
      varying, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "is a varying")) << diagnostics[0].hint;
}

TEST(AddHints, IntegerLiteralWhereAFloatIsNeeded) {
  ShaderSource source = file_source("i.frag", "void main()\n{\n    float ka = 1;\n    gl_FragColor = vec4( ka );\n}\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:3: '=' :  cannot convert from ' const int' to ' temp highp float'\n"
      "ERROR: 1:3: '' : compilation terminated \nERROR: 2 compilation errors.  No code generated.\n\n",
      source, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].message, "'=': cannot convert from 'const int' to 'highp float'");
  EXPECT_EQ(diagnostics[0].column, 14u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "1.0, not 1"));

  ShaderSource max_source = file_source("m.frag", "void main()\n{\n    float s = max( 0.5, 1 );\n    gl_FragColor = vec4( s );\n}\n");
  diagnostics = diagnose("ERROR: 1:3: 'max' : no matching overloaded function found \n", max_source, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "never converts int to float")) << diagnostics[0].hint;
}

TEST(AddHints, FunctionCalledBeforeItsDefinition) {
  ShaderSource source = file_source("o.vert", "varying vec3 point_color;\nvoid main()\n{\n    point_color = Lambert( color );\n"
                                              "    gl_Position = vec4( position, 1.0 );\n}\nvec3 Lambert( vec3 C ) { return C; }\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:4: 'Lambert' : no matching overloaded function found \n"
      "ERROR: 1:4: 'assign' :  cannot convert from ' const float' to ' smooth out highp 3-component vector of float'\n"
      "ERROR: 1:4: '' : compilation terminated \nERROR: 3 compilation errors.  No code generated.\n\n",
      source, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);  // the cascaded 'assign' is dropped
  EXPECT_EQ(diagnostics[0].column, 19u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "defined below (line 7)")) << diagnostics[0].hint;
}

TEST(AddHints, ThreeJsNamesInTheWrongPlace) {
  ShaderSource color = file_source("c.vert", "varying vec3 point_color;\nvoid main()\n{\n    point_color = color;\n"
                                             "    gl_Position = vec4( position, 1.0 );\n}\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:4: 'color' : undeclared identifier \n"
      "ERROR: 1:4: 'assign' :  cannot convert from ' temp float' to ' smooth out highp 3-component vector of float'\n",
      color, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "vertexColors")) << diagnostics[0].hint;

  ShaderSource normal = file_source("n.frag", "void main()\n{\n    vec3 N = normalize( normal );\n    gl_FragColor = vec4( N, 1.0 );\n}\n");
  diagnostics = diagnose("ERROR: 1:3: 'normal' : undeclared identifier \n"
                         "ERROR: 1:3: '=' :  cannot convert from ' global float' to ' temp highp 3-component vector of float'\n",
                         normal, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "only in the vertex shader")) << diagnostics[0].hint;
  EXPECT_TRUE(contains(diagnostics[0].hint, "varying")) << diagnostics[0].hint;
}

TEST(AddHints, MisspelledNameGetsADidYouMean) {
  ShaderSource source = file_source("t.vert", "void main()\n{\n\tgl_Position = projectionMatrix * modelviewMatrix * vec4( position, 1.0 );\n}\n");
  std::vector<Diagnostic> diagnostics =
      diagnose("ERROR: 1:3: 'modelviewMatrix' : undeclared identifier \n", source, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].column, 35u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "did you mean 'modelViewMatrix'? (names are case-sensitive)"))
      << diagnostics[0].hint;
}

TEST(AddHints, UnbalancedBraces) {
  ShaderSource open = file_source("e.frag", "void main()\n{\n    gl_FragColor = vec4( 1.0 );\n"
                                            "    if ( gl_FragCoord.x > 1.0 ) {\n        discard;\n}\n");
  std::vector<Diagnostic> diagnostics =
      diagnose("ERROR: 1:7: '' :  syntax error, unexpected end of file\n", open, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 6u);  // clamped to the last line
  EXPECT_TRUE(contains(diagnostics[0].hint, "the '{' on line 2 is never closed: add '}'")) << diagnostics[0].hint;

  ShaderSource extra = file_source("x.vert", "void main()\n{\n    gl_Position = vec4( position, 1.0 );\n}\n}\n");
  diagnostics = diagnose("ERROR: 1:5: '' :  syntax error, unexpected RIGHT_BRACE\n", extra, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].column, 1u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "no matching '{'")) << diagnostics[0].hint;
}

TEST(AddHints, FragColorNeedsAVec4) {
  ShaderSource source = file_source("f.frag", "void main()\n{\n    gl_FragColor = vec3( 1.0 );\n}\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:3: 'assign' :  cannot convert from ' const 3-component vector of float' to ' fragColor mediump "
      "4-component vector of float FragColor'\n",
      source, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].message, "cannot convert from 'const vec3' to 'gl_FragColor (vec4)'");
  EXPECT_TRUE(contains(diagnostics[0].hint, "gl_FragColor is a vec4")) << diagnostics[0].hint;
}

// --- check_interface -------------------------------------------------------

Type vector_type(uint8_t size) {
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = size;
  return type;
}

Variable variable(const std::string& name, Type type, uint32_t line, bool used = true) {
  Variable result;
  result.name = name;
  result.type = type;
  result.declared.line = line;
  result.first_register = used ? 7u : kNoRegister;
  result.precision = Precision::High;
  return result;
}

Program program(Stage stage, const std::string& file) {
  Program result;
  result.stage = stage;
  result.files.push_back(file);
  return result;
}

ShaderPair pair_of(const std::string& vertex_text, const std::string& fragment_text) {
  ShaderPair pair;
  pair.vertex = file_source("s.vert", vertex_text);
  pair.fragment = file_source("s.frag", fragment_text);
  return pair;
}

TEST(CheckInterface, MatchingVaryingsAreQuiet) {
  Program vertex = program(Stage::Vertex, "s.vert");
  Program fragment = program(Stage::Fragment, "s.frag");
  vertex.varyings.push_back(variable("point_color", vector_type(3), 1));
  fragment.varyings.push_back(variable("point_color", vector_type(3), 1));
  EXPECT_TRUE(check_interface(vertex, fragment, pair_of("varying vec3 point_color;\n", "varying vec3 point_color;\n")).empty());
}

TEST(CheckInterface, FragmentVaryingMissingFromTheVertexShader) {
  Program vertex = program(Stage::Vertex, "s.vert");
  Program fragment = program(Stage::Fragment, "s.frag");
  fragment.varyings.push_back(variable("normal_vector", vector_type(3), 2));
  ShaderPair sources = pair_of("void main() {}\n", "varying vec3 point_color;\nvarying vec3 normal_vector;\n");
  std::vector<Diagnostic> diagnostics = check_interface(vertex, fragment, sources);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].severity, Diagnostic::Severity::Error);
  EXPECT_EQ(diagnostics[0].file, "s.frag");
  EXPECT_EQ(diagnostics[0].line, 2u);
  EXPECT_EQ(diagnostics[0].source_line, "varying vec3 normal_vector;");
  EXPECT_TRUE(contains(diagnostics[0].message, "not in the vertex shader")) << diagnostics[0].message;
  EXPECT_TRUE(contains(diagnostics[0].hint, "varying vec3 normal_vector;")) << diagnostics[0].hint;

  // Declared but never read: WebGL links, so only a warning.
  fragment.varyings[0].first_register = kNoRegister;
  diagnostics = check_interface(vertex, fragment, sources);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].severity, Diagnostic::Severity::Warning);
}

TEST(CheckInterface, TypeMismatchIsAnError) {
  Program vertex = program(Stage::Vertex, "s.vert");
  Program fragment = program(Stage::Fragment, "s.frag");
  vertex.varyings.push_back(variable("point_position", vector_type(4), 1));
  fragment.varyings.push_back(variable("point_position", vector_type(3), 1));
  std::vector<Diagnostic> diagnostics =
      check_interface(vertex, fragment, pair_of("varying vec4 point_position;\n", "varying vec3 point_position;\n"));
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].severity, Diagnostic::Severity::Error);
  EXPECT_TRUE(contains(diagnostics[0].message, "is vec3 in the fragment shader but vec4 in the vertex shader"))
      << diagnostics[0].message;
}

TEST(CheckInterface, VertexOutputNobodyReadsAndInputNobodyWrites) {
  Program vertex = program(Stage::Vertex, "s.vert");
  Program fragment = program(Stage::Fragment, "s.frag");
  vertex.varyings.push_back(variable("normal_vector", vector_type(3), 3));
  vertex.varyings.push_back(variable("point_color", vector_type(3), 4, /*used=*/false));
  fragment.varyings.push_back(variable("point_color", vector_type(3), 1));
  std::vector<Diagnostic> diagnostics =
      check_interface(vertex, fragment, pair_of("\n\nvarying vec3 normal_vector;\nvarying vec3 point_color;\n",
                                                "varying vec3 point_color;\n"));
  ASSERT_EQ(diagnostics.size(), 2u);
  for (const Diagnostic& diagnostic : diagnostics) {
    EXPECT_EQ(diagnostic.severity, Diagnostic::Severity::Warning);
    EXPECT_EQ(diagnostic.file, "s.vert");
  }
  EXPECT_TRUE(contains(diagnostics[0].message, "'point_color' is read by the fragment shader but the vertex shader never writes it"));
  EXPECT_EQ(diagnostics[0].line, 4u);
  EXPECT_TRUE(contains(diagnostics[1].message, "'normal_vector' is written by the vertex shader but the fragment shader never declares it"));
  EXPECT_EQ(diagnostics[1].line, 3u);
}

TEST(CheckInterface, UniformPrecisionMustMatchButPreludeUniformsAreSkipped) {
  Program vertex = program(Stage::Vertex, "s.vert");
  Program fragment = program(Stage::Fragment, "s.frag");
  Variable light = variable("light_position", vector_type(3), 1);
  vertex.uniforms.push_back(light);
  light.precision = Precision::Medium;
  fragment.uniforms.push_back(light);
  Variable camera = variable("cameraPosition", vector_type(3), 0);
  camera.from_prelude = true;
  vertex.uniforms.push_back(camera);
  camera.type = vector_type(4);  // never true of the prelude, but it must not be reported
  fragment.uniforms.push_back(camera);
  std::vector<Diagnostic> diagnostics =
      check_interface(vertex, fragment, pair_of("uniform vec3 light_position;\n", "uniform vec3 light_position;\n"));
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].severity, Diagnostic::Severity::Error);
  EXPECT_TRUE(contains(diagnostics[0].message, "mediump in the fragment shader but highp in the vertex shader"))
      << diagnostics[0].message;
}

}  // namespace
}  // namespace glint

// --- end to end, through compile_pair ---------------------------------------

namespace glint {
namespace {

MaterialOptions lecture_material() {
  MaterialOptions options;
  options.vertex_colors = true;  // the lecture's THREE.VertexColors
  return options;
}

const Diagnostic* first_error(const CompiledPair& compiled) {
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    if (diagnostic.severity == Diagnostic::Severity::Error) {
      return &diagnostic;
    }
  }
  return nullptr;
}

TEST(EndToEnd, LectureHintReportsVAtThePageLine) {
  ShaderPair pair = load_page(kPages + "lecture_hint.html#phong.vert,phong.frag");
  CompiledPair compiled = compile_pair(pair, lecture_material());
  ASSERT_FALSE(compiled.ok());
  const Diagnostic* error = first_error(compiled);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->file, kPages + "lecture_hint.html");
  EXPECT_EQ(error->line, page_line(pair.fragment, "dot( R, V )"));
  EXPECT_EQ(error->column, error->source_line.find("V )") + 1);
  EXPECT_EQ(error->message, "'V': undeclared identifier");
  EXPECT_TRUE(contains(error->hint, "used in PhongReflection")) << error->hint;
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    EXPECT_FALSE(contains(diagnostic.message, "'dot'")) << diagnostic.message;
  }
}

TEST(EndToEnd, LectureHintReportsVoidMainParen) {
  ShaderPair pair = load_page(kPages + "lecture_hint.html#shader.vert,shader.frag");
  CompiledPair compiled = compile_pair(pair, lecture_material());
  ASSERT_FALSE(compiled.ok());
  const Diagnostic* error = first_error(compiled);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->line, page_line(pair.fragment, "void main("));
  EXPECT_EQ(error->source_line, "     void main(");
  EXPECT_TRUE(contains(error->hint, "add ')'")) << error->hint;
  std::string shown = format_diagnostic(*error);
  EXPECT_TRUE(contains(shown, ":" + std::to_string(error->line) + ":16: error: ")) << shown;
}

TEST(EndToEnd, JapaneseCommentsCrlfAndBomCompile) {
  CompiledPair compiled = compile_pair(load_page(kPages + "one_pair_bom_crlf.html"), lecture_material());
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    ADD_FAILURE() << format_diagnostic(diagnostic);
  }
  EXPECT_TRUE(compiled.ok());
}

TEST(EndToEnd, MismatchedPairFailsTheLinkCheck) {
  std::string page = kPages + "several_pairs.html";
  ShaderPair pair = load_page(page + "#gouraud.vert,phong.frag");
  CompiledPair compiled = compile_pair(pair, lecture_material());
  ASSERT_FALSE(compiled.ok());
  const Diagnostic* error = first_error(compiled);
  ASSERT_NE(error, nullptr);
  EXPECT_TRUE(contains(error->message, "varying 'normal_vector' is declared in the fragment shader but not in the vertex shader"))
      << error->message;
  EXPECT_EQ(error->line, page_line(pair.fragment, "varying vec3 normal_vector;"));
  bool warned = false;
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    warned = warned || (diagnostic.severity == Diagnostic::Severity::Warning && contains(diagnostic.message, "'point_color'"));
  }
  EXPECT_TRUE(warned);
}

TEST(EndToEnd, FullWidthSpaceIsExplained) {
  CompiledPair compiled = compile_pair(load_page(kPages + "fullwidth.html"), lecture_material());
  ASSERT_FALSE(compiled.ok());
  const Diagnostic* error = first_error(compiled);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->line, 4u);
  EXPECT_TRUE(contains(error->message, "U+3000")) << error->message;
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(AddHints, RedeclaringAPreludeNameAndAMissingMain) {
  ShaderSource redeclared = file_source("r.vert", "uniform mat4 modelViewMatrix;\nattribute vec3 position;\nvoid main()\n{\n"
                                                  "    gl_Position = modelViewMatrix * vec4( position, 1.0 );\n}\n");
  std::vector<Diagnostic> diagnostics =
      diagnose("ERROR: 1:1: 'modelViewMatrix' : redefinition \nERROR: 1 compilation errors.  No code generated.\n\n",
               redeclared, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].column, 14u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "three.js already declares 'uniform mat4 modelViewMatrix;'")) << diagnostics[0].hint;

  ShaderSource misspelled = file_source("m.vert", "void mian()\n{\n    gl_Position = vec4( 1.0 );\n}\n");
  diagnostics = diagnose("ERROR: Linking vertex stage: Missing entry point: Each stage requires one entry point\n",
                         misspelled, Stage::Vertex, 1);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 0u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "did you mean 'main' where you wrote 'mian' (line 1)?")) << diagnostics[0].hint;
}

TEST(AddHints, ConstructorsAndSwizzles) {
  ShaderSource constructor = file_source("c.vert", "void main()\n{\n    vec3 v = vec3( 1.0, 2.0 );\n    gl_Position = vec4( v, 1.0 );\n}\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:3: 'constructor' : not enough data provided for construction \n"
      "ERROR: 1:3: '=' :  cannot convert from ' const float' to ' temp highp 3-component vector of float'\n"
      "ERROR: 1:3: '' : compilation terminated \nERROR: 3 compilation errors.  No code generated.\n\n",
      constructor, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);  // the cascaded '=' is dropped
  EXPECT_EQ(diagnostics[0].message, "not enough data provided for construction");
  EXPECT_EQ(diagnostics[0].column, 14u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "exactly 3 components")) << diagnostics[0].hint;

  ShaderSource swizzle = file_source("s.vert", "void main()\n{\n    vec3 v = vec3( 1.0 );\n    gl_Position = vec4( v.xyzw );\n}\n");
  diagnostics = diagnose("ERROR: 1:4: 'xyzw' : vector swizzle selection out of range \n", swizzle, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].column, 27u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "'v' is a vec3: it has only the components x, y, z")) << diagnostics[0].hint;
}

TEST(EndToEnd, VaryingNeverWrittenAndRawUniformPrecision) {
  ShaderPair pair;
  pair.vertex = file_source("n.vert", "varying vec3 point_color;\nvoid main()\n{\n    gl_Position = vec4( position, 1.0 );\n}\n");
  pair.fragment = file_source("n.frag", "varying vec3 point_color;\nvoid main()\n{\n    gl_FragColor = vec4( point_color, 1.0 );\n}\n");
  CompiledPair compiled = compile_pair(pair, MaterialOptions{});
  EXPECT_TRUE(compiled.ok());
  ASSERT_EQ(compiled.diagnostics.size(), 1u);
  EXPECT_EQ(compiled.diagnostics[0].severity, Diagnostic::Severity::Warning);
  EXPECT_EQ(compiled.diagnostics[0].file, "n.vert");
  EXPECT_TRUE(contains(compiled.diagnostics[0].message, "never writes it")) << compiled.diagnostics[0].message;

  ShaderPair raw;
  raw.vertex = file_source("r.vert", "attribute vec3 position;\nuniform vec3 light_position;\nvoid main()\n{\n"
                                     "    gl_Position = vec4( position + light_position, 1.0 );\n}\n");
  raw.fragment = file_source("r.frag", "precision mediump float;\nuniform vec3 light_position;\nvoid main()\n{\n"
                                       "    gl_FragColor = vec4( light_position, 1.0 );\n}\n");
  MaterialOptions options;
  options.raw = true;
  compiled = compile_pair(raw, options);
  ASSERT_FALSE(compiled.ok());
  const Diagnostic* error = first_error(compiled);
  ASSERT_NE(error, nullptr);
  EXPECT_EQ(error->line, 2u);
  EXPECT_TRUE(contains(error->message, "mediump in the fragment shader but highp in the vertex shader")) << error->message;
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Bad input never crashes: logs with odd numbers and fragments, over odd sources.
TEST(Robustness, GarbageLogsAndSourcesNeverCrash) {
  const std::string pieces[] = {"ERROR: ", "WARNING: ", "1:", "0:", "99999:", "4294967295:", "7:", "'", "' : ", "V",
                                "''", " syntax error, unexpected ", "LEFT_BRACE", "RIGHT_PAREN", "end of file",
                                ", expecting RIGHT_PAREN", "COMMA or SEMICOLON", "undeclared identifier", "\n", "\"",
                                "l-value required \"x\" (can't modify a uniform)", "no matching overloaded function found",
                                "\x80", "xyzw", "vector swizzle selection out of range", "constructor", "redefinition",
                                "Missing entry point", "for construction", "cannot convert from ' const int' to"};
  const std::string texts[] = {"", "\n", "(", "{{{", "}}}", "void main(\n{\n", "/* unclosed", "日本\t\x80\n)))",
                               "vec3 x = V;\n  // V\n", " \n\t\n"};
  uint32_t state = 12345;
  auto next = [&state]() {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (int round = 0; round < 3000; ++round) {
    std::string log;
    int count = 1 + static_cast<int>(next() % 12);
    for (int k = 0; k < count; ++k) {
      log += pieces[next() % std::size(pieces)];
    }
    ShaderSource source = file_source("g.frag", texts[next() % std::size(texts)]);
    source.first_line = 1 + next() % 3;
    source.first_column = 1 + next() % 40;
    Stage stage = next() % 2 == 0 ? Stage::Vertex : Stage::Fragment;
    std::vector<Diagnostic> diagnostics = parse_glslang_log(log, source, stage, static_cast<int>(next() % 2));
    add_hints(diagnostics, source, stage);
    for (const Diagnostic& diagnostic : diagnostics) {
      EXPECT_LE(diagnostic.line, last_student_line(source)) << log;
      EXPECT_FALSE(format_diagnostic(diagnostic).empty());
    }
  }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(AddHints, UnclosedParenOnTheSameLine) {
  ShaderSource source = file_source("p.vert", "void main()\n{\n    gl_Position = vec4( position, 1.0 );\n"
                                              "    if ( position.x > 0.0 {\n    }\n}\n");
  std::vector<Diagnostic> diagnostics =
      diagnose("ERROR: 1:4: '' :  syntax error, unexpected LEFT_BRACE, expecting RIGHT_PAREN or COMMA\n", source, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 4u);
  EXPECT_EQ(diagnostics[0].column, 27u);  // the '{' glslang stopped at
  EXPECT_EQ(diagnostics[0].hint, "the '(' at column 8 is never closed: add ')' before '{'");
}

TEST(AddHints, UnclosedParameterList) {
  ShaderSource source = file_source("f.vert", "vec3 f( vec3 a, vec3 b // 引数\n{\n  return a;\n}\n");
  std::vector<Diagnostic> diagnostics =
      diagnose("ERROR: 1:2: '' :  syntax error, unexpected LEFT_BRACE, expecting RIGHT_PAREN\n", source, Stage::Vertex);
  ASSERT_EQ(diagnostics.size(), 1u);
  EXPECT_EQ(diagnostics[0].line, 1u);
  EXPECT_EQ(diagnostics[0].column, 23u);  // after "b", not after the comment
  EXPECT_TRUE(contains(diagnostics[0].hint, "(e.g. `vec3 f( vec3 a, vec3 b)`)")) << diagnostics[0].hint;
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(AddHints, UndeclaredExampleFitsTheShader) {
  ShaderSource source = file_source("s.frag", "float Spec( vec3 R )\n{\n    return dot( R, V );\n}\n"
                                              "void main() { gl_FragColor = vec4( L, 1.0 ); }\n");
  std::vector<Diagnostic> diagnostics = diagnose(
      "ERROR: 1:3: 'V' : undeclared identifier \nERROR: 1:5: 'L' : undeclared identifier \n", source, Stage::Fragment);
  ASSERT_EQ(diagnostics.size(), 2u);
  EXPECT_TRUE(contains(diagnostics[0].hint, "'V' is used in Spec but never declared")) << diagnostics[0].hint;
  EXPECT_TRUE(contains(diagnostics[0].hint, "with P the view-space position")) << diagnostics[0].hint;
  EXPECT_TRUE(contains(diagnostics[1].hint, "'L' is used in main but never declared")) << diagnostics[1].hint;
  EXPECT_TRUE(contains(diagnostics[1].hint, "e.g. vec3 L = ...;")) << diagnostics[1].hint;
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// --- hints that name the fix, through compile_pair (real glslang) ----------

const char* const kRawVertex = "attribute vec3 position;\nvoid main() { gl_Position = vec4( position, 1.0 ); }\n";
const char* const kRawFragment = "precision mediump float;\nvoid main() { gl_FragColor = vec4( 1.0 ); }\n";

// The first error of the pair, compiled as a RawShaderMaterial unless `shader_material`.
Diagnostic first_error_of(const std::string& vertex, const std::string& fragment, bool shader_material = false) {
  ShaderPair pair;
  pair.vertex = file_source("s.vert", vertex);
  pair.fragment = file_source("s.frag", fragment);
  MaterialOptions options;
  options.raw = !shader_material;
  CompiledPair compiled = compile_pair(pair, options);
  for (const Diagnostic& diagnostic : compiled.diagnostics)
    if (diagnostic.severity == Diagnostic::Severity::Error) return diagnostic;
  ADD_FAILURE() << "no error";
  return {};
}

TEST(Hints, VaryingDeclaredOnlyByTheOtherStageIsCopiedFromIt) {
  const std::string vertex = "attribute vec3 position;\nvarying highp vec3 normal_vector;\nvarying vec2 uvs[2];\n"
                             "void main() { normal_vector = position; uvs[0] = uvs[1] = position.xy;\n"
                             "  gl_Position = vec4( position, 1.0 ); }\n";
  Diagnostic error = first_error_of(vertex, "precision mediump float;\nvoid main() {\n"
                                            "  gl_FragColor = vec4( normal_vector, 1.0 ); }\n");
  EXPECT_EQ(error.line, 3u);
  EXPECT_TRUE(contains(error.hint, "declare `varying highp vec3 normal_vector;` here")) << error.hint;
  EXPECT_TRUE(contains(error.hint, "the vertex shader (line 2) declares it")) << error.hint;
  error = first_error_of(vertex, "precision mediump float;\nvoid main() { gl_FragColor = vec4( uvs[1], 0.0, 1.0 ); }\n");
  EXPECT_TRUE(contains(error.hint, "declare `varying vec2 uvs[2];` here")) << error.hint;

  // The other way round, and in GLSL ES 3.00's words.
  error = first_error_of("attribute vec3 position;\nvoid main() { point_color = vec4( 1.0 ); gl_Position = vec4( position, 1.0 ); }\n",
                         "precision mediump float;\nvarying lowp vec4 point_color;\nvoid main() { gl_FragColor = point_color; }\n");
  EXPECT_TRUE(contains(error.hint, "declare `varying lowp vec4 point_color;` here")) << error.hint;
  error = first_error_of("#version 300 es\nin vec3 position;\nout vec3 v;\nvoid main() { v = position; gl_Position = vec4( position, 1.0 ); }\n",
                         "#version 300 es\nprecision mediump float;\nout vec4 color;\nvoid main() { color = vec4( v, 1.0 ); }\n");
  EXPECT_TRUE(contains(error.hint, "declare `in vec3 v;` here")) << error.hint;
}

TEST(Hints, UndeclaredSamplerGetsItsUniform) {
  Diagnostic error = first_error_of(kRawVertex, "precision mediump float;\nvoid main() { gl_FragColor = texture2D( tex, vec2( 0.5 ) ); }\n");
  EXPECT_TRUE(contains(error.hint, "declare `uniform sampler2D tex;`")) << error.hint;
  error = first_error_of(kRawVertex, "precision mediump float;\nvoid main() { gl_FragColor = textureCube( env, vec3( 1.0 ) ); }\n");
  EXPECT_TRUE(contains(error.hint, "declare `uniform samplerCube env;`")) << error.hint;
}

TEST(Hints, TheOtherGlslVersionIsNamedWithWhatToWrite) {
  struct Case {
    std::string vertex, fragment, hint;
  };
  const std::string es3_vertex = "#version 300 es\nin vec3 position;\nvoid main() { gl_Position = vec4( position, 1.0 ); }\n";
  const Case cases[] = {
      {es3_vertex, "#version 300 es\nprecision mediump float;\nvoid main() { gl_FragColor = vec4( 1.0 ); }\n",
       "delete the '#version 300 es' line; to stay with GLSL ES 3.00, declare `out vec4 fragColor;`"},
      {es3_vertex, "#version 300 es\nprecision mediump float;\nuniform sampler2D map;\nout vec4 c;\n"
                   "void main() { c = texture2D( map, vec2( 0.5 ) ); }\n",
       "call texture() instead"},
      {es3_vertex, "#version 300 es\nprecision mediump float;\nvarying vec3 v_pos;\nout vec4 c;\nvoid main() { c = vec4( v_pos, 1.0 ); }\n",
       "write `in vec3 v_pos;` instead"},
      {kRawVertex, "precision mediump float;\nin vec3 v_pos;\nvoid main() { gl_FragColor = vec4( v_pos, 1.0 ); }\n",
       "write `varying vec3 v_pos;`"},
      {kRawVertex, "precision mediump float;\nout vec4 fragColor;\nvoid main() { fragColor = vec4( 1.0 ); }\n",
       "delete this line and write gl_FragColor where you wrote fragColor"},
      {"in vec3 position;\nvoid main() { gl_Position = vec4( position, 1.0 ); }\n", kRawFragment,
       "write `attribute vec3 position;`, or for a ShaderMaterial delete the line"},
      {"attribute vec3 position;\nout vec3 v;\nvoid main() { v = position; gl_Position = vec4( position, 1.0 ); }\n",
       kRawFragment, "write `varying vec3 v;`"},
      {kRawVertex, "precision mediump float;\nuniform samplerCube env;\nvoid main() { gl_FragColor = texture( env, vec3( 1.0 ) ); }\n",
       "call textureCube() instead"},
      {kRawVertex, "#version 300\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4( 1.0 ); }\n",
       "write '#version 300 es' for GLSL ES 3.00, or delete the line"},
  };
  for (const Case& shader_case : cases) {
    Diagnostic error = first_error_of(shader_case.vertex, shader_case.fragment);
    EXPECT_TRUE(contains(error.hint, shader_case.hint)) << error.message << "\n" << error.hint;
    EXPECT_TRUE(contains(error.hint, "three.js r92")) << error.hint;
    EXPECT_FALSE(contains(error.hint, "did you mean")) << error.hint;
  }
}

TEST(Hints, NoSuggestionThatCannotBeTheFix) {
  // gl_FragCoord is the fragment shader's: the vertex shader cannot use it.
  Diagnostic error = first_error_of("attribute vec3 position;\nvoid main() { vec4 c = gl_FragCord; gl_Position = c; }\n", kRawFragment);
  EXPECT_FALSE(contains(error.hint, "did you mean")) << error.hint;
  EXPECT_TRUE(contains(error.hint, "gl_FragCoord exists only in the fragment shader")) << error.hint;
  error = first_error_of(kRawVertex, "precision mediump float;\nvoid main() { gl_FragColor = vec4( gl_PointSiz ); }\n");
  EXPECT_FALSE(contains(error.hint, "did you mean")) << error.hint;
  // normal_ is never declared either, so it cannot replace Normal.
  ShaderPair pair;
  pair.vertex = file_source("s.vert", kRawVertex);
  pair.fragment = file_source("s.frag", "precision mediump float;\nvoid main() {\n  float a = Normal.x;\n"
                                        "  float b = normal_.y;\n  gl_FragColor = vec4( a + b );\n}\n");
  MaterialOptions raw;
  raw.raw = true;
  CompiledPair compiled = compile_pair(pair, raw);
  ASSERT_EQ(compiled.diagnostics.size(), 1u) << compiled.diagnostics.back().message;  // the 'scalar swizzle' follow-on is dropped
  EXPECT_FALSE(contains(compiled.diagnostics[0].hint, "normal_")) << compiled.diagnostics[0].hint;
  // A declared name still is one.
  error = first_error_of(kRawVertex, "precision mediump float;\nuniform vec3 light_color;\n"
                                     "void main() { gl_FragColor = vec4( light_colour, 1.0 ); }\n");
  EXPECT_TRUE(contains(error.hint, "did you mean 'light_color'?")) << error.hint;
}

// The case note belongs only where case is all that differs.
TEST(AddHints, AMisspellingIsNotCalledACaseMistake) {
  const Diagnostic error = first_error_of(kRawVertex, "precision mediump float;\nuniform vec3 light_color;\n"
                                                      "void main() { gl_FragColour = vec4( light_color, 1.0 ); }\n");
  EXPECT_TRUE(contains(error.hint, "did you mean 'gl_FragColor'?")) << error.hint;
  EXPECT_FALSE(contains(error.hint, "case")) << error.hint;
}

}  // namespace
}  // namespace glint
