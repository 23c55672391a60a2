// Tests of interp/dot_fusion: which runs of products and sums become Dot,
// Normalize and multiply-add ops, and that a run for outputs with them gives
// run()'s outputs, step count and step-budget error bit for bit, NaN,
// infinities, signed zeros and denormals included.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "interp/dot_fusion.h"
#include "interp/executor.h"
#include "tests/program_builder.h"
#include "tests/run_for_outputs_check.h"

namespace glint {
namespace {

using testing_support::ProgramBuilder;

constexpr LaneMask kAllLanes = ~LaneMask{0};

// The code a run for outputs executes (Executor::run_for_outputs).
ElidedCode fused_code(const Program& program) {
  ElidedCode code = elide_copies(program);
  fuse_dot_products(program, code);
  fuse_products_into_sums(program, code);
  return code;
}

size_t count_of(const ElidedCode& code, Op op) {
  size_t count = 0;
  for (const Instruction& instruction : code.code) count += instruction.op == op ? 1 : 0;
  return count;
}

// The component counts of the code's fused ops of one kind, in order.
std::vector<int32_t> sizes_of(const ElidedCode& code, Op op) {
  std::vector<int32_t> sizes;
  for (const Instruction& instruction : code.code) {
    if (instruction.op == op) sizes.push_back(instruction.imm);
  }
  return sizes;
}
std::vector<int32_t> dot_sizes(const ElidedCode& code) { return sizes_of(code, Op::Dot); }

uint64_t total_steps(const ElidedCode& code) {
  uint64_t total = 0;
  for (uint32_t steps : code.steps) total += steps;
  return total;
}

// dot(a, b) over `components` registers as the lowering writes it, into `result`.
void emit_dot(ProgramBuilder& builder, uint32_t a, uint32_t b, uint32_t components, uint32_t result) {
  uint32_t sum = builder.float_reg();
  const uint32_t first = builder.float_reg();
  builder.emit(Op::FloatMultiply, first, a, b);
  const uint32_t second = builder.float_reg();
  builder.emit(Op::FloatMultiply, second, a + 1, b + 1);
  builder.emit(Op::FloatAdd, components == 2 ? result : sum, first, second);
  for (uint32_t k = 2; k < components; ++k) {
    const uint32_t product = builder.float_reg();
    builder.emit(Op::FloatMultiply, product, a + k, b + k);
    const uint32_t next = k + 1 == components ? result : builder.float_reg();
    builder.emit(Op::FloatAdd, next, sum, product);
    sum = next;
  }
}

// normalize(v) over `components` registers as the lowering writes it, into x .. x + components - 1.
void emit_normalize(ProgramBuilder& builder, uint32_t v, uint32_t components, uint32_t x) {
  const uint32_t length_squared = builder.float_reg();
  emit_dot(builder, v, v, components, length_squared);
  const uint32_t scale = builder.float_reg();
  builder.emit(Op::InverseSqrt, scale, length_squared);
  for (uint32_t k = 0; k < components; ++k) builder.emit(Op::FloatMultiply, x + k, v + k, scale);
}

// The values a driver must carry through a dot product: quiet NaNs
// with payloads, infinities, signed zeros, denormals (flushed by Fp32, kept
// by Fp64), and numbers whose products overflow or underflow.
std::vector<float> awkward_values() {
  return {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 3.0e38f, -3.0e38f, 1.0e-20f, 1.0e-39f, -1.0e-39f,
          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
          std::bit_cast<float>(0x7fc00001u), std::bit_cast<float>(0xffc12345u), 0.1f, 7.25f,
          // Plain numbers whose sums round, so an order other than the lowering's shows.
          1.0f / 3.0f, -2.2f, 12345.678f, 0.3f, -1.0e-3f, 6.02e7f};
}

void fill_awkward(Executor& executor, uint32_t first, uint32_t count, uint32_t salt) {
  const std::vector<float> values = awkward_values();
  for (uint32_t reg = first; reg < first + count; ++reg) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const size_t pick = (static_cast<size_t>(lane) * 7 + reg * 3 + salt) % values.size();
      executor.lanes(reg)[lane].f = values[pick] * (lane % 5 == 0 ? 1.0f : 1.5f);
    }
  }
}

