// Tests of interp/copy_elision: which copies and marks a run for outputs
// drops, and that such a run gives run()'s outputs, step count and
// step-budget error bit for bit.
#include <gtest/gtest.h>

#include <string>

#include "frontend/frontend.h"
#include "interp/copy_elision.h"
#include "interp/dot_fusion.h"
#include "interp/executor.h"
#include "tests/program_builder.h"
#include "tests/run_for_outputs_check.h"

namespace glint {
namespace {

using testing_support::ProgramBuilder;

constexpr LaneMask kAllLanes = ~LaneMask{0};

// Lane l of `reg` holds l * scale.
void fill_lanes(Executor& executor, uint32_t reg, float scale) {
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(reg)[lane].f = static_cast<float>(lane) * scale;
}

size_t count_op(const std::vector<Instruction>& code, Op op) {
  size_t count = 0;
  for (const Instruction& instruction : code) count += instruction.op == op ? 1 : 0;
  return count;
}

uint64_t total_steps(const ElidedCode& elided) {
  uint64_t total = 0;
  for (uint32_t steps : elided.steps) total += steps;
  return total;
}

TEST(CopyElision, StraightLineCopiesAndMarksGoAndTheirReadersReadTheSource) {
  ProgramBuilder builder;
  const uint32_t x = builder.varying("x", 1);
  const uint32_t color = builder.frag_color();
  const uint32_t copy = builder.float_reg(), second = builder.float_reg(), doubled = builder.float_reg();
  builder.emit(Op::Statement);
  builder.emit(Op::Move, copy, x);
  builder.emit(Op::Move, second, copy);
  builder.emit(Op::Statement);
  builder.emit(Op::FloatAdd, doubled, second, copy);
  for (uint32_t c = 0; c < 4; ++c) builder.emit(Op::Move, color + c, doubled);

  const ElidedCode elided = elide_copies(builder.program);
  EXPECT_EQ(count_op(elided.code, Op::Statement), 0u);
  // Only the copies into gl_FragColor, an output, stay.
  EXPECT_EQ(count_op(elided.code, Op::Move), 4u);
  ASSERT_EQ(elided.code.size(), 5u);
  EXPECT_EQ(elided.code[0].op, Op::FloatAdd);
  EXPECT_EQ(elided.code[0].a, x);
  EXPECT_EQ(elided.code[0].b, x);
  EXPECT_EQ(elided.steps[0], 5u);
  EXPECT_EQ(elided.original_pc[0], 4u);
  EXPECT_EQ(total_steps(elided), builder.program.code.size());

  Executor whole(builder.program), for_outputs(builder.program);
  fill_lanes(whole, x, 0.25f);
  fill_lanes(for_outputs, x, 0.25f);
  ASSERT_FALSE(whole.run(kAllLanes, ExecutionOptions{}).failed());
  ASSERT_FALSE(for_outputs.run_for_outputs(kAllLanes, ExecutionOptions{}).failed());
  EXPECT_EQ(for_outputs.steps(), whole.steps());
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    EXPECT_EQ(for_outputs.lanes(color)[lane].f, 0.5f * static_cast<float>(lane)) << lane;
    EXPECT_EQ(for_outputs.lanes(color + 3)[lane].u, whole.lanes(color + 3)[lane].u) << lane;
  }
}

TEST(CopyElision, CopiesSomeLanesMaySkipStay) {
  ProgramBuilder builder;
  const uint32_t x = builder.varying("x", 1);
  const uint32_t color = builder.frag_color();
  const uint32_t half = builder.float_constant(0.5f), condition = builder.bool_reg();
  const uint32_t in_branch = builder.float_reg(), after_discard = builder.float_reg();
  builder.emit(Op::FloatLess, condition, x, half);
  builder.if_begin(condition);
  builder.emit(Op::Move, in_branch, x);           // only the lanes that take the branch
  builder.emit(Op::Move, color, in_branch);
  builder.end_if();
  builder.emit(Op::Discard);                       // (no lane is left, but the analysis cannot know)
  builder.emit(Op::Move, after_discard, x);
  builder.emit(Op::Move, color + 1, after_discard);

  const ElidedCode elided = elide_copies(builder.program);
  EXPECT_EQ(count_op(elided.code, Op::Move), 4u);
  EXPECT_EQ(elided.code.size(), builder.program.code.size());
}

TEST(CopyElision, ACopyIntoAVariableReadBeforeOrWrittenAgainOrOfAChangingOneStays) {
  ProgramBuilder builder;
  const uint32_t x = builder.varying("x", 1);
  const uint32_t color = builder.frag_color();
  const uint32_t leftover = builder.float_reg(), twice = builder.float_reg(), source = builder.float_reg();
  const uint32_t early_copy = builder.float_reg(), copy = builder.float_reg();
  builder.emit(Op::Move, color, leftover);  // reads what the last batch left
  builder.emit(Op::Move, leftover, x);
  builder.emit(Op::Move, twice, x);
  builder.emit(Op::Move, twice, color);  // written twice
  builder.emit(Op::Move, color + 1, twice);
  builder.emit(Op::FloatNegate, source, x);
  builder.emit(Op::Move, early_copy, source);
  builder.emit(Op::FloatAdd, source, x, x);  // the copied register changes after the copy
  builder.emit(Op::Move, color + 2, early_copy);
  builder.emit(Op::Move, copy, source);
  builder.emit(Op::Move, color + 3, copy);

  const ElidedCode elided = elide_copies(builder.program);
  // Only `copy` goes: `source` is written for the last time before it.
  EXPECT_EQ(elided.code.size(), builder.program.code.size() - 1);
  EXPECT_EQ(elided.code.back().a, source);
  EXPECT_EQ(elided.code[elided.code.size() - 2].a, early_copy);
}

TEST(CopyElision, MarksBeforeAJumpsTargetStaySoSkippedCodeIsNotCounted) {
  ProgramBuilder builder;
  const uint32_t x = builder.varying("x", 1);
  const uint32_t color = builder.frag_color();
  const uint32_t never = builder.bool_reg();
  builder.if_begin(never);
  builder.emit(Op::Move, color, x);
  builder.emit(Op::Statement);  // just before the endif the false lanes jump to
  builder.end_if();
  builder.emit(Op::Statement);
  builder.emit(Op::Move, color + 1, x);

  const ElidedCode elided = elide_copies(builder.program);
  EXPECT_EQ(count_op(elided.code, Op::Statement), 1u);
  Executor whole(builder.program), for_outputs(builder.program);
  ASSERT_FALSE(whole.run(kAllLanes, ExecutionOptions{}).failed());
  ASSERT_FALSE(for_outputs.run_for_outputs(kAllLanes, ExecutionOptions{}).failed());
  EXPECT_EQ(whole.steps(), 4u);  // if, endif, stmt, mov: the branch is skipped
  EXPECT_EQ(for_outputs.steps(), whole.steps());
}

// An endless loop whose body is mostly marks and copies: the budget runs out
// on the same instruction, so the same message and line.
TEST(CopyElision, TheStepBudgetRunsOutWhereTheWholeCodesDoes) {
  ProgramBuilder builder;
  const uint32_t x = builder.varying("x", 1);
  const uint32_t color = builder.frag_color();
  const uint32_t copy = builder.float_reg();
  builder.at_line(3);
  builder.emit(Op::Statement);
  builder.emit(Op::Move, copy, x);
  builder.at_line(4);
  builder.emit(Op::Statement);
  builder.emit(Op::Move, color, copy);
  builder.at_line(5);
  builder.loop_begin();
  builder.at_line(6);
  builder.emit(Op::Statement);
  builder.emit(Op::Statement);
  builder.emit(Op::FloatAdd, color + 1, x, x);
  builder.loop_end();

  testing_support::expect_budget_runs_out_as_in_run(builder.program,
                                                    {1, 2, 3, 4, 5, 6, 7, 8, 1000, 1001, 1002});
  ExecutionOptions options;
  options.step_budget = 2;
  Executor for_outputs(builder.program);
  EXPECT_EQ(for_outputs.run_for_outputs(kAllLanes, options).where.line, 4u);  // the mark of line 4, dropped
}

// After the fusions, a result copied once in its own stretch of code is
// written by the op that makes it into the copy's register: in straight
// code and inside an if, but not across an if,
// nor when the copy's register is read between, nor when the result is read
// again. Every lane's outputs are run()'s, and when no lane takes the if,
// the skipped copy's step is skipped too.
TEST(CopyElision, AResultCopiedInItsOwnStretchIsWrittenWhereTheCopyGoes) {
  ProgramBuilder builder;
  const uint32_t x = builder.varying("x", 2);
  const uint32_t color = builder.frag_color();
  const uint32_t data = builder.reg(ScalarKind::Float, 8);
  builder.program.builtins.frag_data = data;
  builder.program.builtins.frag_data_count = 2;
  const uint32_t taken = builder.bool_reg();
  const auto made = [&](Op op, uint32_t a, uint32_t b) {
    const uint32_t result = builder.float_reg();
    builder.emit(op, result, a, b);
    return result;
  };
  builder.emit(Op::Move, color, made(Op::FloatMultiply, x, x + 1));  // becomes fmul gl_FragColor.r
  builder.emit(Op::FloatLess, taken, x, x + 1);
  const uint32_t across = made(Op::FloatSubtract, x, x + 1);
  builder.if_begin(taken);
  builder.emit(Op::Move, color + 1, made(Op::FloatAdd, x, x + 1));  // inside the if, just before its end
  builder.end_if();
  builder.emit(Op::Move, color + 2, across);  // across the if: stays
  const uint32_t early = made(Op::FloatMultiply, x, x);
  builder.emit(Op::FloatAdd, data, data + 2, x);  // reads the copy's register first: stays
  builder.emit(Op::Move, data + 2, early);
  const uint32_t twice = made(Op::FloatDivide, x + 1, x);
  builder.emit(Op::Move, data + 3, twice);  // the result is read again: stays
  builder.emit(Op::FloatAdd, data + 4, twice, x);

  ElidedCode code = elide_copies(builder.program);
  fuse_dot_products(builder.program, code);
  fuse_products_into_sums(builder.program, code);
  const size_t copies = count_op(code.code, Op::Move);
  retarget_copied_results(builder.program, code);
  EXPECT_EQ(count_op(code.code, Op::Move), copies - 2);
  EXPECT_EQ(count_op(code.code, Op::Move), 3u);
  EXPECT_EQ(total_steps(code), builder.program.code.size());
  EXPECT_EQ(code.code[0].dst, color);

  for (const float scale : {1.0f, -1.0f}) {  // x.x < x.y in some lanes, or in none
    Executor whole(builder.program), for_outputs(builder.program);
    for (Executor* run : {&whole, &for_outputs}) {
      fill_lanes(*run, x, scale * 0.75f);
      for (int lane = 0; lane < kBatchLanes; ++lane) run->lanes(x + 1)[lane].f = scale > 0 ? 32.0f - lane : -1000.0f;
      for (uint32_t reg = data; reg < data + 8; ++reg) fill_lanes(*run, reg, 2.5f);
    }
    const LaneMask present = scale > 0 ? kAllLanes : LaneMask{0x00ff'ff00'0f0f'f0f0ull};
    ASSERT_FALSE(whole.run(present, ExecutionOptions{}).failed());
    ASSERT_FALSE(for_outputs.run_for_outputs(present, ExecutionOptions{}).failed());
    EXPECT_EQ(for_outputs.steps(), whole.steps()) << scale;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if ((present >> lane & 1) == 0) continue;
      for (uint32_t reg : {color, color + 1, color + 2, data, data + 2, data + 3, data + 4}) {
        EXPECT_EQ(for_outputs.lanes(reg)[lane].u, whole.lanes(reg)[lane].u) << "lane " << lane << " r" << reg;
      }
    }
  }
}

// gl_FragColor = vec4(shade(x), 1.0): the copies after the call of what it
// returned are written by the ops that made them, before its last return,
// when the function returns nowhere else. With an earlier return, the lanes
// that took it reach the copy without the op, so the copy stays. Bits,
// steps and the step budget (the call inside a loop) are run()'s.
TEST(CopyElision, WhatACallReturnsIsWrittenWhereMainCopiesIt) {
  for (const bool early_return : {false, true}) {
    SCOPED_TRACE(early_return ? "with an early return" : "returning at its end only");
    ProgramBuilder builder;
    builder.program.calls.push_back(InlineCall{"shade(", "shade", {}, 0});
    const uint32_t x = builder.varying("x", 2);
    const uint32_t color = builder.frag_color();
    const uint32_t returned = builder.reg(ScalarKind::Float, 2), near = builder.bool_reg();
    const uint32_t one = builder.float_constant(1.0f);
    builder.at_line(3);
    builder.loop_begin();
    builder.emit(Op::CallBegin, kNoRegister, kNoRegister, kNoRegister, kNoRegister, 1);
    builder.at_line(7);
    if (early_return) {
      builder.emit(Op::FloatLess, near, x, x + 1);
      builder.if_begin(near);
      builder.emit(Op::Return);
      builder.end_if();
    }
    builder.emit(Op::FloatMultiply, returned, x, x + 1);
    builder.emit(Op::FloatAdd, returned + 1, x, x + 1);
    builder.emit(Op::Return);
    builder.emit(Op::CallEnd);
    builder.at_line(4);
    builder.emit(Op::Move, color, returned);
    builder.emit(Op::Move, color + 1, returned + 1);
    builder.emit(Op::Move, color + 3, one);
    builder.loop_end();

    ElidedCode code = elide_copies(builder.program);
    fuse_dot_products(builder.program, code);
    fuse_products_into_sums(builder.program, code);
    retarget_copied_results(builder.program, code);
    EXPECT_EQ(count_op(code.code, Op::Move), early_return ? 3u : 1u);
    EXPECT_EQ(total_steps(code), builder.program.code.size());

    // One pass of the loop's body, then the budget runs out on the loop.
    ExecutionOptions options;
    options.step_budget = early_return ? 18 : 11;
    Executor whole(builder.program), for_outputs(builder.program);
    for (Executor* run : {&whole, &for_outputs}) {
      fill_lanes(*run, x, 1.0f);
      for (int lane = 0; lane < kBatchLanes; ++lane) run->lanes(x + 1)[lane].f = 32.0f;
      fill_lanes(*run, returned, -3.0f);  // what the lanes that return early leave behind
      fill_lanes(*run, color, 7.0f);
    }
    const ExecutionError expected = whole.run(kAllLanes, options);
    const ExecutionError error = for_outputs.run_for_outputs(kAllLanes, options);
    ASSERT_TRUE(expected.failed());
    EXPECT_EQ(error.message, expected.message);
    EXPECT_EQ(for_outputs.steps(), whole.steps());
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      for (uint32_t c : {0u, 1u, 3u}) {
        EXPECT_EQ(for_outputs.lanes(color + c)[lane].u, whole.lanes(color + c)[lane].u) << "lane " << lane << " " << c;
      }
    }
    testing_support::expect_budget_runs_out_as_in_run(builder.program, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14,
                                                                         15, 16, 17, 18, 19, 20, 101, 102, 103});
  }
}

