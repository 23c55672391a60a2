// Unit tests of the lowering of glslang's AST to glint's IR: register
// layout, the interface lists, pruning, locations and the inlined calls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "frontend/frontend.h"
#include "frontend/parsed_stage.h"
#include "frontend/static_checks.h"
#include "interp/executor.h"
#include "tests/test_support.h"

namespace glint {
namespace {

const char* kVertex = "attribute vec4 corner;\nvoid main() { gl_Position = corner; }\n";

using testing_support::diagnostics_text;
CompiledPair compile(const std::string& vertex, const std::string& fragment, bool raw, uint32_t first_line = 1) {
  return testing_support::compile_sources(vertex, fragment, raw, first_line);
}

size_t count_ops(const Program& program, Op op) {
  return static_cast<size_t>(std::count_if(program.code.begin(), program.code.end(),
                                           [op](const Instruction& instruction) { return instruction.op == op; }));
}

TEST(Lowering, UniformsGetScalarizedRegisterRanges) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "uniform mat4 transform;\n"
                                  "uniform vec3 tint;\n"
                                  "uniform float weights[3];\n"
                                  "void main() { gl_FragColor = transform * vec4(tint, weights[2]); }\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  ASSERT_EQ(program.uniforms.size(), 3u);
  const Variable* transform = program.find_uniform("transform");
  const Variable* weights = program.find_uniform("weights");
  ASSERT_NE(transform, nullptr);
  ASSERT_NE(weights, nullptr);
  EXPECT_EQ(transform->type.register_count(), 16u);
  EXPECT_EQ(weights->type.array_size, 3u);
  EXPECT_EQ(program.find_uniform("tint")->declared.line, 3u);
  for (const Variable& uniform : program.uniforms) {
    ASSERT_NE(uniform.first_register, kNoRegister) << uniform.name;
    for (uint32_t i = 0; i < uniform.type.register_count(); ++i) {
      EXPECT_EQ(program.register_kinds[uniform.first_register + i], ScalarKind::Float);
    }
  }
  EXPECT_NE(program.builtins.frag_color, kNoRegister);
  EXPECT_EQ(program.builtins.frag_coord, kNoRegister);
}

TEST(Lowering, UnreadUniformsStayListedWithoutRegisters) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "uniform float used;\n"
                                  "uniform float unused;\n"
                                  "uniform float only_in_dead_code;\n"
                                  "float dead() { return only_in_dead_code; }\n"
                                  "void main() { gl_FragColor = vec4(used); }\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  ASSERT_EQ(program.uniforms.size(), 3u);
  EXPECT_NE(program.find_uniform("used")->first_register, kNoRegister);
  EXPECT_EQ(program.find_uniform("unused")->first_register, kNoRegister);
  EXPECT_EQ(program.find_uniform("only_in_dead_code")->first_register, kNoRegister);
  for (const InlineCall& call : program.calls) EXPECT_NE(call.display_name, "dead");
}

TEST(Lowering, PreludeNamesAreListedAndItsUnusedFunctionsDropped) {
  CompiledPair compiled = compile(
      "varying vec3 point_color;\n"
      "void main() {\n"
      "  point_color = uv.xyx;\n"
      "  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);\n"
      "}\n",
      "varying vec3 point_color;\n"
      "void main() { gl_FragColor = vec4(point_color, 1.0); }\n",
      false);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& vertex = compiled.vertex;
  const Variable* position = vertex.find_attribute("position");
  const Variable* normal = vertex.find_attribute("normal");
  ASSERT_NE(position, nullptr);
  ASSERT_NE(normal, nullptr);
  EXPECT_TRUE(position->from_prelude);
  EXPECT_NE(position->first_register, kNoRegister);
  EXPECT_EQ(normal->first_register, kNoRegister);
  const Variable* normal_matrix = vertex.find_uniform("normalMatrix");
  ASSERT_NE(normal_matrix, nullptr);
  EXPECT_TRUE(normal_matrix->from_prelude);
  EXPECT_EQ(normal_matrix->first_register, kNoRegister);
  EXPECT_NE(vertex.find_uniform("projectionMatrix")->first_register, kNoRegister);
  const Variable* varying = vertex.find_varying("point_color");
  ASSERT_NE(varying, nullptr);
  EXPECT_FALSE(varying->from_prelude);
  EXPECT_EQ(varying->declared.line, 1u);
  EXPECT_NE(vertex.builtins.position, kNoRegister);
  // The fragment prelude's tone mapping functions are never called.
  EXPECT_EQ(compiled.fragment.calls.size(), 1u);
  ASSERT_NE(compiled.fragment.find_varying("point_color"), nullptr);
}

