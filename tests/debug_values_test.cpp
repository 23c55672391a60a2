// The debugger's values, below the command language: how it reads an
// expression's text (assignments, calls, constants), the value history,
// running the shader's own functions, and recording an invocation again
// with a value set part way through.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tools/debug/expression_text.h"
#include "tools/debug/function_call.h"
#include "tools/debug/recording.h"
#include "tools/debug/value_history.h"

namespace {

using namespace glint;

const std::filesystem::path kDataDir = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "data" / "debug";

TEST(DebugExpressionText, FindsTheAssignmentAtTheTopLevelOnly) {
  AssignmentText assignment;
  EXPECT_FALSE(split_assignment("a == b", assignment));
  EXPECT_FALSE(split_assignment("a <= b || a >= c || a != d", assignment));
  EXPECT_FALSE(split_assignment("f(a == b)", assignment));
  ASSERT_TRUE(split_assignment("x = y == z", assignment));
  EXPECT_EQ(assignment.target, "x");
  EXPECT_EQ(assignment.operation, "=");
  EXPECT_EQ(assignment.value, "y == z");
  ASSERT_TRUE(split_assignment("m.kd += 0.25", assignment));
  EXPECT_EQ(assignment.target, "m.kd");
  EXPECT_EQ(assignment.operation, "+=");
  EXPECT_EQ(assignment.value, "0.25");
  ASSERT_TRUE(split_assignment("weights[i == 1 ? 0 : 1] = 2.0", assignment));
  EXPECT_EQ(assignment.target, "weights[i == 1 ? 0 : 1]");
}

TEST(DebugExpressionText, ReadsTheTargetsAccessors) {
  std::string name, error;
  std::vector<Accessor> accessors;
  ASSERT_TRUE(parse_target("lights[i + 1].color.rg", name, accessors, error)) << error;
  EXPECT_EQ(name, "lights");
  ASSERT_EQ(accessors.size(), 3u);
  EXPECT_TRUE(accessors[0].index);
  EXPECT_EQ(accessors[0].text, "i + 1");
  EXPECT_EQ(accessors[1].text, "color");
  EXPECT_EQ(accessors[2].text, "rg");
  EXPECT_FALSE(parse_target("N + L", name, accessors, error));
  EXPECT_FALSE(parse_target("2.0", name, accessors, error));
}

TEST(DebugExpressionText, FindsTheOutermostCallsOfTheShadersFunctions) {
  const auto is_function = [](const std::string& name) { return name == "lambert" || name == "tint"; };
  const std::string text = "tint(c, lambert(N, L)) + lambert(normalize(N), m.lambert) + dot(N, L)";
  const std::vector<CallText> calls = find_calls(text, is_function);
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0].name, "tint");
  EXPECT_EQ(text.substr(calls[0].begin, calls[0].end - calls[0].begin), "tint(c, lambert(N, L))");
  EXPECT_EQ(calls[0].arguments, (std::vector<std::string>{"c", "lambert(N, L)"}));
  EXPECT_EQ(calls[1].arguments, (std::vector<std::string>{"normalize(N)", "m.lambert"}));
  EXPECT_TRUE(find_calls("lambert(N, L", is_function).empty());
}

TEST(DebugExpressionText, ConstantsStandForTheirInitializers) {
  const std::string shader =
      "precision highp float;\n"
      "// const float commented = 1.0;\n"
      "const float shininess = 20.0, half_shininess = shininess / 2.0;\n"
      "const vec3 up = vec3( 0.0, 1.0, 0.0 );\n"
      "float f( float x ) { const float inner = 3.0; return x * inner; }\n";
  const std::vector<FileConstant> constants = file_constants(shader);
  ASSERT_EQ(constants.size(), 3u);
  EXPECT_EQ(constants[0].name, "shininess");
  EXPECT_EQ(constants[1].initializer, "shininess / 2.0");
  EXPECT_EQ(constants[2].initializer, "vec3( 0.0, 1.0, 0.0 )");
  const auto none = [](const std::string&) { return false; };
  EXPECT_EQ(substitute_constants("half_shininess * up.y", constants, none),
            "((20.0) / 2.0) * (vec3( 0.0, 1.0, 0.0 )).y");
  // A local of the same name hides the constant, and a field is no constant.
  EXPECT_EQ(substitute_constants("up + m.up", constants, [](const std::string& name) { return name == "up"; }),
            "up + m.up");
}

Evaluation float_value(float value) {
  Evaluation evaluation;
  evaluation.type.base = Type::Base::Float;
  evaluation.kinds = {ScalarKind::Float};
  Scalar scalar;
  scalar.f = value;
  evaluation.lanes = {{scalar}};
  return evaluation;
}

