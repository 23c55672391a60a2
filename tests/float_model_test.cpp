// Tests of the executor's float models: Fp64 against Fp32 on expressions
// that lose everything in float, MediumpAsFp16 rounding of mediump and lowp
// ops (and only those), what observers see in an Fp64 run, derivatives and
// loops giving the same answers in every model, and the checks' fp64 shadow
// computing every float op as the Fp64 model does.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "frontend/frontend.h"
#include "interp/dynamic_checks.h"
#include "interp/executor.h"
#include "interp/float_kernels.h"
#include "interp/program.h"
#include "tests/program_builder.h"
#include "tests/test_support.h"

namespace glint {
namespace {

constexpr LaneMask kAllLanes = ~LaneMask{0};

CompiledPair compile(const std::string& vertex, const std::string& fragment) {
  return testing_support::compile_sources(vertex, fragment, /*raw=*/true);
}
using testing_support::diagnostics_text;

const char* const kPassThroughFragment =
    "precision mediump float;\nvarying float result;\nvoid main() { gl_FragColor = vec4(result); }\n";

void set_uniform(Executor& executor, const char* name, float value) {
  const Variable* uniform = executor.program().find_uniform(name);
  ASSERT_NE(uniform, nullptr) << name;
  ASSERT_NE(uniform->first_register, kNoRegister) << name;
  Scalar scalar;
  scalar.f = value;
  executor.broadcast(uniform->first_register, scalar);
}

float varying_value(const Executor& executor, const char* name, int lane = 0) {
  const Variable* varying = executor.program().find_varying(name);
  EXPECT_NE(varying, nullptr) << name;
  if (varying == nullptr || varying->first_register == kNoRegister) return std::nanf("");
  return executor.lanes(varying->first_register)[lane].f;
}

ExecutionOptions with_model(FloatModel model) {
  ExecutionOptions options;
  options.float_model = model;
  return options;
}

// The nearest binary16 value by a different route than the executor's bit
// manipulation: scale to the half's step at x's exponent, round to nearest
// even with the FPU, scale back.
float half_reference(float x) {
  if (std::isnan(x) || std::isinf(x)) return x;
  const double magnitude = std::fabs(static_cast<double>(x));
  int exponent = magnitude == 0.0 ? -14 : static_cast<int>(std::floor(std::log2(magnitude)));
  if (exponent < -14) exponent = -14;  // subnormals share the smallest normal's step
  const double step = std::ldexp(1.0, exponent - 10);
  const double rounded = std::nearbyint(magnitude / step) * step;
  if (rounded > 65504.0) return std::copysign(std::numeric_limits<float>::infinity(), x);
  return static_cast<float>(std::copysign(rounded, static_cast<double>(x)));
}

TEST(FloatModel, RoundToHalfMatchesAReferenceRounding) {
  const float samples[] = {0.1f,    1.0f / 3.0f, 1.00048828125f, 1.000732421875f, 2049.0f, 65504.0f,
                           65519.0f, 65520.0f,   70000.0f,       1e-5f,           3e-8f,   2.9802322e-08f,
                           5.9604645e-08f, -0.3f, -1e-6f,        6.1035156e-05f,  1e-7f};
  for (float sample : samples) {
    EXPECT_EQ(kernels::round_to_half(sample), half_reference(sample)) << sample;
  }
  EXPECT_TRUE(std::isinf(kernels::round_to_half(65520.0f)));
  EXPECT_EQ(kernels::round_to_half(65519.0f), 65504.0f);
  // Ties go to the even neighbour: 1 + 2^-11 lies halfway between 1 and 1 + 2^-10.
  EXPECT_EQ(kernels::round_to_half(1.00048828125f), 1.0f);
  EXPECT_EQ(kernels::round_to_half(1.000732421875f), 1.0009765625f);
  EXPECT_TRUE(std::isnan(kernels::round_to_half(std::nanf(""))));
  EXPECT_TRUE(std::signbit(kernels::round_to_half(-0.0f)));
  // The smallest half subnormal survives; half of it is a tie that goes to zero.
  EXPECT_EQ(kernels::round_to_half(5.9604645e-08f), 5.9604645e-08f);
  EXPECT_EQ(kernels::round_to_half(2.9802322e-08f), 0.0f);
}

// (big + small) - big loses `small` entirely in float when big's ulp exceeds
// it; 1 - cos(x) for tiny x is lost in float's rounding of cos(x) to 1.
const char* const kIllConditionedVertex =
    "uniform float big;\nuniform float small;\nuniform float angle;\n"
    "varying float cancelled;\nvarying float versine;\nvarying float result;\n"
    "void main() {\n"
    "  cancelled = (big + small) - big;\n"
    "  versine = (1.0 - cos(angle)) * 1.0e8;\n"
    "  result = 0.0;\n"
    "  gl_Position = vec4(0.0);\n"
    "}\n";

TEST(FloatModel, Fp64KeepsWhatFp32Cancels) {
  CompiledPair compiled = compile(kIllConditionedVertex, kPassThroughFragment);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  Executor executor(compiled.vertex);
  set_uniform(executor, "big", 1.0e8f);
  set_uniform(executor, "small", 1.0f);
  set_uniform(executor, "angle", 1.0e-4f);

  ASSERT_FALSE(executor.run(kAllLanes, with_model(FloatModel::Fp32)).failed());
  EXPECT_EQ(varying_value(executor, "cancelled"), 0.0f);
  EXPECT_EQ(varying_value(executor, "versine"), 0.0f);

  ASSERT_FALSE(executor.run(kAllLanes, with_model(FloatModel::Fp64)).failed());
  EXPECT_EQ(varying_value(executor, "cancelled"), 1.0f);
  const double angle = static_cast<double>(1.0e-4f);
  EXPECT_NEAR(varying_value(executor, "versine"), (1.0 - std::cos(angle)) * 1.0e8, 1e-5);
  EXPECT_EQ(varying_value(executor, "cancelled", kBatchLanes - 1), 1.0f);

  // The narrowed outputs stay floats a later Fp32 run starts from.
  ASSERT_FALSE(executor.run(kAllLanes, with_model(FloatModel::Fp32)).failed());
  EXPECT_EQ(varying_value(executor, "cancelled"), 0.0f);
}

const char* const kPrecisionVertex =
    "uniform highp float tenth;\nuniform highp float large;\nuniform highp float small;\n"
    "uniform mediump float medium_input;\n"
    "varying highp float high_product;\nvarying highp float medium_product;\n"
    "varying highp float overflowed;\nvarying highp float subnormal;\nvarying highp float low_copy;\n"
    "varying highp float medium_uniform;\nvarying highp float result;\n"
    "void main() {\n"
    "  mediump float medium_tenth = tenth;\n"
    "  mediump float medium_large = large;\n"
    "  lowp float low_tenth = tenth;\n"
    "  mediump float medium_small = small;\n"
    "  high_product = tenth * 3.0;\n"
    "  medium_product = medium_tenth * 3.0;\n"
    "  overflowed = medium_large * medium_large;\n"
    "  subnormal = medium_small;\n"
    "  low_copy = low_tenth;\n"
    "  medium_uniform = medium_input;\n"
    "  result = 0.0;\n"
    "  gl_Position = vec4(tenth * large);\n"
    "}\n";

class PrecisionShader : public ::testing::Test {
 protected:
  void SetUp() override {
    compiled_ = compile(kPrecisionVertex, kPassThroughFragment);
    ASSERT_TRUE(compiled_.ok()) << diagnostics_text(compiled_);
  }
  void run(Executor& executor, FloatModel model) {
    set_uniform(executor, "tenth", 0.1f);
    set_uniform(executor, "large", 300.0f);
    set_uniform(executor, "small", 1.0e-6f);
    set_uniform(executor, "medium_input", 0.1f);
    ASSERT_FALSE(executor.run(kAllLanes, with_model(model)).failed());
  }
  CompiledPair compiled_;
};

TEST_F(PrecisionShader, LoweringRecordsEachOpsPrecision) {
  const Program& program = compiled_.vertex;
  bool saw_medium_multiply = false, saw_high_multiply = false, saw_low_move = false;
  for (const Instruction& instruction : program.code) {
    if (instruction.op == Op::FloatMultiply && instruction.precision == Precision::Medium) saw_medium_multiply = true;
    if (instruction.op == Op::FloatMultiply && instruction.precision == Precision::High) saw_high_multiply = true;
    if (instruction.op == Op::Move && instruction.precision == Precision::Low) saw_low_move = true;
  }
  EXPECT_TRUE(saw_medium_multiply);
  EXPECT_TRUE(saw_high_multiply);
  EXPECT_TRUE(saw_low_move);
}

TEST_F(PrecisionShader, Fp16RoundsMediumpAndLowpResultsOnly) {
  Executor executor(compiled_.vertex);
  run(executor, FloatModel::MediumpAsFp16);
  const float medium_tenth = half_reference(0.1f);
  EXPECT_NE(medium_tenth, 0.1f);
  EXPECT_EQ(varying_value(executor, "high_product"), 0.1f * 3.0f);
  EXPECT_EQ(varying_value(executor, "medium_product"), half_reference(medium_tenth * 3.0f));
  EXPECT_TRUE(std::isinf(varying_value(executor, "overflowed")));
  EXPECT_EQ(varying_value(executor, "subnormal"), half_reference(1.0e-6f));
  EXPECT_GT(varying_value(executor, "subnormal"), 0.0f);
  EXPECT_EQ(varying_value(executor, "low_copy"), medium_tenth);
  EXPECT_EQ(varying_value(executor, "medium_uniform"), medium_tenth);
  // gl_Position is highp: 0.1 * 300 in float, not in half.
  EXPECT_EQ(executor.lanes(compiled_.vertex.builtins.position)[0].f, 0.1f * 300.0f);
}

TEST_F(PrecisionShader, Fp32IgnoresPrecisionQualifiers) {
  Executor executor(compiled_.vertex);
  run(executor, FloatModel::Fp32);
  EXPECT_EQ(varying_value(executor, "medium_product"), 0.1f * 3.0f);
  EXPECT_EQ(varying_value(executor, "overflowed"), 90000.0f);
  EXPECT_EQ(varying_value(executor, "subnormal"), 1.0e-6f);
  EXPECT_EQ(varying_value(executor, "low_copy"), 0.1f);
}

TEST(FloatModel, DefaultPrecisionDeclarationApplies) {
  CompiledPair compiled = compile(
      "attribute vec4 corner;\nvarying float result;\nvoid main() { result = corner.x; gl_Position = corner; }\n",
      "precision mediump float;\nvarying float result;\nuniform float gain;\n"
      "void main() { float scaled = result * gain; gl_FragColor = vec4(scaled); }\n");
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  bool saw_medium_multiply = false;
  for (const Instruction& instruction : compiled.fragment.code) {
    if (instruction.op == Op::FloatMultiply) saw_medium_multiply = instruction.precision == Precision::Medium;
  }
  EXPECT_TRUE(saw_medium_multiply);
}

// Records what an observer reads through lanes() after each instruction.
class WriteRecorder : public ExecutionObserver {
 public:
  explicit WriteRecorder(const Executor& executor) : executor_(executor) {}
  void after_instruction(uint32_t pc, LaneMask) override {
    const Instruction& instruction = executor_.program().code[pc];
    if (op_group(instruction.op) == OpGroup::Control) return;
    writes.push_back({instruction.op, executor_.lanes(instruction.dst)[0].f,
                      executor_.wide_lanes(instruction.dst) != nullptr ? executor_.wide_lanes(instruction.dst)[0].f
                                                                       : std::nan("")});
  }
  struct Write {
    Op op;
    float narrow;
    double wide;
  };
  std::vector<Write> writes;

