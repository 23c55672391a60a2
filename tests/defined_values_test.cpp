// interp/defined_values.h: which lanes' registers hold a value the
// invocation computed, followed through a branch, a select and an indexed
// store, on a Program built by hand and run by the real executor.
#include "interp/defined_values.h"

#include <gtest/gtest.h>

#include "tests/program_builder.h"

namespace {

using namespace glint;
using glint::testing_support::ProgramBuilder;

// Runs the executor with the tracker watching, as a tool's observer would.
class Watch : public ExecutionObserver {
 public:
  explicit Watch(DefinedValues& defined) : defined_(defined) {}
  void before_instruction(uint32_t pc, LaneMask active) override { defined_.before_instruction(pc, active); }
  void after_instruction(uint32_t, LaneMask) override {}

 private:
  DefinedValues& defined_;
};

LocalVariable local(const std::string& name, uint8_t size, uint32_t first) {
  LocalVariable variable;
  variable.variable = ProgramBuilder::float_variable(name, size, first);
  variable.end_pc = 1000;
  return variable;
}

// Lanes 0..31 have v = 1 (the branch runs), lanes 32..63 v = -1.
void set_inputs(Executor& executor, uint32_t v) {
  for (int lane = 0; lane < kBatchLanes; ++lane) executor.lanes(v)[lane].f = lane < 32 ? 1.0f : -1.0f;
}

constexpr LaneMask kLow = 0xffffffffull, kHigh = ~kLow;

TEST(DefinedValues, AValueIsDefinedOnlyWhereItsPathAssignedWhatItReads) {
  ProgramBuilder builder;
  const uint32_t v = builder.varying("v", 1);
  const uint32_t zero = builder.float_constant(0.0f);
  const uint32_t x = builder.float_reg(), y = builder.float_reg(), picked = builder.float_reg();
  builder.program.locals = {local("x", 1, x), local("y", 1, y), local("picked", 1, picked)};
  const uint32_t lit = builder.bool_reg();
  builder.emit(Op::FloatGreater, lit, v, zero);
  builder.if_begin(lit);
  builder.emit(Op::Move, x, v);  // x = v only where v > 0
  builder.end_if();
  builder.emit(Op::FloatAdd, y, x, v);             // y = x + v: undefined where x is
  builder.emit(Op::Select, picked, lit, x, zero);  // lit ? x : 0.0 reads x only where it is assigned
  Executor executor(builder.program);
  set_inputs(executor, v);
  DefinedValues defined(builder.program);
  // A leftover of an earlier batch must not count as assigned.
  executor.lanes(x)[40].f = 7.0f;
  defined.begin_batch(executor);
  EXPECT_EQ(defined.defined(x), 0u);
  EXPECT_EQ(defined.defined(v), ~LaneMask{0}) << "inputs are always defined";
  Watch watch(defined);
  ExecutionOptions options;
  ASSERT_FALSE(executor.run(~LaneMask{0}, options, &watch).failed());
  EXPECT_EQ(defined.defined(x), kLow);
  EXPECT_EQ(defined.defined(y), kLow);
  EXPECT_EQ(defined.defined(picked), ~LaneMask{0});
  // The next batch starts over.
  defined.begin_batch(executor);
  EXPECT_EQ(defined.defined(y), 0u);
}

TEST(DefinedValues, AnIndexedStoreDefinesTheElementEachLaneWrote) {
  ProgramBuilder builder;
  const uint32_t v = builder.varying("v", 1);
  const uint32_t array = builder.reg(ScalarKind::Float, 2);
  builder.program.locals = {local("w", 2, array)};
  const uint32_t index = builder.int_reg(), zero = builder.float_constant(0.0f), one = builder.int_constant(1),
                 nothing = builder.int_constant(0), lit = builder.bool_reg(), read = builder.float_reg();
  builder.emit(Op::FloatGreater, lit, v, zero);
  builder.emit(Op::Select, index, lit, one, nothing);  // w[lit ? 1 : 0] = v
  builder.emit(Op::StoreIndexed, array, v, index, 2, 1);
  builder.emit(Op::LoadIndexed, read, array, nothing, 2, 1);  // w[0]
  Executor executor(builder.program);
  set_inputs(executor, v);
  DefinedValues defined(builder.program);
  defined.begin_batch(executor);
  Watch watch(defined);
  ASSERT_FALSE(executor.run(~LaneMask{0}, ExecutionOptions{}, &watch).failed());
  EXPECT_EQ(defined.defined(array + 1), kLow);
  EXPECT_EQ(defined.defined(array), kHigh);
  EXPECT_EQ(defined.defined(read), kHigh) << "w[0] was written only where v <= 0";
}

TEST(DefinedValues, OutputsAndLocalsStartUndefinedGlobalsOnlyForTheDebugger) {
  ProgramBuilder builder;
  const uint32_t color = builder.frag_color();
  const uint32_t x = builder.float_reg(), g = builder.float_reg();
  builder.program.locals = {local("x", 1, x)};
  builder.program.globals = {ProgramBuilder::float_variable("g", 1, g)};
  const std::vector<uint8_t> without = registers_written_before_read(builder.program, false);
  const std::vector<uint8_t> with = registers_written_before_read(builder.program, true);
  for (uint32_t c = 0; c < 4; ++c) EXPECT_EQ(without[color + c], 1);
  EXPECT_EQ(without[x], 1);
  EXPECT_EQ(without[g], 0);
  EXPECT_EQ(with[g], 1);
}

}  // namespace

namespace {

using namespace glint;
using glint::testing_support::ProgramBuilder;

// The static must-analysis: a store of a value assigned on every path needs
// no run-time watch; one assigned only inside an if, or a loop that may not
// run, does.
TEST(AlwaysDefinedWhereWritten, FollowsBranchesAndLoopsThatMayNotRun) {
  const auto program = [](int shape) {
    ProgramBuilder builder;
    const uint32_t v = builder.varying("v", 1);
    const uint32_t zero = builder.float_constant(0.0f);
    const uint32_t x = builder.float_reg(), out = builder.float_reg(), lit = builder.bool_reg();
    builder.program.locals = {local("x", 1, x)};
    builder.emit(Op::FloatGreater, lit, v, zero);
    if (shape == 0) builder.emit(Op::Move, x, v);  // assigned before the branch
    if (shape == 1 || shape == 2) {
      builder.if_begin(lit);
      builder.emit(Op::Move, x, v);
      if (shape == 2) {
        builder.else_branch();
        builder.emit(Op::Move, x, zero);  // assigned on both paths
      }
      builder.end_if();
    }
    if (shape == 3) {
      builder.loop_begin();
      builder.emit(Op::BreakIfFalse, kNoRegister, lit);
      builder.emit(Op::Move, x, v);  // only if the loop runs
      builder.loop_end();
    }
    builder.emit(Op::FloatAdd, out, x, v);
    return builder.program;
  };
  for (int shape = 0; shape < 4; ++shape) {
    const Program built = program(shape);
    const uint32_t out = built.code.back().dst;
    const bool expected = shape == 0 || shape == 2;
    EXPECT_EQ(always_defined_where_written(built, out, 1), expected) << "shape " << shape;
  }
}

}  // namespace
