// The trace recorder (interp/trace.h) on shaders compiled by the frontend:
// statements in order at the student's lines, values by name, loop
// iterations, branches, inline calls, replay forwards and backwards.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "frontend/frontend.h"
#include "interp/executor.h"
#include "interp/trace.h"

namespace {

using namespace glint;

const char* const kVertex = R"(varying vec3 v;
void main() {
    v = position;
    gl_Position = vec4(position, 1.0);
}
)";

const char* const kFragment = R"(varying vec3 v;
float twice(float x) {
    return x * 2.0;
}
void main() {
    vec3 color = vec3(0.0);
    for (int i = 0; i < 3; i++) {
        color.x += 0.25;
    }
    if (v.y > 0.5) {
        color.y = twice(v.y);
    } else {
        color.y = 0.125;
    }
    if (v.z > 0.5) discard;
    gl_FragColor = vec4(color, v.x);
}
)";

// 1-based line of the first line containing `text`.
uint32_t line_of(const std::string& source, const std::string& text) {
  uint32_t line = 1;
  const size_t at = source.find(text);
  EXPECT_NE(at, std::string::npos) << text;
  if (at == std::string::npos) return 0;
  for (size_t i = 0; i < at; ++i) line += source[i] == '\n';
  return line;
}

class TraceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ShaderPair pair;
    pair.vertex.file = "trace.vert";
    pair.vertex.text = kVertex;
    pair.fragment.file = "trace.frag";
    pair.fragment.text = kFragment;
    compiled = compile_pair(pair, MaterialOptions{});
    ASSERT_TRUE(compiled.ok()) << (compiled.diagnostics.empty() ? "" : compiled.diagnostics[0].message);
  }

  // Runs the fragment program on lanes 0..3 with v = (x, y, z) per lane; records `lane`.
  Trace run_fragment(const float v[4][3], int lane, float color_out[4] = nullptr) {
    const Program& program = compiled.fragment;
    Executor executor(program);
    const Variable* varying = program.find_varying("v");
    EXPECT_NE(varying, nullptr);
    for (int l = 0; l < 4; ++l) {
      for (int c = 0; c < 3; ++c) executor.lanes(varying->first_register + c)[l].f = v[l][c];
    }
    TraceRecorder recorder(executor, lane);
    ExecutionError error = executor.run(LaneMask{0xf}, ExecutionOptions{}, &recorder);
    EXPECT_FALSE(error.failed()) << error.message;
    if (color_out != nullptr) {
      for (int c = 0; c < 4; ++c) color_out[c] = executor.lanes(program.builtins.frag_color + c)[lane].f;
    }
    discarded = executor.discarded();
    return recorder.trace();
  }

  // The value named `name` written by the last step at `line`, replaying the trace.
  bool value_at_line(const Trace& trace, uint32_t line, const std::string& name, NamedValue& found) {
    std::vector<Scalar> registers = trace.initial;
    bool any = false;
    for (const TraceStep& step : trace.steps) {
      apply_step(step, registers);
      if (step.where.line != line) continue;
      for (const NamedValue& value : step_values(compiled.fragment, step, registers, false)) {
        if (value.name == name) {
          found = value;
          any = true;
        }
      }
    }
    return any;
  }

  CompiledPair compiled;
  LaneMask discarded = 0;
};

const float kInputs[4][3] = {{0.5f, 0.75f, 0.0f}, {0.25f, 0.25f, 0.0f}, {1.0f, 0.9f, 0.0f}, {0.0f, 0.0f, 1.0f}};