 private:
  const Executor& executor_;
};

TEST(FloatModel, ObserversSeeNarrowedAndWideValuesInFp64) {
  CompiledPair compiled = compile(kIllConditionedVertex, kPassThroughFragment);
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  Executor executor(compiled.vertex);
  set_uniform(executor, "big", 1.0e8f);
  set_uniform(executor, "small", 1.0f);
  set_uniform(executor, "angle", 1.0e-4f);
  WriteRecorder recorder(executor);
  ASSERT_FALSE(executor.run(kAllLanes, with_model(FloatModel::Fp64), &recorder).failed());
  bool saw_sum = false, saw_difference = false;
  for (const WriteRecorder::Write& write : recorder.writes) {
    if (write.op == Op::FloatAdd) {
      saw_sum = true;
      EXPECT_EQ(write.wide, 100000001.0);
      EXPECT_EQ(write.narrow, 1.0e8f);
    }
    if (write.op == Op::FloatSubtract && write.wide == 1.0) {
      saw_difference = true;
      EXPECT_EQ(write.narrow, 1.0f);
    }
  }
  EXPECT_TRUE(saw_sum);
  EXPECT_TRUE(saw_difference);
  EXPECT_EQ(varying_value(executor, "cancelled"), 1.0f);
}

// A quad's derivatives and a loop, per lane, in every model: the inputs are
// small whole numbers, exact in half, so all three must agree exactly.
TEST(FloatModel, DerivativesAndLoopsAgreeInEveryModel) {
  CompiledPair compiled = compile(
      "attribute vec4 corner;\nvarying float shade;\nvoid main() { shade = corner.x; gl_Position = corner; }\n",
      "#extension GL_OES_standard_derivatives : enable\n"
      "precision mediump float;\nvarying float shade;\n"
      "void main() {\n"
      "  float sum = 0.0;\n"
      "  for (int i = 0; i < 4; ++i) {\n"
      "    if (float(i) > shade) break;\n"
      "    sum += shade * float(i);\n"
      "  }\n"
      "  gl_FragColor = vec4(sum, dFdx(shade * shade), dFdy(shade), 1.0);\n"
      "}\n");
  ASSERT_TRUE(compiled.ok()) << diagnostics_text(compiled);
  const Program& program = compiled.fragment;
  const Variable* shade = program.find_varying("shade");
  ASSERT_NE(shade, nullptr);
  for (FloatModel model : {FloatModel::Fp32, FloatModel::Fp64, FloatModel::MediumpAsFp16}) {
    Executor executor(program);
    Scalar* inputs = executor.lanes(shade->first_register);
    for (int lane = 0; lane < kBatchLanes; ++lane) inputs[lane].f = static_cast<float>(lane % 7);
    ASSERT_FALSE(executor.run(kAllLanes, with_model(model)).failed());
    const Scalar* color = executor.lanes(program.builtins.frag_color);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const float x = static_cast<float>(lane % 7);
      float sum = 0.0f;
      for (int i = 0; i < 4 && static_cast<float>(i) <= x; ++i) sum += x * static_cast<float>(i);
      const int quad = lane & ~3;
      const int row = (lane & 2) != 0 ? quad + 2 : quad;
      const float left = static_cast<float>(row % 7), right = static_cast<float>((row + 1) % 7);
      const int column = lane & 1;
      const float top = static_cast<float>((quad + column) % 7), bottom = static_cast<float>((quad + column + 2) % 7);
      EXPECT_EQ(color[lane].f, sum) << "lane " << lane << " model " << static_cast<int>(model);
      EXPECT_EQ(color[kBatchLanes + lane].f, right * right - left * left) << "lane " << lane;
      EXPECT_EQ(color[2 * kBatchLanes + lane].f, bottom - top) << "lane " << lane;
    }
  }
}

// Operands where float ops differ most: NaN, both infinities, both zeros,
// denormals, negatives (pow, log, sqrt), and ordinary and huge values.
const float kOperandGrid[] = {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(),
                              0.0f,
                              -0.0f,
                              1e-40f,
                              -1e-40f,
                              1.0f,
                              -1.0f,
                              0.5f,
                              -2.0f,
                              2.0f,
                              3.7f,
                              -0.3f,
                              1e30f};

bool is_comparison(Op op) {
  return op == Op::FloatLess || op == Op::FloatLessEqual || op == Op::FloatGreater ||
         op == Op::FloatGreaterEqual || op == Op::FloatEqual || op == Op::FloatNotEqual;
}

// The checks' fp64 shadow and the Fp64 model compute each float op with the
// same definition, so they agree to the bit (NaN payloads included) on every
// operand triple of the grid. Comparisons are left out: the shadow follows
// the branch the fp32 run took, so it keeps fp32's Bool results.
TEST(FloatModel, ChecksShadowAgreesWithTheFp64ModelOnEveryFloatOp) {
  testing_support::ProgramBuilder builder;
  const uint32_t a = builder.float_reg(), b = builder.float_reg(), c = builder.float_reg();
  std::vector<std::pair<Op, uint32_t>> results;
  for (int i = 0; i < static_cast<int>(Op::Count); ++i) {
    const Op op = static_cast<Op>(i);
    if (op_group(op) != OpGroup::Float || is_comparison(op)) continue;
    const uint32_t dst = builder.float_reg();
    builder.emit(op, dst, a, op_source_count(op) > 1 ? b : kNoRegister, op_source_count(op) > 2 ? c : kNoRegister);
    results.push_back({op, dst});
  }
  Executor wide(builder.program), narrow(builder.program);
  DynamicCheckOptions check_options;
  check_options.shadow_fp64 = true;
  DynamicChecker checker(builder.program, check_options);

  const size_t grid = std::size(kOperandGrid);
  size_t compared = 0;
  for (size_t first = 0; first < grid * grid * grid; first += kBatchLanes) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const size_t k = (first + static_cast<size_t>(lane)) % (grid * grid * grid);
      const float operands[3] = {kOperandGrid[k % grid], kOperandGrid[k / grid % grid], kOperandGrid[k / grid / grid]};
      for (int s = 0; s < 3; ++s) wide.lanes(a + s)[lane].f = narrow.lanes(a + s)[lane].f = operands[s];
    }
    ASSERT_FALSE(wide.run(kAllLanes, with_model(FloatModel::Fp64)).failed());
    checker.begin_batch(narrow, kAllLanes, [](int lane) { return LaneName{"lane " + std::to_string(lane), static_cast<uint64_t>(lane)}; });
    ASSERT_FALSE(narrow.run(kAllLanes, with_model(FloatModel::Fp32), &checker).failed());
    for (const auto& [op, dst] : results) {
      const double* shadow = checker.shadow_lanes(dst);
      ASSERT_NE(shadow, nullptr);
      for (int lane = 0; lane < kBatchLanes; ++lane) {
        const WideScalar fp64 = wide.wide_lanes(dst)[lane];
        std::ostringstream where;
        where << op_mnemonic(op) << "(" << narrow.lanes(a)[lane].f << ", " << narrow.lanes(b)[lane].f << ", "
              << narrow.lanes(c)[lane].f << ")";
        EXPECT_EQ(std::bit_cast<uint64_t>(shadow[lane]), fp64.u)
            << where.str() << ": shadow " << shadow[lane] << ", Fp64 " << fp64.f;
        ++compared;
      }
    }
    checker.end_batch(kAllLanes);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(compared, results.size() * grid * grid * grid);
}

}  // namespace
}  // namespace glint
