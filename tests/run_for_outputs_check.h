// What the tests of a run for outputs (interp/copy_elision, interp/dot_fusion)
// check of its step budget: with each budget, the run stops with run()'s
// message, at run()'s line, after run()'s steps.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>

#include "interp/executor.h"

namespace glint::testing_support {

inline void expect_budget_runs_out_as_in_run(const Program& program, std::initializer_list<uint64_t> budgets) {
  for (uint64_t budget : budgets) {
    ExecutionOptions options;
    options.step_budget = budget;
    Executor whole(program), for_outputs(program);
    const ExecutionError expected = whole.run(~LaneMask{0}, options);
    const ExecutionError error = for_outputs.run_for_outputs(~LaneMask{0}, options);
    ASSERT_TRUE(expected.failed()) << budget;
    EXPECT_EQ(error.message, expected.message) << budget;
    EXPECT_EQ(error.where.line, expected.where.line) << budget;
    EXPECT_EQ(for_outputs.steps(), whole.steps()) << budget;
  }
}

}  // namespace glint::testing_support