TEST(Lowering, LocationsAreTheStudentsLinesWithAPreludePresent) {
  // The text starts on line 20 of its page, as a script block would.
  CompiledPair compiled = compile(
      "void main() {\n"
      "  vec4 p = modelViewMatrix * vec4(position, 1.0);\n"
      "  gl_Position = projectionMatrix * p;\n"
      "}\n",
      "void main() {\n  gl_FragColor = vec4(1.0);\n}\n", false, 20);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& vertex = compiled.vertex;
  std::vector<uint32_t> lines;
  for (const Instruction& instruction : vertex.code) {
    const SourceLocation& location = vertex.locations.at(instruction.location);
    EXPECT_EQ(location.file, 0u);
    lines.push_back(location.line);
  }
  EXPECT_NE(std::find(lines.begin(), lines.end(), 21u), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), 22u), lines.end());
  for (uint32_t line : lines) {
    EXPECT_TRUE(line == 0 || (line >= 20 && line <= 23)) << line;
  }
  // The multiply-adds of projectionMatrix * p are on line 22.
  for (const Instruction& instruction : vertex.code) {
    if (instruction.op == Op::FloatMultiply && instruction.dst > vertex.builtins.position) {
      EXPECT_GE(vertex.locations[instruction.location].line, 21u);
    }
  }
}

TEST(Lowering, VersionThreeHundredKeepsLineNumbersWithThePrelude) {
  CompiledPair compiled = compile(
      "#version 300 es\n"
      "void main() {\n"
      "  gl_Position = projectionMatrix * vec4(position, 1.0);\n"
      "}\n",
      "#version 300 es\n"
      "precision mediump float;\n"
      "out vec4 color;\n"
      "void main() { color = vec4(0.5); }\n",
      false);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  bool saw_line_3 = false;
  for (const Instruction& instruction : compiled.vertex.code) {
    saw_line_3 = saw_line_3 || compiled.vertex.locations[instruction.location].line == 3;
  }
  EXPECT_TRUE(saw_line_3);
  EXPECT_NE(compiled.fragment.builtins.frag_color, kNoRegister);
}

TEST(Lowering, MatrixTimesVectorExpandsToMultiplyAdds) {
  CompiledPair compiled = compile(
      "attribute vec4 corner;\nuniform mat4 m;\nvoid main() { gl_Position = m * corner; }\n",
      "precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); }\n", true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  EXPECT_EQ(count_ops(compiled.vertex, Op::FloatMultiply), 16u);
  EXPECT_EQ(count_ops(compiled.vertex, Op::FloatAdd), 12u);
  // result.x = m[0].x*v.x + m[1].x*v.y + ...: the first product reads m[0][0] and corner.x.
  const Variable* m = compiled.vertex.find_uniform("m");
  const Variable* corner = compiled.vertex.find_attribute("corner");
  for (const Instruction& instruction : compiled.vertex.code) {
    if (instruction.op != Op::FloatMultiply) continue;
    EXPECT_EQ(instruction.a, m->first_register);
    EXPECT_EQ(instruction.b, corner->first_register);
    break;
  }
}

TEST(Lowering, SwizzlesAndConstructorsAreRenames) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "uniform vec4 v;\n"
                                  "void main() { gl_FragColor = vec4(v.wz, v.y, 1.0).yxzw; }\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  size_t moves = count_ops(program, Op::Move);
  EXPECT_EQ(moves, 4u);
  EXPECT_EQ(program.code.size(), moves + count_ops(program, Op::Statement));
  uint32_t v = program.find_uniform("v")->first_register;
  uint32_t color = program.builtins.frag_color;
  for (const Instruction& instruction : program.code) {
    if (instruction.op == Op::Move && instruction.dst == color) EXPECT_EQ(instruction.a, v + 2);      // z
    if (instruction.op == Op::Move && instruction.dst == color + 1) EXPECT_EQ(instruction.a, v + 3);  // w
  }
}