// The lecture's Phong shading, compiled: the run for outputs drops most of
// the code and still gives every lane's colour bit for bit.
TEST(CopyElision, TheLecturesPhongShaderKeepsItsColours) {
  ShaderPair pair;
  pair.vertex.file = "phong.vert";
  pair.vertex.text = "varying vec3 p; varying vec3 n;\n"
                     "void main() { p = position; n = normal; gl_Position = vec4(position, 1.0); }\n";
  pair.fragment.file = "phong.frag";
  pair.fragment.text = R"(varying vec3 p;
varying vec3 n;
uniform vec3 light_position;
vec3 phong(vec3 C, vec3 L, vec3 N, vec3 V) {
  vec3 R = reflect(-L, N);
  float dd = max(dot(N, L), 0.0);
  float ds = pow(max(dot(R, V), 0.0), 50.0);
  if (dd <= 0.0) { ds = 0.0; }
  return C * (0.3 + 0.5 * dd + 0.8 * ds);
}
void main() {
  vec3 L = normalize(light_position - p);
  vec3 N = normalize(n);
  vec3 V = normalize(-p);
  gl_FragColor = vec4(phong(vec3(1.0, 0.5, 0.25), L, N, V), 1.0);
}
)";
  const CompiledPair compiled = compile_pair(pair, MaterialOptions{});
  ASSERT_TRUE(compiled.ok());
  const Program& program = compiled.fragment;
  const ElidedCode elided = elide_copies(program);
  EXPECT_LT(elided.code.size() * 10, program.code.size() * 8);
  EXPECT_EQ(total_steps(elided), program.code.size());

  const Variable* p = program.find_varying("p");
  const Variable* n = program.find_varying("n");
  const Variable* light = program.find_uniform("light_position");
  ASSERT_TRUE(p && n && light);
  Executor whole(program), for_outputs(program);
  for (Executor* run : {&whole, &for_outputs}) {
    for (uint32_t c = 0; c < 3; ++c) {
      fill_lanes(*run, p->first_register + c, 0.03f * static_cast<float>(c + 1) - 0.9f);
      run->broadcast(light->first_register + c, Scalar{.f = 5.0f});
    }
    // Normals on both sides of the light, and a zero one (NaN from normalize).
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      run->lanes(n->first_register)[lane].f = static_cast<float>(lane % 3 - 1);
      run->lanes(n->first_register + 1)[lane].f = static_cast<float>((lane / 3) % 3 - 1);
      run->lanes(n->first_register + 2)[lane].f = static_cast<float>((lane / 9) % 3 - 1);
    }
  }
  ASSERT_FALSE(whole.run(kAllLanes, ExecutionOptions{}).failed());
  ASSERT_FALSE(for_outputs.run_for_outputs(kAllLanes, ExecutionOptions{}).failed());
  EXPECT_EQ(for_outputs.steps(), whole.steps());
  const uint32_t color = program.builtins.frag_color;
  int lit = 0, unlit = 0;
  for (int lane = 0; lane < kBatchLanes; ++lane) {
    for (uint32_t c = 0; c < 4; ++c) {
      EXPECT_EQ(for_outputs.lanes(color + c)[lane].u, whole.lanes(color + c)[lane].u) << lane << " " << c;
    }
    lit += whole.lanes(color)[lane].f > 0.3f ? 1 : 0;
    unlit += whole.lanes(color)[lane].f == 0.3f ? 1 : 0;
  }
  // Lanes face the light and away from it, so the if divides them.
  EXPECT_GT(lit, 0);
  EXPECT_GT(unlit, 0);
}

}  // namespace
}  // namespace glint