TEST(DebugValueHistory, NamesValuesAsGdbDoes) {
  ValueHistory history;
  std::vector<BoundValue> bound;
  std::string text = "$", error;
  EXPECT_FALSE(history.bind(text, bound, error));
  EXPECT_NE(error.find("empty"), std::string::npos);
  for (float value : {1.0f, 2.0f, 3.0f}) history.add(float_value(value), 0);
  text = "$ + $$ * $$2 + $1";
  ASSERT_TRUE(history.bind(text, bound, error)) << error;
  EXPECT_EQ(text, "glint_value_3 + glint_value_2 * glint_value_1 + glint_value_1");
  ASSERT_EQ(bound.size(), 3u);
  EXPECT_EQ(bound[0].lanes[0][0].f, 3.0f);
  text = "$4";
  EXPECT_FALSE(history.bind(text, bound, error));
  EXPECT_EQ(error, "History has not yet reached $4.");
  text = "$$3";
  EXPECT_FALSE(history.bind(text, bound, error));
  text = "$color";
  EXPECT_FALSE(history.bind(text, bound, error));
  EXPECT_NE(error.find("'$color'"), std::string::npos);
}

// The page's fragment at (40, 30), recorded as glint debug records it.
struct RecordedPhong : ::testing::Test {
  void SetUp() override {
    scene.input = (kDataDir / "phong_wrong_view.html").string();
    scene.size = "64x64";
    loaded = load_scene_input(scene);
    ASSERT_TRUE(loaded.ok());
    recording = record_fragment(loaded, scene, ImagePixel{40, 30}, -1);
  }
  // The first step of `line` in PhongReflection.
  size_t position_of(uint32_t line) const {
    for (size_t at = 0; at < recording.trace.steps.size(); ++at) {
      if (recording.trace.steps[at].where.line == line) return at;
    }
    return recording.trace.steps.size();
  }
  const LocalVariable& local(const std::string& name) const {
    for (const LocalVariable& candidate : recording.program->locals) {
      if (candidate.variable.name == name && candidate.call != 0) return candidate;
    }
    return recording.program->locals.front();
  }
  std::vector<Scalar> registers_before(size_t position) const {
    std::vector<Scalar> registers = recording.trace.initial;
    for (size_t at = 0; at < position; ++at) apply_step(recording.trace.steps[at], registers);
    return registers;
  }
  SceneOptions scene;
  LoadedScene loaded;
  Recording recording;
};

TEST_F(RecordedPhong, AnEditThatChangesNothingRecordsTheSameRun) {
  const size_t position = position_of(45);
  ASSERT_LT(position, recording.trace.steps.size());
  const uint32_t dd = local("dd").variable.first_register;
  RegisterEdit edit;
  edit.position = position;
  edit.reg = dd;
  edit.value = registers_before(position)[dd];
  Recording replayed = recording;
  ASSERT_TRUE(replay_with_edits(replayed, {edit}));
  ASSERT_EQ(replayed.trace.steps.size(), recording.trace.steps.size());
  for (size_t at = 0; at < recording.trace.steps.size(); ++at) {
    const std::vector<TraceWrite>& before = recording.trace.steps[at].writes;
    const std::vector<TraceWrite>& after = replayed.trace.steps[at].writes;
    ASSERT_EQ(before.size(), after.size()) << "step " << at;
    for (size_t w = 0; w < before.size(); ++w) {
      EXPECT_EQ(before[w].reg, after[w].reg);
      EXPECT_EQ(before[w].after.u, after[w].after.u) << "step " << at << " write " << w;
    }
  }
  ASSERT_EQ(replayed.edits.size(), 1u);
  EXPECT_EQ(replayed.edits[0].before.u, edit.value.u);
}

TEST_F(RecordedPhong, LaterValuesFollowFromAnEditedOne) {
  // `float Id = m.kd * dd;` at line 45 runs with dd set to 0.25 just before it.
  const size_t position = position_of(45);
  const uint32_t dd = local("dd").variable.first_register;
  const uint32_t id = local("Id").variable.first_register;
  const uint32_t m = local("m").variable.first_register;
  const float kd = registers_before(position)[m + 1].f;
  RegisterEdit edit;
  edit.position = position;
  edit.reg = dd;
  edit.value.f = 0.25f;
  const float old_dd = registers_before(position)[dd].f;
  ASSERT_NE(old_dd, 0.25f);
  ASSERT_TRUE(replay_with_edits(recording, {edit}));
  EXPECT_EQ(recording.edits[0].before.f, old_dd);
  bool found = false;
  for (const TraceWrite& write : recording.trace.steps[position].writes) {
    if (write.reg != id) continue;
    EXPECT_EQ(write.after.f, kd * 0.25f);
    found = true;
  }
  EXPECT_TRUE(found) << "line 45 no longer writes Id";
}