TEST(Lowering, CallsAreInlinedWithTheirChain) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "float inner(float x) { return x * 2.0; }\n"
                                  "float outer(float x) { return inner(x) + inner(x + 1.0); }\n"
                                  "void main() {\n"
                                  "  gl_FragColor = vec4(outer(gl_FragCoord.x));\n"
                                  "}\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  ASSERT_EQ(program.calls.size(), 4u);  // main, outer, inner, inner
  EXPECT_EQ(program.calls[1].display_name, "outer");
  EXPECT_EQ(program.calls[1].parent, 0u);
  EXPECT_EQ(program.calls[1].call_site.line, 5u);
  EXPECT_EQ(program.calls[2].display_name, "inner");
  EXPECT_EQ(program.calls[2].parent, 1u);
  EXPECT_EQ(program.calls[2].call_site.line, 3u);
  EXPECT_EQ(count_ops(program, Op::CallBegin), 3u);
  EXPECT_EQ(count_ops(program, Op::CallEnd), 3u);
  size_t parameters = 0;
  for (const LocalVariable& local : program.locals) {
    if (local.is_parameter) {
      ++parameters;
      EXPECT_EQ(local.variable.name, "x");
      EXPECT_GT(local.end_pc, local.first_pc);
    }
  }
  EXPECT_EQ(parameters, 3u);
  // Code inside inner's second inlining says so.
  bool in_inner = false;
  for (const Instruction& instruction : program.code) {
    in_inner = in_inner || program.locations[instruction.location].call == 3;
  }
  EXPECT_TRUE(in_inner);
  Executor executor(program);
  executor.broadcast(program.builtins.frag_coord, Scalar{.f = 1.5f});
  ASSERT_FALSE(executor.run(1, ExecutionOptions{}).failed());
  EXPECT_FLOAT_EQ(executor.lanes(program.builtins.frag_color)[0].f, 3.0f + 5.0f);
}

TEST(Lowering, ConstantsAreShared) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "void main() {\n"
                                  "  float a = gl_FragCoord.x * 3.0;\n"
                                  "  float b = gl_FragCoord.y * 3.0;\n"
                                  "  gl_FragColor = vec4(a, b, 3.0, 3.0);\n"
                                  "}\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  size_t threes = 0;
  for (const Constant& constant : compiled.fragment.constants) {
    float value;
    std::memcpy(&value, &constant.bits, sizeof value);
    if (value == 3.0f) ++threes;
  }
  EXPECT_EQ(threes, 1u);
}

TEST(Lowering, StatementsAreMarked) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "void main() {\n"
                                  "  float a = gl_FragCoord.x;\n"
                                  "  a += 1.0;\n"
                                  "  gl_FragColor = vec4(a);\n"
                                  "}\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  std::vector<uint32_t> statement_lines;
  std::vector<int32_t> ids;
  for (const Instruction& instruction : program.code) {
    if (instruction.op != Op::Statement) continue;
    statement_lines.push_back(program.locations[instruction.location].line);
    ids.push_back(instruction.imm);
  }
  EXPECT_EQ(statement_lines, (std::vector<uint32_t>{3, 4, 5}));
  EXPECT_EQ(ids, (std::vector<int32_t>{0, 1, 2}));
}

TEST(Lowering, UnsupportedConstructsAreDiagnosticsOnTheirLine) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "uniform int which;\n"
                                  "void main() {\n"
                                  "  vec3 v = vec3(1.0); v.zyx[which] = 2.0;\n"
                                  "  gl_FragColor = vec4(v, 1.0);\n"
                                  "}\n",
                                  true);
  ASSERT_FALSE(compiled.ok());
  ASSERT_FALSE(compiled.diagnostics.empty());
  const Diagnostic& diagnostic = compiled.diagnostics.back();
  EXPECT_EQ(diagnostic.line, 4u);
  EXPECT_NE(diagnostic.message.find("swizzle"), std::string::npos) << diagnostic.message;
  EXPECT_EQ(diagnostic.file, "test.frag");
}

