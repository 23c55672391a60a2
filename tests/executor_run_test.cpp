// Tests of interp/executor_run.cpp's two copies of the run loop: the one
// for AVX2, and the baseline one a CPU without AVX2 runs.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "interp/executor.h"
#include "interp/float_environment.h"
#include "interp/float_ops.h"
#include "tests/glint_process.h"
#include "tests/program_builder.h"

namespace glint {
namespace {

// The AVX2 copy is `flatten`ed so that every lane kernel is compiled into
// it; a kernel the compiler leaves as a call runs its baseline copy, lane
// by lane in SSE2, and a frame takes 5 to 10% longer with the same bits.
// So the frames cannot see it; the glint binary's disassembly can. Each
// call out of an AVX2 copy must leave glint (libm, the allocator) or reach
// one of the few functions that are no lane kernel.
TEST(InterpKernels, TheAvx2LoopCallsNoBaselineKernel) {
  using testing_support::run_command;
  const std::string binary = std::string(GLINT_BINARY_DIR) + "/glint";
  const auto listing = run_command("objdump -d -C --no-show-raw-insn " + binary);
  ASSERT_EQ(listing.exit_code, 0) << "objdump could not read " << binary;
  const std::regex function_start(R"(^[0-9a-f]+ <(.*)>:$)");
  const std::regex call(R"(\bcall\s+[0-9a-f]+ <([^>+]*)(\+0x[0-9a-f]+)?>)");
  std::istringstream lines(listing.output);
  std::string line, function;
  int avx2_copies = 0;
  std::map<std::string, int> calls;  // what the AVX2 copies call, and how often
  std::smatch match;
  while (std::getline(lines, line)) {
    if (std::regex_match(line, match, function_start)) {
      function = match[1];
      if (function.find("glint::Executor::run_code_avx2<") != std::string::npos) ++avx2_copies;
      continue;
    }
    if (function.find("glint::Executor::run_code_avx2<") == std::string::npos) continue;
    if (line.find("call") == std::string::npos || !std::regex_search(line, match, call)) continue;
    ++calls[match[1]];
  }
  // One copy per float model, observed or not (clones may add more).
  EXPECT_GE(avx2_copies, 4) << "no AVX2 copy of the run loop was found in " << binary;
  bool calls_pow_batch = false;
  for (const auto& [target, count] : calls) {
    if (target.find("glint::exponential::pow_batch") != std::string::npos) calls_pow_batch = true;
    EXPECT_EQ(target.find("glint::lanes::"), std::string::npos) << count << " call(s) of " << target;
    EXPECT_EQ(target.find("glint::kernels::"), std::string::npos) << count << " call(s) of " << target;
  }
  // A float run's pow() calls interp/exponential_lanes.h, whose vector code
  // has its own translation unit; that it is seen shows the calls are read.
  EXPECT_TRUE(calls_pow_batch) << "the AVX2 loops' calls were not found";
}

// pow and the float ops that call libm compute only the lanes whose value
// is kept. Under a divided mask, in a partly filled batch, each active lane
// must hold the op's own value (special cases and NaN included) and each
// other lane its earlier bits.
TEST(InterpKernels, MaskedLibmOpsComputeTheActiveLanesAndKeepTheRest) {
  using testing_support::ProgramBuilder;
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  const float bases[] = {0.0f, -0.0f, 0.5f, 2.0f, -2.0f, kInfinity, -kInfinity, std::nanf(""),
                         1e-40f, 1.0f, 88.0f, 0.3f, 1e30f, -0.7f, 3.25f, 1e-3f};
  const float exponents[] = {50.0f, 5.0f, 0.0f, -1.5f, kInfinity, std::nanf(""), 0.5f};
  const Op ops[] = {Op::Pow, Op::Sin, Op::Cos, Op::Tan, Op::Exp, Op::Log, Op::Exp2, Op::Log2};
  ProgramBuilder builder;
  const uint32_t x = builder.float_reg(), y = builder.float_reg(), taken = builder.bool_reg();
  std::vector<uint32_t> results;
  builder.if_begin(taken);
  for (Op op : ops) {
    results.push_back(builder.float_reg());
    builder.emit(op, results.back(), x, op == Op::Pow ? y : kNoRegister);
  }
  builder.end_if();
  Executor executor(builder.program);
  const auto lane_x = [&](int lane) { return bases[lane % 16]; };
  const auto lane_y = [&](int lane) { return exponents[lane % 7]; };
  const auto sentinel = [](int lane, size_t op) { return 0x7f800001u + static_cast<uint32_t>(lane * 16 + op); };
  for (LaneMask present : {~LaneMask{0}, LaneMask{0x0000ffff0000ffffull}}) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      executor.lanes(x)[lane].f = lane_x(lane);
      executor.lanes(y)[lane].f = lane_y(lane);
      executor.lanes(taken)[lane].i = lane % 3 != 0;
      for (size_t op = 0; op < results.size(); ++op) executor.lanes(results[op])[lane].u = sentinel(lane, op);
    }
    ExecutionOptions options;
    options.step_budget = 1000;
    ASSERT_FALSE(executor.run(present, options).failed());
    // The run computes with denormals flushed, as llvmpipe does; so does the expectation.
    const FloatModes flushed(true);
    int computed = 0;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const bool active = ((present >> lane) & 1) != 0 && lane % 3 != 0;
      for (size_t op = 0; op < results.size(); ++op) {
        const uint32_t got = executor.lanes(results[op])[lane].u;
        if (!active) {
          EXPECT_EQ(got, sentinel(lane, op)) << "inactive lane " << lane << " of op " << op << " was written";
          continue;
        }
        const float want = kernels::float_op_at_run_time(ops[op], lane_x(lane), lane_y(lane), 0.0f);
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(std::bit_cast<float>(got))) << "lane " << lane << " op " << op;
        } else {
          EXPECT_EQ(got, std::bit_cast<uint32_t>(want)) << "lane " << lane << " op " << op << " x " << lane_x(lane);
        }
        ++computed;
      }
    }
    EXPECT_GT(computed, 100);
  }
}