// The same bits, or NaN for NaN: which operand's NaN an add or multiply
// passes on is the compiler's choice of operand order (interp/dot_fusion.h).
bool same_value(Scalar fused, Scalar whole) {
  return fused.u == whole.u || (std::isnan(fused.f) && std::isnan(whole.f));
}

// With each vec4 of `inputs` filled with every awkward value, for all lanes
// and under a divided mask, in the driver's float model and the fp64
// reference: the run for outputs gives run()'s steps and `outputs`.
void expect_outputs_as_in_run(const Program& program, const std::vector<uint32_t>& inputs,
                              const std::vector<uint32_t>& outputs) {
  for (FloatModel model : {FloatModel::Fp32, FloatModel::Fp64}) {
    for (uint32_t salt = 0; salt < 16; ++salt) {
      ExecutionOptions options;
      options.float_model = model;
      Executor whole(program), for_outputs(program);
      for (Executor* run : {&whole, &for_outputs}) {
        const uint32_t salts[] = {salt, salt * 5 + 1, salt * 3 + 2, salt * 7 + 3};
        for (size_t k = 0; k < inputs.size(); ++k) fill_awkward(*run, inputs[k], 4, salts[k % 4]);
      }
      const LaneMask present = salt % 2 == 0 ? kAllLanes : 0x0f0f'f0f0'00ff'ff01ull;
      ASSERT_FALSE(whole.run(present, options).failed());
      ASSERT_FALSE(for_outputs.run_for_outputs(present, options).failed());
      EXPECT_EQ(for_outputs.steps(), whole.steps());
      for (int lane = 0; lane < kBatchLanes; ++lane) {
        if ((present >> lane & 1) == 0) continue;
        for (uint32_t output : outputs) {
          EXPECT_TRUE(same_value(for_outputs.lanes(output)[lane], whole.lanes(output)[lane]))
              << "model " << static_cast<int>(model) << " salt " << salt << " lane " << lane << " r" << output
              << ": " << for_outputs.lanes(output)[lane].f << " against " << whole.lanes(output)[lane].f;
        }
      }
    }
  }
}

// What a vec2 dot's second product reads and its sum adds, given the two
// vectors and the two products' registers.
struct TwoProducts {
  uint32_t second_a, second_b, sum_a, sum_b;
};

// Whether `fmul first, a, b; fmul second, …; fadd gl_FragColor.r, …` with
// the operands `pick` gives becomes a Dot.
template <class Pick>
bool two_products_fuse(const Pick& pick) {
  ProgramBuilder builder;
  const uint32_t a = builder.varying("a", 4), b = builder.varying("b", 4);
  const uint32_t color = builder.frag_color();
  const uint32_t first = builder.float_reg(), second = builder.float_reg();
  const TwoProducts operands = pick(a, b, first, second);
  builder.emit(Op::FloatMultiply, first, a, b);
  builder.emit(Op::FloatMultiply, second, operands.second_a, operands.second_b);
  builder.emit(Op::FloatAdd, color, operands.sum_a, operands.sum_b);
  return !dot_sizes(fused_code(builder.program)).empty();
}

TEST(DotFusion, DotsOfTwoThreeAndFourComponentsBecomeOneOpEach) {
  ProgramBuilder builder;
  const uint32_t a = builder.varying("a", 4), b = builder.varying("b", 4);
  const uint32_t color = builder.frag_color();
  emit_dot(builder, a, b, 2, color);
  emit_dot(builder, a, b, 3, color + 1);
  emit_dot(builder, a, a, 4, color + 2);  // a length squared: both operands one vector
  builder.emit(Op::Move, color + 3, a);

  const ElidedCode code = fused_code(builder.program);
  EXPECT_EQ(dot_sizes(code), (std::vector<int32_t>{2, 3, 4}));
  ASSERT_EQ(code.code.size(), 4u);
  EXPECT_EQ(code.code[2].dst, color + 2);
  EXPECT_EQ(code.code[2].a, a);
  EXPECT_EQ(code.code[2].b, a);
  // Each Dot counts the instructions it stands for and ends where they end.
  EXPECT_EQ(code.steps[0], 3u);
  EXPECT_EQ(code.steps[1], 5u);
  EXPECT_EQ(code.steps[2], 7u);
  EXPECT_EQ(code.original_pc[2], 14u);
  EXPECT_EQ(total_steps(code), builder.program.code.size());
}