TEST(Lowering, DynamicIndexUsesIndexedOps) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "uniform vec3 colors[4];\n"
                                  "uniform int which;\n"
                                  "void main() {\n"
                                  "  vec3 c[2];\n"
                                  "  c[which] = colors[which];\n"
                                  "  gl_FragColor = vec4(c[which], 1.0);\n"
                                  "}\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  EXPECT_EQ(count_ops(program, Op::StoreIndexed), 3u);
  EXPECT_EQ(count_ops(program, Op::LoadIndexed), 6u);
  uint32_t colors = program.find_uniform("colors")->first_register;
  for (const Instruction& instruction : program.code) {
    if (instruction.op != Op::LoadIndexed) continue;
    EXPECT_EQ(instruction.a, colors);
    EXPECT_EQ(instruction.c, 4u);
    EXPECT_EQ(instruction.imm, 3);
    break;
  }
}

void set_uniform(Executor& executor, const Program& program, const std::string& name, std::vector<float> values) {
  const Variable* uniform = program.find_uniform(name);
  ASSERT_NE(uniform, nullptr) << name;
  if (uniform->first_register == kNoRegister) return;
  ASSERT_EQ(values.size(), uniform->type.register_count()) << name;
  for (size_t i = 0; i < values.size(); ++i) {
    executor.broadcast(uniform->first_register + static_cast<uint32_t>(i), Scalar{.f = values[i]});
  }
}

void set_attribute(Executor& executor, const Program& program, const std::string& name, std::vector<float> values) {
  const Variable* attribute = program.find_attribute(name);
  ASSERT_NE(attribute, nullptr) << name;
  ASSERT_NE(attribute->first_register, kNoRegister) << name;
  for (size_t i = 0; i < values.size(); ++i) {
    executor.broadcast(attribute->first_register + static_cast<uint32_t>(i), Scalar{.f = values[i]});
  }
}

// The lecture's Gouraud vertex shader, as a ShaderMaterial with vertexColors.
TEST(Lowering, LectureGouraudVertexShaderRuns) {
  ShaderPair pair;
  pair.vertex.file = "w06.html";
  pair.vertex.first_line = 12;
  pair.vertex.text =
      "    varying vec3 point_color;\n"
      "    varying vec4 point_position;\n"
      "    varying vec3 normal_vector;\n"
      "    uniform vec3 light_position;\n"
      "    vec3 LambertianReflection( vec3 C, vec3 L, vec3 N )\n"
      "    {\n"
      "        float ka = 0.4;\n"
      "        float kd = 0.6;\n"
      "        float dd = max( dot( N, L ), 0.0 );\n"
      "        float Ia = ka;\n"
      "        float Id = kd * dd;\n"
      "        return C * ( Ia + Id );\n"
      "    }\n"
      "    void main()\n"
      "    {\n"
      "        point_position = modelViewMatrix * vec4( position, 1.0 );\n"
      "        normal_vector = normalMatrix * normal;\n"
      "        vec3 C = color;\n"
      "        vec3 L = normalize( light_position - point_position.xyz );\n"
      "        vec3 N = normalize( normal_vector );\n"
      "        point_color = LambertianReflection( C, L, N );\n"
      "        gl_Position = projectionMatrix * point_position;\n"
      "    }\n";
  pair.fragment.file = "w06.html";
  pair.fragment.text =
      "varying vec3 point_color;\n"
      "void main() { gl_FragColor = vec4( point_color, 1.0 ); }\n";
  MaterialOptions options;
  options.vertex_colors = true;
  CompiledPair compiled = compile_pair(pair, options);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& vertex = compiled.vertex;
  ASSERT_EQ(vertex.calls.size(), 2u);
  EXPECT_EQ(vertex.calls[1].display_name, "LambertianReflection");
  EXPECT_EQ(vertex.calls[1].call_site.line, 32u);
  Executor executor(vertex);
  std::vector<float> identity4 = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  set_uniform(executor, vertex, "modelViewMatrix", identity4);
  set_uniform(executor, vertex, "projectionMatrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  set_uniform(executor, vertex, "normalMatrix", {1, 0, 0, 0, 1, 0, 0, 0, 1});
  set_uniform(executor, vertex, "light_position", {0.0f, 3.0f, 4.0f});
  set_attribute(executor, vertex, "position", {0.0f, 0.0f, 0.0f});
  set_attribute(executor, vertex, "normal", {0.0f, 0.0f, 1.0f});
  set_attribute(executor, vertex, "color", {1.0f, 0.5f, 0.25f});
  ASSERT_FALSE(executor.run(1, ExecutionOptions{}).failed());
  // L = (0, 0.6, 0.8), N = (0, 0, 1): dd = 0.8, so C * (0.4 + 0.48).
  const Variable* point_color = vertex.find_varying("point_color");
  ASSERT_NE(point_color, nullptr);
  const float expected[3] = {0.88f, 0.44f, 0.22f};
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(executor.lanes(point_color->first_register + i)[0].f, expected[i], 1e-6f);
  }
  EXPECT_FLOAT_EQ(executor.lanes(vertex.builtins.position + 3)[0].f, 1.0f);
  EXPECT_FLOAT_EQ(executor.lanes(vertex.builtins.position)[0].f, 0.0f);
}