TEST_F(TraceTest, StatementsFollowTheSourceInExecutionOrder) {
  const Trace trace = run_fragment(kInputs, 0);
  ASSERT_FALSE(trace.steps.empty());
  const std::string source = kFragment;
  const uint32_t loop_body = line_of(source, "color.x += 0.25");
  const uint32_t output = line_of(source, "gl_FragColor =");
  size_t body_steps = 0;
  uint32_t previous_line = 0;
  bool output_seen = false;
  for (const TraceStep& step : trace.steps) {
    EXPECT_GT(step.where.line, 0u) << "every step has a student line";
    EXPECT_LT(step.where.line, line_of(source, "gl_FragColor =") + 1);
    if (step.where.line == loop_body) ++body_steps;
    if (step.where.line == output) output_seen = true;
    EXPECT_FALSE(output_seen && step.where.line < output && step.where.line != 0) << "nothing runs after the output";
    previous_line = step.where.line;
  }
  EXPECT_EQ(body_steps, 3u) << "the loop body runs three times";
  EXPECT_EQ(previous_line, output) << "the last statement is the output";
  EXPECT_EQ(trace.steps.back().where.file, 0u);
}

TEST_F(TraceTest, LoopIterationsAreCountedFromOne) {
  const Trace trace = run_fragment(kInputs, 0);
  const uint32_t loop_body = line_of(kFragment, "color.x += 0.25");
  std::vector<uint32_t> iterations;
  for (const TraceStep& step : trace.steps) {
    if (step.where.line != loop_body) continue;
    ASSERT_EQ(step.loop_iterations.size(), 1u);
    iterations.push_back(step.loop_iterations[0]);
  }
  EXPECT_EQ(iterations, (std::vector<uint32_t>{1, 2, 3}));
  EXPECT_TRUE(trace.steps.back().loop_iterations.empty()) << "the output is outside the loop";
}

TEST_F(TraceTest, ValuesAreNamedAndReplayedAsTheVariableIsAfterTheStatement) {
  const Trace trace = run_fragment(kInputs, 0);
  NamedValue color;
  ASSERT_TRUE(value_at_line(trace, line_of(kFragment, "color.x += 0.25"), "color", color));
  ASSERT_EQ(color.values.size(), 3u);
  EXPECT_EQ(color.type.vector_size, 3);
  EXPECT_FLOAT_EQ(color.values[0].f, 0.75f) << "three iterations of += 0.25";
  EXPECT_FLOAT_EQ(color.values[1].f, 0.0f);
  NamedValue output;
  ASSERT_TRUE(value_at_line(trace, line_of(kFragment, "gl_FragColor ="), "gl_FragColor", output));
  ASSERT_EQ(output.values.size(), 4u);
  EXPECT_FLOAT_EQ(output.values[1].f, 1.5f) << "twice(0.75)";
  EXPECT_FLOAT_EQ(output.values[3].f, 0.5f);
}

TEST_F(TraceTest, BranchTakenAndInlineCallStackAreRecordedPerLane) {
  const uint32_t if_line = line_of(kFragment, "if (v.y > 0.5)");
  const uint32_t call_line = line_of(kFragment, "return x * 2.0");
  for (int lane : {0, 1}) {
    const Trace trace = run_fragment(kInputs, lane);
    bool branch_seen = false, took_then = false, in_call = false;
    for (const TraceStep& step : trace.steps) {
      for (const TraceBranch& branch : step.branches) {
        if (step.where.line != if_line) continue;
        branch_seen = true;
        took_then = branch.took_then;
      }
      if (step.where.line == call_line) {
        std::vector<uint32_t> chain = call_chain(compiled.fragment, step.where.call);
        ASSERT_EQ(chain.size(), 1u);
        EXPECT_EQ(compiled.fragment.calls[chain[0]].display_name, "twice");
        EXPECT_EQ(compiled.fragment.calls[chain[0]].call_site.line, line_of(kFragment, "color.y = twice"));
        in_call = true;
      }
    }
    EXPECT_TRUE(branch_seen) << "lane " << lane;
    EXPECT_EQ(took_then, lane == 0) << "lane " << lane << " has v.y " << kInputs[lane][1];
    EXPECT_EQ(in_call, lane == 0) << "only the then-branch calls twice()";
  }
}