// The run loop is compiled twice: for AVX2, and for a CPU without it, which
// GLINT_KERNELS=baseline forces. Both must give the same bits: each shader
// here is traced at pixels in its branches, loops and specular highlight,
// and its frame drawn, once each way.
TEST(InterpKernels, TheAvx2AndBaselineLoopsGiveTheSameBits) {
  using testing_support::glint_command;
  using testing_support::run_command;
  const std::string source = GLINT_SOURCE_DIR;
  const std::string reference = source + "/samples/assignments/w06/reference.html";
  const std::vector<std::string> scenes = {
      source + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag",
      reference + "#phong.vert,cook_torrance.frag", reference + "#phong.vert,toon.frag",
      reference + "#gouraud_phong.vert,gouraud.frag", source + "/tests/data/show/ub.frag"};
  const auto both = [&](const std::string& arguments) {
    const auto fast = run_command(glint_command(arguments) + " 2>&1");
    const auto baseline = run_command("GLINT_KERNELS=baseline " + glint_command(arguments) + " 2>&1");
    EXPECT_EQ(fast.exit_code, baseline.exit_code) << arguments;
    EXPECT_EQ(fast.output, baseline.output) << arguments;
    return fast;
  };
  const std::string forced = run_command("GLINT_KERNELS=baseline " + glint_command("--version")).output;
  EXPECT_NE(forced.find("interpreter kernels: baseline"), std::string::npos) << forced;
  for (const std::string& scene : scenes) {
    const std::string shaders = scene.find(".frag") != std::string::npos && scene.find('#') == std::string::npos
                                    ? "--vertex " + source + "/tests/data/show/phong.vert --fragment " + scene
                                    : scene;
    int covered = 0;
    for (const char* pixel : {"213,217", "200,200", "255,61", "437,299"}) {
      const auto traced = both("trace " + shaders + " --pixel " + pixel + " --json");
      if (traced.output.find("gl_FragColor") != std::string::npos) ++covered;
    }
    EXPECT_GE(covered, 3) << scene << ": the pixels compared are on the knot";
    const std::string png = ::testing::TempDir() + "glint_kernels_" + std::to_string(getpid());
    both("render -q " + shaders + " --size 200x150 -o " + png + "_a.png");
    run_command("GLINT_KERNELS=baseline " + glint_command("render -q " + shaders + " --size 200x150 -o " + png + "_b.png"));
    EXPECT_EQ(run_command("cmp " + png + "_a.png " + png + "_b.png").exit_code, 0) << scene;
    std::remove((png + "_a.png").c_str());
    std::remove((png + "_b.png").c_str());
  }
}

}  // namespace
}  // namespace glint