TEST(Lowering, PreludeCodeIsMarkedAsThePreludes) {
  CompiledPair compiled = compile("void main() { gl_Position = vec4(position, 1.0); }\n",
                                  "void main() {\n  gl_FragColor = LinearToGamma(vec4(0.25), 2.0);\n}\n", false);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  ASSERT_EQ(program.calls.size(), 2u);
  EXPECT_EQ(program.calls[1].display_name, "LinearToGamma");
  EXPECT_EQ(program.calls[1].call_site.file, 0u);
  EXPECT_EQ(program.calls[1].call_site.line, 2u);
  ASSERT_EQ(program.files.size(), 2u);
  size_t in_prelude = 0;
  for (const Instruction& instruction : program.code) {
    const SourceLocation& location = program.locations[instruction.location];
    if (location.file == 1) {
      ++in_prelude;
      EXPECT_EQ(location.call, 1u);
    }
  }
  EXPECT_GT(in_prelude, 0u);
  Executor executor(program);
  ASSERT_FALSE(executor.run(1, ExecutionOptions{}).failed());
  // pow(0.25, 1 / 2) = 0.5; alpha passes through.
  EXPECT_NEAR(executor.lanes(program.builtins.frag_color)[0].f, 0.5f, 1e-6f);
  EXPECT_NEAR(executor.lanes(program.builtins.frag_color + 3)[0].f, 0.25f, 1e-6f);
}

TEST(Lowering, LoopsAndBranchesAreStructured) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float;\n"
                                  "void main() {\n"
                                  "  float s = 0.0;\n"
                                  "  for (int i = 0; i < 4; i++) { if (i == 1) continue; s += 1.0; }\n"
                                  "  gl_FragColor = vec4(s);\n"
                                  "}\n",
                                  true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  std::vector<Op> control;
  for (const Instruction& instruction : program.code) {
    if (op_group(instruction.op) == OpGroup::Control && instruction.op != Op::Statement) control.push_back(instruction.op);
  }
  EXPECT_EQ(control, (std::vector<Op>{Op::LoopBegin, Op::BreakIfFalse, Op::IfBegin, Op::Continue, Op::EndIf,
                                      Op::LoopContinue, Op::LoopEnd}));
  for (uint32_t pc = 0; pc < program.code.size(); ++pc) {
    const Instruction& instruction = program.code[pc];
    if (instruction.op == Op::LoopBegin) EXPECT_EQ(program.code.at(instruction.imm).op, Op::LoopEnd);
    if (instruction.op == Op::LoopEnd) EXPECT_EQ(program.code.at(instruction.imm).op, Op::LoopBegin);
    if (instruction.op == Op::IfBegin) EXPECT_EQ(program.code.at(instruction.imm).op, Op::EndIf);
  }
  Executor executor(program);
  ASSERT_FALSE(executor.run(1, ExecutionOptions{}).failed());
  EXPECT_FLOAT_EQ(executor.lanes(program.builtins.frag_color)[0].f, 3.0f);
}