TEST(DotFusion, NormalizationsIntoTheirOwnOrSeparateRegistersBecomeOneOp) {
  ProgramBuilder builder;
  const uint32_t v = builder.varying("v", 4);
  const uint32_t color = builder.frag_color();
  const uint32_t separate = builder.reg(ScalarKind::Float, 3);
  emit_normalize(builder, v, 3, separate);
  emit_normalize(builder, v, 4, color);
  emit_normalize(builder, separate, 2, separate);  // in place, as v = normalize(v) can be
  const ElidedCode code = fused_code(builder.program);
  EXPECT_EQ(sizes_of(code, Op::Normalize), (std::vector<int32_t>{3, 4, 2}));
  EXPECT_TRUE(dot_sizes(code).empty());
  ASSERT_EQ(code.code.size(), 3u);
  EXPECT_EQ(code.code[1].dst, color);
  EXPECT_EQ(code.code[1].a, v);
  EXPECT_EQ(code.steps[0], 9u);  // a vec3 dot of 5, inversesqrt, 3 products
  EXPECT_EQ(total_steps(code), builder.program.code.size());

  // Into registers that overlap the vector's, one component along: the
  // first product would overwrite a component the second reads.
  ProgramBuilder shifted;
  const uint32_t w = shifted.reg(ScalarKind::Float, 4);
  shifted.program.varyings.push_back(ProgramBuilder::float_variable("w", 4, w));
  const uint32_t out = shifted.frag_color();
  emit_normalize(shifted, w, 3, w + 1);
  shifted.emit(Op::Move, out, w + 3);
  const ElidedCode kept = fused_code(shifted.program);
  EXPECT_TRUE(sizes_of(kept, Op::Normalize).empty());
  EXPECT_EQ(dot_sizes(kept), (std::vector<int32_t>{3}));
}

TEST(DotFusion, ARunWithAProductOrSumReadElsewhereOrSpreadOutStays) {
  // The product of the first components is also read on its own.
  {
    ProgramBuilder builder;
    const uint32_t a = builder.varying("a", 3), b = builder.varying("b", 3);
    const uint32_t color = builder.frag_color();
    emit_dot(builder, a, b, 3, color);
    builder.emit(Op::Move, color + 1, builder.program.code[0].dst);
    EXPECT_TRUE(dot_sizes(fused_code(builder.program)).empty());
  }
  // The partial sum of a vec3's dot is an output, so the dot stops there.
  {
    ProgramBuilder builder;
    const uint32_t a = builder.varying("a", 3), b = builder.varying("b", 3);
    const uint32_t color = builder.frag_color();
    const uint32_t first = builder.float_reg(), second = builder.float_reg(), third = builder.float_reg();
    builder.emit(Op::FloatMultiply, first, a, b);
    builder.emit(Op::FloatMultiply, second, a + 1, b + 1);
    builder.emit(Op::FloatAdd, color, first, second);
    builder.emit(Op::FloatMultiply, third, a + 2, b + 2);
    builder.emit(Op::FloatAdd, color + 1, color, third);
    // The vec2 dot into gl_FragColor.r fuses; the sum reading it cannot join.
    EXPECT_EQ(dot_sizes(fused_code(builder.program)), (std::vector<int32_t>{2}));
  }
  // Two products and their sum as the lowering writes a vec2's dot fuse; any
  // other registers or order is some other sum and stays.
  EXPECT_TRUE(two_products_fuse([](uint32_t a, uint32_t b, uint32_t first, uint32_t second) {
    return TwoProducts{a + 1, b + 1, first, second};
  }));
  // Components that are not consecutive registers (a swizzle, a matrix row).
  EXPECT_FALSE(two_products_fuse([](uint32_t a, uint32_t b, uint32_t first, uint32_t second) {
    return TwoProducts{a + 2, b + 2, first, second};
  }));
  // The second product's operands swapped, or the sum taken the other way round.
  EXPECT_FALSE(two_products_fuse([](uint32_t a, uint32_t b, uint32_t first, uint32_t second) {
    return TwoProducts{b + 1, a + 1, first, second};
  }));
  EXPECT_FALSE(two_products_fuse([](uint32_t a, uint32_t b, uint32_t first, uint32_t second) {
    return TwoProducts{a + 1, b + 1, second, first};
  }));
}