// Going back over the statement that overwrites an edited variable must give the edited value back.
TEST_F(RecordedPhong, UndoingTheNextWriteRestoresTheEditedValue) {
  const size_t position = position_of(45);
  const uint32_t id = local("Id").variable.first_register;
  RegisterEdit edit;
  edit.position = position;
  edit.reg = id;
  edit.value.f = 7.0f;
  ASSERT_TRUE(replay_with_edits(recording, {edit}));
  bool found = false;
  for (const TraceWrite& write : recording.trace.steps[position].writes) {
    if (write.reg != id || found) continue;
    EXPECT_EQ(write.before.f, 7.0f);
    EXPECT_NE(write.after.f, 7.0f);
    found = true;
  }
  EXPECT_TRUE(found);
}

TEST_F(RecordedPhong, AnEditWhereTheRunNeverGoesIsRefused) {
  RegisterEdit edit;
  edit.position = recording.trace.steps.size() + 5;
  edit.reg = 0;
  const size_t steps = recording.trace.steps.size();
  EXPECT_FALSE(replay_with_edits(recording, {edit}));
  EXPECT_EQ(recording.trace.steps.size(), steps);
  EXPECT_TRUE(recording.edits.empty());
}

TEST_F(RecordedPhong, TheFunctionsCodeReturnsWhatTheShaderGot) {
  const Program& program = *recording.program;
  const ShaderSource& source = *recording.sources[1];
  const std::vector<ShaderFunction> functions =
      shader_functions(program, list_functions(source, Stage::Fragment, recording.material).functions);
  ASSERT_EQ(functions.size(), 1u);
  const ShaderFunction& phong = functions[0];
  EXPECT_EQ(phong.name, "PhongReflection");
  EXPECT_EQ(phong.return_type.glsl_name(), "vec3");
  ASSERT_EQ(phong.parameters.size(), 5u);
  // At main's line 64 the call has returned into shaded_color; run it again on its own arguments.
  const std::vector<Scalar> registers = registers_before(position_of(64));
  std::vector<std::vector<std::vector<Scalar>>> arguments;
  for (const Variable& parameter : phong.parameters) {
    std::vector<Scalar> value(registers.begin() + parameter.first_register,
                              registers.begin() + parameter.first_register + parameter.type.register_count());
    arguments.push_back({value});
  }
  const FunctionResult result = run_function(program, phong, {registers}, arguments, recording.execution);
  ASSERT_TRUE(result.error.empty()) << result.error;
  uint32_t shaded = kNoRegister;
  for (const LocalVariable& candidate : program.locals) {
    if (candidate.variable.name == "shaded_color") shaded = candidate.variable.first_register;
  }
  ASSERT_NE(shaded, kNoRegister);
  ASSERT_EQ(result.lanes.size(), 1u);
  for (uint32_t k = 0; k < 3; ++k) EXPECT_EQ(result.lanes[0][k].u, registers[shaded + k].u) << "component " << k;
  // Other arguments give another value, as the function computes it.
  std::vector<std::vector<std::vector<Scalar>>> dark = arguments;
  for (Scalar& component : dark[0][0]) component.f = 0.0f;
  const FunctionResult black = run_function(program, phong, {registers}, dark, recording.execution);
  ASSERT_TRUE(black.error.empty()) << black.error;
  for (uint32_t k = 0; k < 3; ++k) EXPECT_EQ(black.lanes[0][k].f, 0.0f);
}

TEST(DebugRecording, ABudgetStopKeepsEveryWholeStep) {
  SceneOptions scene;
  scene.input = (kDataDir / "endless_loop.html").string();
  scene.size = "64x64";
  scene.step_budget = 2000;
  LoadedScene loaded = load_scene_input(scene);
  ASSERT_TRUE(loaded.ok());
  const Recording recording = record_fragment(loaded, scene, ImagePixel{40, 30}, -1);
  EXPECT_TRUE(recording.draw_stopped);
  ASSERT_TRUE(recording.stop.stopped);
  EXPECT_EQ(recording.stop.budget, 2000u);
  EXPECT_EQ(recording.stop.where.line, 29u);
  ASSERT_FALSE(recording.stop.step.loop_iterations.empty());
  EXPECT_GT(recording.stop.step.loop_iterations.back(), 10u);
  // The statement it stopped in is not part of the recording, so no value is half made.
  EXPECT_TRUE(recording.stop.step.writes.empty());
  EXPECT_EQ(recording.quad_cursors.size(), recording.trace.steps.size() + 1);
  uint32_t instructions = 0;
  for (const TraceStep& step : recording.trace.steps) instructions += step.instructions;
  EXPECT_LE(instructions, 2000u);
}

}  // namespace