TEST(Lowering, FragDataHasWebGlOneDrawBuffer) {
  CompiledPair compiled = compile(kVertex, "precision mediump float;\nvoid main() { gl_FragData[0] = vec4(1.0); }\n", true);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  EXPECT_EQ(compiled.fragment.builtins.frag_data_count, 1u);
  EXPECT_NE(compiled.fragment.builtins.frag_data, kNoRegister);
  EXPECT_EQ(compiled.fragment.builtins.frag_color, kNoRegister);
  CompiledPair second = compile(kVertex, "precision mediump float;\nvoid main() { gl_FragData[1] = vec4(1.0); }\n", true);
  EXPECT_FALSE(second.ok());
}

TEST(SharedParse, OneParseServesTheSameTextStageAndPreludeOnly) {
  const std::string text = "precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); }\n";
  MaterialOptions shader_material, raw;
  raw.raw = true;
  const std::shared_ptr<const ParsedStage> first = shared_parse(text, Stage::Fragment, shader_material);
  ASSERT_TRUE(first->ok()) << first->log();
  EXPECT_EQ(shared_parse(text, Stage::Fragment, shader_material), first);
  // Another prelude, stage or text is another parse.
  const std::shared_ptr<const ParsedStage> unprefixed = shared_parse(text, Stage::Fragment, raw);
  EXPECT_NE(unprefixed, first);
  EXPECT_EQ(unprefixed->student_string(), 0);
  EXPECT_EQ(first->student_string(), 1);
  EXPECT_FALSE(shared_parse(text, Stage::Vertex, shader_material)->ok());
  EXPECT_NE(shared_parse(text + "\n", Stage::Fragment, shader_material), first);
}

TEST(SharedParse, AWalkOfAKeptParseAfterOtherCompilesListsTheSame) {
  // glslang makes a walk's strings (a sampler's type name, a long callee's
  // name) in the pool of the shader the thread parsed last; here that is a
  // compile whose shader is gone, so the walk must bring a pool of its own.
  ShaderSource source;
  source.text =
      "precision mediump float;\n"
      "uniform sampler2D albedo_texture_of_the_knot;\n"
      "vec3 SampledLambertianReflectionOfTheKnot(sampler2D map, vec2 where) { return vec3(dot(texture2D(map, where).rgb, vec3(0.3))); }\n"
      "vec3 ShadeWithTheLambertianReflectionModel(vec2 where) {\n"
      "  return SampledLambertianReflectionOfTheKnot(albedo_texture_of_the_knot, where);\n"
      "}\n"
      "void main() { gl_FragColor = vec4(ShadeWithTheLambertianReflectionModel(gl_FragCoord.xy), 1.0); }\n";
  const MaterialOptions options;
  auto described = [](const FunctionListing& listing) {
    std::string text;
    for (const FunctionDefinition& function : listing.functions) {
      text += function.signature() + " @" + std::to_string(function.line) + ":";
      for (const FunctionCall& call : function.calls) text += " " + call.name + "@" + std::to_string(call.line);
      for (const GlobalRead& read : function.globals) text += " reads " + read.name;
      text += "\n";
    }
    return text;
  };
  const std::string first = described(list_functions(source, Stage::Fragment, options));
  ASSERT_NE(first.find("vec3 SampledLambertianReflectionOfTheKnot(sampler2D map, vec2 where) @3: dot@3"),
            std::string::npos)
      << first;
  ASSERT_NE(first.find("ShadeWithTheLambertianReflectionModel(vec2 where) @4: SampledLambertianReflectionOfTheKnot@5"),
            std::string::npos)
      << first;
  for (int round = 0; round < 3; ++round) {
    CompiledPair other = compile(kVertex, "precision mediump float;\nvoid main() { gl_FragColor = vec4(0.5); }\n", false);
    ASSERT_TRUE(other.ok()) << diagnostics_text(other);
    EXPECT_EQ(described(list_functions(source, Stage::Fragment, options)), first);
    EXPECT_TRUE(check_webgl_limitations(source, Stage::Fragment, options).empty());
  }
}

}  // namespace
}  // namespace glint