// Dots in straight code and under an if that divides the lanes, over every
// awkward value: the outputs of the run for outputs are run()'s, bit for bit,
// in both the driver's float model and the fp64 reference.
TEST(DotFusion, DotsOfNaNInfinitiesZerosAndDenormalsKeepTheirBits) {
  ProgramBuilder builder;
  const uint32_t a = builder.varying("a", 4), b = builder.varying("b", 4);
  const uint32_t color = builder.frag_color();
  const uint32_t zero = builder.float_constant(0.0f);
  emit_dot(builder, a, b, 4, color);
  emit_dot(builder, b, a, 3, color + 1);
  const uint32_t positive = builder.bool_reg();
  builder.emit(Op::FloatGreater, positive, a + 3, zero);
  builder.if_begin(positive);
  emit_dot(builder, a + 1, b + 2, 2, color + 2);
  builder.else_branch();
  emit_dot(builder, b, b, 3, color + 2);
  builder.end_if();
  const uint32_t unit = builder.reg(ScalarKind::Float, 3);
  emit_normalize(builder, b + 1, 3, unit);
  emit_dot(builder, unit, a, 3, color + 3);
  const ElidedCode code = fused_code(builder.program);
  ASSERT_EQ(dot_sizes(code), (std::vector<int32_t>{4, 3, 2, 3, 3}));
  ASSERT_EQ(sizes_of(code, Op::Normalize), (std::vector<int32_t>{3}));

  expect_outputs_as_in_run(builder.program, {a, b}, {color, color + 1, color + 2, color + 3});
}

// A Dot counts its run's steps; a product dropped before its sum counts its
// step on the next instruction, as a dropped copy does.
TEST(DotFusion, TheStepBudgetRunsOutWhereTheWholeCodesDoes) {
  ProgramBuilder builder;
  const uint32_t a = builder.varying("a", 3);
  const uint32_t color = builder.frag_color();
  builder.at_line(3);
  builder.loop_begin();
  builder.at_line(4);
  builder.emit(Op::Statement);
  emit_dot(builder, a, a, 3, color);
  const uint32_t product = builder.float_reg();
  builder.emit(Op::FloatMultiply, product, a, a + 1);
  builder.at_line(5);
  builder.emit(Op::Statement);
  builder.emit(Op::FloatAdd, color + 1, color, a);
  builder.at_line(6);
  builder.emit(Op::FloatSubtract, color + 2, a + 2, product);
  builder.loop_end();
  const ElidedCode code = fused_code(builder.program);
  ASSERT_EQ(dot_sizes(code), (std::vector<int32_t>{3}));
  ASSERT_EQ(count_of(code, Op::SubtractProduct), 1u);

  testing_support::expect_budget_runs_out_as_in_run(builder.program,
                                                    {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 1000, 1001, 1006});
}