TEST_F(TraceTest, FinalValuesEqualTheExecutorsOutputAndUndoRestoresTheStart) {
  for (int lane = 0; lane < 3; ++lane) {
    float color[4];
    const Trace trace = run_fragment(kInputs, lane, color);
    std::vector<Scalar> registers = trace.initial;
    for (const TraceStep& step : trace.steps) apply_step(step, registers);
    const uint32_t output = compiled.fragment.builtins.frag_color;
    for (int c = 0; c < 4; ++c) EXPECT_EQ(registers[output + c].f, color[c]) << "lane " << lane << " component " << c;
    for (size_t i = trace.steps.size(); i > 0; --i) undo_step(trace.steps[i - 1], registers);
    for (size_t reg = 0; reg < registers.size(); ++reg) ASSERT_EQ(registers[reg].u, trace.initial[reg].u) << reg;
  }
}

TEST_F(TraceTest, DiscardEndsTheLanesSteps) {
  const Trace trace = run_fragment(kInputs, 3);
  EXPECT_TRUE((discarded >> 3) & 1u);
  ASSERT_FALSE(trace.steps.empty());
  EXPECT_TRUE(trace.steps.back().discarded);
  EXPECT_EQ(trace.steps.back().where.line, line_of(kFragment, "discard"));
  const Trace kept = run_fragment(kInputs, 0);
  for (const TraceStep& step : kept.steps) EXPECT_FALSE(step.discarded);
}

TEST_F(TraceTest, TemporariesHaveNoNameButTheirExpressionsPlace) {
  const Trace trace = run_fragment(kInputs, 0);
  std::vector<Scalar> registers = trace.initial;
  size_t temporaries = 0;
  for (const TraceStep& step : trace.steps) {
    apply_step(step, registers);
    for (const NamedValue& value : step_values(compiled.fragment, step, registers, true)) {
      if (!value.name.empty()) continue;
      ++temporaries;
      EXPECT_GT(value.expression.line, 0u);
      EXPECT_EQ(value.values.size(), 1u);
    }
  }
  EXPECT_GT(temporaries, 0u) << "v.y > 0.5 needs a temporary";
}

// An indexed store writes one register of one element: the trace records
// that register alone, not the element's neighbours.
TEST(TraceIndexedStore, RecordsTheOneRegisterTheLanesIndexNames) {
  const char* const fragment = R"(precision highp float;
varying vec3 v;
void main() {
    vec3 points[3];
    points[0] = vec3(0.0);
    points[1] = vec3(0.0);
    points[2] = vec3(0.0);
    int i = int(v.x);
    points[i].y = 5.0;
    gl_FragColor = vec4(points[1], points[2].x);
}
)";
  ShaderPair pair;
  pair.vertex.file = "trace.vert";
  pair.vertex.text = kVertex;
  pair.fragment.file = "trace.frag";
  pair.fragment.text = fragment;
  const CompiledPair compiled = compile_pair(pair, MaterialOptions{});
  ASSERT_TRUE(compiled.ok()) << (compiled.diagnostics.empty() ? "" : compiled.diagnostics[0].message);
  const Program& program = compiled.fragment;
  Executor executor(program);
  const Variable* varying = program.find_varying("v");
  ASSERT_NE(varying, nullptr);
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(varying->first_register)[lane].f = 1.0f;
  TraceRecorder recorder(executor, 0);
  ASSERT_FALSE(executor.run(LaneMask{1}, ExecutionOptions{}, &recorder).failed());

  uint32_t points = kNoRegister;
  for (const LocalVariable& local : program.locals) {
    if (local.variable.name == "points") points = local.variable.first_register;
  }
  ASSERT_NE(points, kNoRegister);
  size_t indexed_writes = 0;
  for (const TraceStep& step : recorder.trace().steps) {
    if (step.where.line != line_of(fragment, "points[i].y")) continue;
    for (const TraceWrite& write : step.writes) {
      if (program.code[write.pc].op != Op::StoreIndexed) continue;
      ++indexed_writes;
      EXPECT_EQ(write.reg, points + 3 + 1) << "points[1].y";
      EXPECT_EQ(write.after.f, 5.0f);
    }
  }
  EXPECT_EQ(indexed_writes, 1u);
}

}  // namespace