// Products that only a sum reads, next to it or a few instructions before,
// are summed where they are made; a product read twice, one whose factor
// changes before the sum, one an if stands between, one that is an output
// and one added to itself stay. Under a divided mask, over every awkward
// value, in fp32 and fp64, the outputs are run()'s.
TEST(DotFusion, ProductsReadOnlyByASumAreSummedWhereTheyAreMade) {
  ProgramBuilder builder;
  const uint32_t a = builder.varying("a", 4), b = builder.varying("b", 4), c = builder.varying("c", 4);
  const uint32_t color = builder.frag_color();
  const uint32_t data = builder.reg(ScalarKind::Float, 8);
  builder.program.builtins.frag_data = data;
  builder.program.builtins.frag_data_count = 2;
  const auto product = [&](uint32_t x, uint32_t y) {
    const uint32_t t = builder.float_reg();
    builder.emit(Op::FloatMultiply, t, x, y);
    return t;
  };
  // Next to their sums, in every order of operands.
  builder.emit(Op::FloatAdd, color, product(a, b), c);
  builder.emit(Op::FloatAdd, color + 1, c + 1, product(a + 1, b + 1));
  builder.emit(Op::FloatSubtract, color + 2, product(a + 2, b + 2), c + 2);
  builder.emit(Op::FloatSubtract, color + 3, c + 3, product(a + 3, b));
  // Apart from them, as the lowering writes r = 2.0 * d * n - l per component.
  const uint32_t first = product(a, c + 1), second = product(b + 2, c + 3);
  builder.emit(Op::FloatSubtract, data, first, a + 3);
  builder.emit(Op::FloatSubtract, data + 1, second, b + 1);
  // These stay: read twice; a factor written before the sum; an if between;
  // an output; added to itself.
  const uint32_t twice = product(a, a);
  builder.emit(Op::FloatAdd, data + 2, twice, c);
  builder.emit(Op::FloatAdd, data + 3, twice, b);
  const uint32_t factor = builder.float_reg();
  builder.emit(Op::FloatAdd, factor, a, b);
  const uint32_t changed = product(factor, c);
  builder.emit(Op::FloatMultiply, factor, factor, b + 3);
  builder.emit(Op::FloatAdd, data + 4, changed, factor);
  const uint32_t across = product(b, c);
  const uint32_t positive = builder.bool_reg();
  builder.emit(Op::FloatGreater, positive, a + 1, c + 2);
  builder.if_begin(positive);
  builder.emit(Op::FloatAdd, data + 5, across, a + 2);
  builder.end_if();
  builder.emit(Op::FloatMultiply, data + 6, c, c + 1);
  builder.emit(Op::FloatSubtract, data + 7, data + 6, a);
  builder.emit(Op::FloatAdd, data + 7, data + 7, product(b + 1, b + 3));  // fuses: one reader, itself apart
  const uint32_t doubled = product(c + 2, a + 1);
  builder.emit(Op::FloatAdd, data + 7, doubled, doubled);

  const ElidedCode code = fused_code(builder.program);
  EXPECT_EQ(count_of(code, Op::MultiplyAdd), 3u);
  EXPECT_EQ(count_of(code, Op::MultiplySubtract), 3u);
  EXPECT_EQ(count_of(code, Op::SubtractProduct), 1u);
  EXPECT_EQ(count_of(code, Op::FloatMultiply), 6u);  // twice, changed, the one into factor, across, data + 6, doubled
  EXPECT_EQ(total_steps(code), builder.program.code.size());

  expect_outputs_as_in_run(builder.program, {a, b, c},
                           {color, color + 1, color + 2, color + 3, data, data + 1, data + 2, data + 3, data + 4,
                            data + 5, data + 6, data + 7});

  // A sum is looked for up to 32 instructions after its product, which keeps
  // the pass linear in a long straight shader.
  for (const int between : {30, 40}) {
    ProgramBuilder far;
    const uint32_t x = far.varying("x", 2);
    const uint32_t out = far.frag_color();
    const uint32_t made = far.float_reg();
    far.emit(Op::FloatMultiply, made, x, x + 1);
    for (int k = 0; k < between; ++k) far.emit(Op::FloatAdd, out + 1, x, x);
    far.emit(Op::FloatAdd, out, made, x);
    EXPECT_EQ(count_of(fused_code(far.program), Op::MultiplyAdd), between < 32 ? 1u : 0u) << between;
  }
}

// A fused op the executor is handed must name registers that exist.
TEST(DotFusion, AFusedOpPastTheLastRegisterOrOfTheWrongSizeIsRefused) {
  ProgramBuilder builder;
  const uint32_t a = builder.varying("a", 3);
  const uint32_t color = builder.frag_color();
  builder.emit(Op::Dot, color, a, color + 2, kNoRegister, 3);  // color + 2 .. color + 4: one past the end
  EXPECT_THROW(Executor{builder.program}, ProgramError);
  builder.program.code[0] = Instruction{.op = Op::Dot, .dst = color, .a = a, .b = a, .imm = 5};
  EXPECT_THROW(Executor{builder.program}, ProgramError);
  builder.program.code[0].imm = 3;
  EXPECT_NO_THROW(Executor{builder.program});
  // A Normalize writes its imm registers, so they too must exist.
  builder.program.code[0] = Instruction{.op = Op::Normalize, .dst = color + 2, .a = a, .imm = 3};
  EXPECT_THROW(Executor{builder.program}, ProgramError);
  builder.program.code[0] = Instruction{.op = Op::Normalize, .dst = color, .a = a, .imm = 1};
  EXPECT_THROW(Executor{builder.program}, ProgramError);
  builder.program.code[0].imm = 3;
  EXPECT_NO_THROW(Executor{builder.program});
}

// The lecture's five tasks, as the assignment's reference page has them: each
// fuses its dot products, and every lane's colour of a run for outputs is
// run()'s, for lanes lit, unlit and degenerate (a zero normal).
TEST(DotFusion, TheLecturesFiveTasksKeepTheirColours) {
  // The page's vertex shader reads three.js's vertex colours.
  const MaterialOptions kVertexColors{.raw = false, .vertex_colors = true};
  const std::string page = std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/reference.html";
  const char* const fragments[] = {"phong_lambert.frag", "phong_phong.frag", "blinn_phong.frag", "cook_torrance.frag",
                                   "toon.frag"};
  for (const char* fragment : fragments) {
    SCOPED_TRACE(fragment);
    const CompiledPair compiled = compile_pair(load_page(page + "#phong.vert," + fragment), kVertexColors);
    ASSERT_TRUE(compiled.ok());
    const Program& program = compiled.fragment;
    const ElidedCode code = fused_code(program);
    EXPECT_GE(dot_sizes(code).size() + sizes_of(code, Op::Normalize).size(), 3u);

    Executor whole(program), for_outputs(program);
    for (Executor* run : {&whole, &for_outputs}) {
      for (const Variable& varying : program.varyings) {
        if (varying.first_register == kNoRegister) continue;
        for (uint32_t c = 0; c < varying.type.register_count(); ++c) {
          for (int lane = 0; lane < kBatchLanes; ++lane) {
            // Lane 0's normal is zero; the rest point every way.
            const float value = std::sin(static_cast<float>(lane * 3 + c * 7 + varying.first_register));
            run->lanes(varying.first_register + c)[lane].f = lane == 0 ? 0.0f : value;
          }
        }
      }
      if (const Variable* light = program.find_uniform("light_position")) {
        for (uint32_t c = 0; c < 3; ++c) run->broadcast(light->first_register + c, Scalar{.f = 5.0f});
      }
    }
    ASSERT_FALSE(whole.run(kAllLanes, ExecutionOptions{}).failed());
    ASSERT_FALSE(for_outputs.run_for_outputs(kAllLanes, ExecutionOptions{}).failed());
    EXPECT_EQ(for_outputs.steps(), whole.steps());
    const uint32_t color = program.builtins.frag_color;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      for (uint32_t c = 0; c < 4; ++c) {
        EXPECT_TRUE(same_value(for_outputs.lanes(color + c)[lane], whole.lanes(color + c)[lane])) << lane << " " << c;
      }
    }
  }
}

}  // namespace
}  // namespace glint
