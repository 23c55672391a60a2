// DynamicChecker: domain checks before each op, NaN/Inf and shadow fp64
// after it. Only real (non-helper) lanes are counted.
#include "interp/dynamic_checks.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "interp/defined_values.h"
#include "interp/float_ops.h"
#include "interp/op_writes.h"

namespace glint {

namespace {

constexpr double kFloatEpsilon = 5.96e-8;  // 2^-24, fp32's unit roundoff

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

bool is_float_op(Op op) { return op_group(op) == OpGroup::Float; }

// How much a relative error in the operands grows in the result (the
// relative condition number), from the exact (fp64) operands.
double condition_number(Op op, double a, double b, double c, double result) {
  const double tiny = 1e-300;
  const double magnitude = std::fabs(result) + tiny;
  switch (op) {
    case Op::FloatAdd: return (std::fabs(a) + std::fabs(b)) / magnitude;
    case Op::FloatSubtract: return (std::fabs(a) + std::fabs(b)) / magnitude;
    case Op::Mix: return (std::fabs(a * (1.0 - c)) + std::fabs(b * c)) / magnitude;
    case Op::Pow: return std::max(std::fabs(b), std::fabs(b * std::log(std::fabs(a) + tiny)));
    case Op::Exp: return std::fabs(a);
    case Op::Exp2: return std::fabs(a * std::log(2.0));
    case Op::Log:
    case Op::Log2: return 1.0 / (std::fabs(std::log(std::fabs(a) + tiny)) + tiny);
    case Op::Sin: return std::fabs(a * std::cos(a)) / magnitude;
    case Op::Cos: return std::fabs(a * std::sin(a)) / magnitude;
    case Op::Tan: return std::fabs(a / (std::sin(a) * std::cos(a) + tiny));
    case Op::Asin:
    case Op::Acos: return std::fabs(a) / (std::sqrt(std::max(0.0, 1.0 - a * a)) * magnitude + tiny);
    case Op::Atan: return std::fabs(a) / ((1.0 + a * a) * magnitude);
    case Op::Fract:
    case Op::Mod: return std::fabs(a) / magnitude;
    case Op::Sqrt:
    case Op::InverseSqrt: return 0.5;
    default: return 1.0;
  }
}

// Calls visit(reg, lanes) for each register the instruction writes with the
// active lanes that write it: all of them, or for an indexed store each lane
// its own element, which `index_of(lane)` names.
template <class IndexOf, class Visit>
void for_each_write(const Instruction& instruction, LaneMask active, IndexOf index_of, Visit visit) {
  if (op_writes(instruction.op) != OpWrites::Indexed) {
    registers_written(instruction).for_each([&](uint32_t reg) { visit(reg, active); });
    return;
  }
  for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    visit(registers_written(instruction, index_of(lane)).first, LaneMask{1} << lane);
  }
}

double relative_error(double computed, double reference) {
  if (std::isnan(computed) || std::isnan(reference)) return std::isnan(computed) == std::isnan(reference) ? 0.0 : 1.0;
  if (computed == reference) return 0.0;
  return std::fabs(computed - reference) / std::max(std::fabs(reference), 1e-30);
}

}  // namespace

const char* check_kind_name(CheckKind kind) {
  switch (kind) {
    case CheckKind::NanOrInf: return "nan-inf";
    case CheckKind::PowDomain: return "pow-domain";
    case CheckKind::LogDomain: return "log-domain";
    case CheckKind::SqrtDomain: return "sqrt-domain";
    case CheckKind::InverseSqrtDomain: return "inversesqrt-domain";
    case CheckKind::AsinAcosDomain: return "asin-acos-domain";
    case CheckKind::AtanZero: return "atan-zero";
    case CheckKind::DivideByZero: return "divide-by-zero";
    case CheckKind::ModZero: return "mod-zero";
    case CheckKind::NormalizeZero: return "normalize-zero";
    case CheckKind::ClampBounds: return "clamp-bounds";
    case CheckKind::SmoothstepEdges: return "smoothstep-edges";
    case CheckKind::IndexOutOfRange: return "index-out-of-range";
    case CheckKind::ReadBeforeWrite: return "read-before-write";
    case CheckKind::StepBudget: return "step-budget";
    case CheckKind::PrecisionLoss: return "precision-loss";
    case CheckKind::NearSingular: return "near-singular";
    case CheckKind::DivisorSignChange: return "divisor-sign-change";
    case CheckKind::Amplification: return "amplification";
    case CheckKind::UlpDeparture: return "fp32-departure";
  }
  return "?";
}

DynamicChecker::DynamicChecker(const Program& program, const DynamicCheckOptions& options)
    : program_(program), options_(options) {
  const uint32_t registers = program.register_count();
  local_register_.assign(registers, 0);
  for (const LocalVariable& local : program.locals) {
    if (local.is_parameter || local.variable.first_register == kNoRegister) continue;
    const uint32_t count = local.variable.type.register_count();
    for (uint32_t r = 0; r < count && local.variable.first_register + r < registers; ++r) {
      local_register_[local.variable.first_register + r] = 1;
    }
  }
  written_.assign(registers, 0);
  if (options_.shadow_fp64) {
    shadow_.assign(static_cast<size_t>(registers) * kBatchLanes, 0.0);
    amplifiers_.assign(kBatchLanes, Amplifier{});
    for (uint32_t pc = 0; pc < program.code.size(); ++pc) {
      const uint32_t dst = program.code[pc].dst;
      if (std::find(options_.output_registers.begin(), options_.output_registers.end(), dst) !=
              options_.output_registers.end() &&
          program.locations[program.code[pc].location].line != 0 && program.locations[program.code[pc].location].file == 0) {
        last_output_pc_ = pc;
      }
    }
  }
}

SourceLocation DynamicChecker::student_location(uint32_t pc) const {
  const uint32_t index = program_.code[pc].location;
  SourceLocation where = index < program_.locations.size() ? program_.locations[index] : SourceLocation{};
  // Prelude code has no student line: name the student's call into it.
  for (int depth = 0; (where.line == 0 || where.file != 0) && where.call != 0 && where.call < program_.calls.size() &&
                     depth < 64;
       ++depth) {
    where = program_.calls[where.call].call_site;
  }
  return where;
}

bool DynamicChecker::at_call_of(uint32_t pc, const char* function) const {
  // normalize(x) is lowered as x * inversesqrt(dot(x, x)) (frontend/builtins/geometric.cpp).
  if (std::string(function) != "normalize" || pc + 1 >= program_.code.size()) return false;
  const Instruction& root = program_.code[pc];
  const Instruction& next = program_.code[pc + 1];
  return root.op == Op::InverseSqrt && next.op == Op::FloatMultiply && next.b == root.dst &&
         next.location == root.location;
}

void DynamicChecker::begin_batch(const Executor& executor, LaneMask real_lanes, LaneDescriber describe) {
  executor_ = &executor;
  real_lanes_ = real_lanes;
  describe_ = std::move(describe);
  for (auto& [key, entry] : entries_) entry.batch_lanes = 0;
  for (LaneMask hit = hit_lanes_; hit != 0; hit &= hit - 1) first_hits_[std::countr_zero(hit)] = LaneHit{};
  hit_lanes_ = 0;
  std::fill(written_.begin(), written_.end(), LaneMask{0});
  if (options_.shadow_fp64) {
    for (uint32_t reg = 0; reg < program_.register_count(); ++reg) {
      const Scalar* lanes = executor.lanes(reg);
      double* shadow = &shadow_[static_cast<size_t>(reg) * kBatchLanes];
      const ScalarKind kind = program_.register_kinds[reg];
      for (int lane = 0; lane < kBatchLanes; ++lane) {
        shadow[lane] = kind == ScalarKind::Float ? static_cast<double>(lanes[lane].f) : static_cast<double>(lanes[lane].i);
      }
    }
    std::fill(amplifiers_.begin(), amplifiers_.end(), Amplifier{});
    departed_ = 0;
  }
}

void DynamicChecker::end_batch(LaneMask finished) {
  invocations_ += static_cast<uint64_t>(std::popcount(real_lanes_));
  for (auto& [key, entry] : entries_) {
    entry.finding.count += static_cast<uint64_t>(std::popcount(entry.batch_lanes));
    entry.batch_lanes = 0;
  }
  const bool fragment = program_.stage == Stage::Fragment;
  // The colour a finite blow-up shows in: red, green or blue off [0, 1].
  LaneMask off_range = 0;
  if (fragment && executor_ != nullptr && options_.output_registers.size() >= 3) {
    for (LaneMask lanes = finished & real_lanes_; lanes != 0; lanes &= lanes - 1) {
      const int lane = std::countr_zero(lanes);
      for (size_t c = 0; c < 3; ++c) {
        const float value = executor_->lanes(options_.output_registers[c])[lane].f;
        if (value > 1.0f || value < 0.0f) off_range |= LaneMask{1} << lane;
      }
    }
  }
  near_singular_.end_batch(off_range);
  if (!options_.shadow_fp64 || executor_ == nullptr) return;
  LaneMask lanes = finished & real_lanes_;
  while (lanes != 0) {
    const int lane = std::countr_zero(lanes);
    lanes &= lanes - 1;
    double worst = 0.0;
    for (uint32_t reg : options_.output_registers) {
      const double computed = executor_->lanes(reg)[lane].f;
      const double reference = shadow_[static_cast<size_t>(reg) * kBatchLanes + lane];
      double levels = 0.0;
      if (fragment) {
        // What the framebuffer sees: both clamped to [0, 1], in 8-bit levels.
        const auto unorm = [](double v) { return std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0) * 255.0; };
        levels = std::fabs(unorm(computed) - unorm(reference));
      } else {
        levels = relative_error(computed, reference) * 255.0;
      }
      worst = std::max(worst, levels);
    }
    if (worst <= options_.level_threshold) continue;
    const Amplifier& amplifier = amplifiers_[lane];
    const uint32_t pc = amplifier.pc != kNoRegister ? amplifier.pc : last_output_pc_;
    // fp32 carries about 7 significant decimal digits, so a larger
    // condition number (a cancellation to exactly zero gives ~1e300) means
    // every digit is lost, not more than there are.
    constexpr double kFloatDigits = 7.0;
    const double digits = std::log10(std::max(1.0, amplifier.condition));
    const std::string lost = digits >= kFloatDigits
                                 ? "all ~7 significant digits of fp32 (condition number > 1e7)"
                                 : std::to_string(static_cast<int>(std::lround(digits))) +
                                       " digits (condition number ~" + number(amplifier.condition) + ")";
    std::string message =
        amplifier.pc != kNoRegister
            ? "the fp32 result departs from fp64 by up to " + number(worst) + (fragment ? " levels" : " (relative x255)") +
                  "; this line is the first to depart from fp64, and amplifies its inputs' error by " +
                  (digits >= kFloatDigits ? std::string("more than 10^7")
                                          : "~10^" + std::to_string(static_cast<int>(std::lround(digits)))) +
                  ", losing " + lost
            : "the fp32 result departs from fp64 by up to " + number(worst) +
                  (fragment ? " levels" : " (relative x255)") + ", from rounding accumulated over many ops";
    const uint32_t location = program_.code[pc].location;
    auto [it, inserted] = entries_.try_emplace({location, CheckKind::PrecisionLoss});
    Entry& entry = it->second;
    if (inserted) {
      entry.finding.kind = CheckKind::PrecisionLoss;
      entry.finding.stage = program_.stage;
      entry.finding.pc = pc;
      entry.finding.where = student_location(pc);
      entry.finding.message = message;
      entry.finding.condition = amplifier.condition;
      const LaneName name = lane_name(lane);
      entry.finding.example = name.text + (amplifier.operands.empty() ? std::string() : ": " + amplifier.operands);
      entry.finding.example_tag = name.tag;
    }
    if (worst > entry.finding.departure) {
      entry.finding.departure = worst;
      entry.finding.message = message;
      entry.finding.condition = std::max(entry.finding.condition, amplifier.condition);
    }
    ++entry.finding.count;
  }
}

void DynamicChecker::note_error(const ExecutionError& error) {
  if (!error.failed()) return;
  // The executor reports the loop it stopped in; find an instruction there.
  uint32_t pc = 0;
  for (uint32_t p = 0; p < program_.code.size(); ++p) {
    const SourceLocation where = student_location(p);
    if (where.line == error.where.line && where.file == error.where.file) {
      pc = p;
      break;
    }
  }
  auto [it, inserted] = entries_.try_emplace({program_.code.empty() ? 0 : program_.code[pc].location,
                                              CheckKind::StepBudget});
  DynamicFinding& finding = it->second.finding;
  if (inserted) {
    finding.kind = CheckKind::StepBudget;
    finding.stage = program_.stage;
    finding.pc = pc;
    finding.where = error.where;
    finding.message = error.message;
    const LaneName name = lane_name(0);
    finding.example = describe_ ? "batch starting at " + name.text : "";
    finding.example_tag = name.tag;
  }
  finding.count += static_cast<uint64_t>(std::popcount(real_lanes_));
}

LaneName DynamicChecker::lane_name(int lane) const {
  return describe_ ? describe_(lane) : LaneName{"lane " + std::to_string(lane), 0};
}

void DynamicChecker::report(CheckKind kind, uint32_t pc, LaneMask lanes, const std::string& operands,
                            const std::string& message) {
  lanes &= real_lanes_;
  if (lanes == 0) return;
  for (LaneMask first = lanes & ~hit_lanes_; first != 0; first &= first - 1)
    first_hits_[std::countr_zero(first)] = LaneHit{true, kind, student_location(pc)};
  hit_lanes_ |= lanes;
  const uint32_t location = program_.code[pc].location;
  auto [it, inserted] = entries_.try_emplace({location, kind});
  Entry& entry = it->second;
  if (inserted) {
    entry.finding.kind = kind;
    entry.finding.stage = program_.stage;
    entry.finding.pc = pc;
    entry.finding.where = student_location(pc);
    entry.finding.message = message;
    const int lane = std::countr_zero(lanes);
    const LaneName name = lane_name(lane);
    entry.finding.example = name.text + (operands.empty() ? std::string() : ": " + operands);
    entry.finding.example_tag = name.tag;
  }
  entry.batch_lanes |= lanes;
}

int32_t DynamicChecker::index_value(uint32_t reg, int lane) const {
  return lane_index(program_, *executor_, reg, lane);
}

uint32_t DynamicChecker::loaded_register(const Instruction& instruction, int lane) const {
  const uint32_t element = clamped_element(index_value(instruction.b, lane), instruction.c);
  return instruction.a + element * static_cast<uint32_t>(instruction.imm);
}

std::string DynamicChecker::operand_text(const Instruction& instruction, int lane) const {
  // Arithmetic as the student writes it (1 - 1.00000012), not as the op's mnemonic.
  const char* infix = instruction.op == Op::FloatAdd        ? " + "
                      : instruction.op == Op::FloatSubtract ? " - "
                      : instruction.op == Op::FloatMultiply ? " * "
                      : instruction.op == Op::FloatDivide   ? " / "
                                                            : nullptr;
  if (infix != nullptr) return number(source_values_[0][lane]) + infix + number(source_values_[1][lane]);
  const int sources = op_source_count(instruction.op);
  std::string text = op_mnemonic(instruction.op);
  text += "(";
  for (int s = 0; s < sources && s < 3; ++s) {
    if (s > 0) text += ", ";
    text += number(source_values_[s][lane]);
  }
  return text + ")";
}

void DynamicChecker::before_instruction(uint32_t pc, LaneMask active) {
  if (executor_ == nullptr) return;
  const Instruction& instruction = program_.code[pc];
  const LaneMask lanes = active & real_lanes_;
  check_reads(pc, instruction, active);
  if (instruction.op == Op::LoadIndexed || instruction.op == Op::StoreIndexed) check_index(pc, instruction, lanes);
  if (!is_float_op(instruction.op)) return;
  const int sources = op_source_count(instruction.op);
  finite_sources_ = active;
  for (int s = 0; s < sources && s < 3; ++s) {
    const uint32_t reg = s == 0 ? instruction.a : s == 1 ? instruction.b : instruction.c;
    const Scalar* values = executor_->lanes(reg);
    const bool is_float = program_.register_kinds[reg] == ScalarKind::Float;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      source_values_[s][lane] = is_float ? values[lane].f : static_cast<float>(values[lane].i);
      if (is_float && !std::isfinite(values[lane].f)) finite_sources_ &= ~(LaneMask{1} << lane);
    }
  }
  if (lanes != 0) check_float_domain(pc, instruction, lanes);
}

void DynamicChecker::check_reads(uint32_t pc, const Instruction& instruction, LaneMask active) {
  const int sources = op_source_count(instruction.op);
  const uint32_t operands[4] = {instruction.a, instruction.b, instruction.c, instruction.d};
  const uint32_t count = program_.register_count();
  for (int s = 0; s < sources; ++s) {
    // LoadIndexed's `a` is the array's base: the element read is checked with the index below.
    if (instruction.op == Op::LoadIndexed && s == 0) continue;
    const uint32_t reg = operands[s];
    if (reg >= count || !local_register_[reg]) continue;
    const LaneMask unwritten = active & ~written_[reg];
    if (unwritten != 0) {
      report(CheckKind::ReadBeforeWrite, pc, unwritten, "",
             "a local variable is read before anything was written to it; its value is undefined");
    }
  }
  if (instruction.op == Op::LoadIndexed && instruction.imm > 0 && instruction.c > 0) {
    LaneMask unwritten = 0;
    for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
      const int lane = std::countr_zero(lanes);
      const uint32_t reg = loaded_register(instruction, lane);
      if (reg < count && local_register_[reg] && ((written_[reg] >> lane) & 1u) == 0) unwritten |= LaneMask{1} << lane;
    }
    if (unwritten != 0) {
      report(CheckKind::ReadBeforeWrite, pc, unwritten, "",
             "an array element is read before anything was written to it; its value is undefined");
    }
  }
}

void DynamicChecker::check_index(uint32_t pc, const Instruction& instruction, LaneMask lanes) {
  const int32_t count = static_cast<int32_t>(instruction.c);
  LaneMask outside = 0;
  int first_lane = -1;
  int32_t first_index = 0;
  for (LaneMask rest = lanes; rest != 0; rest &= rest - 1) {
    const int lane = std::countr_zero(rest);
    const int32_t index = index_value(instruction.b, lane);
    if (index < 0 || index >= count) {
      outside |= LaneMask{1} << lane;
      if (first_lane < 0) {
        first_lane = lane;
        first_index = index;
      }
    }
  }
  if (outside == 0) return;
  // GLSL ES 1.00 §4.1.9: indexing outside the array is undefined; glint clamps.
  report(CheckKind::IndexOutOfRange, pc, outside,
         "index " + std::to_string(first_index) + " of an array of " + std::to_string(count),
         "an array index is out of range (undefined behaviour; glint clamps it, a GPU may read anything)");
}

void DynamicChecker::check_float_domain(uint32_t pc, const Instruction& instruction, LaneMask lanes) {
  const float* a = source_values_[0];
  const float* b = source_values_[1];
  const float* c = source_values_[2];
  LaneMask hit = 0;
  CheckKind kind = CheckKind::NanOrInf;
  std::string message;
  const auto test = [&](auto condition) {
    for (LaneMask rest = lanes; rest != 0; rest &= rest - 1) {
      const int lane = std::countr_zero(rest);
      if (condition(lane)) hit |= LaneMask{1} << lane;
    }
  };
  switch (instruction.op) {
    case Op::Pow:
      // GLSL ES 1.00 §8.2: undefined if x < 0, or if x = 0 and y <= 0.
      test([&](int l) { return a[l] < 0.0f || (a[l] == 0.0f && b[l] <= 0.0f); });
      kind = CheckKind::PowDomain;
      message = "pow(x, y) with x < 0, or x = 0 and y <= 0, is undefined (GLSL ES 1.00 §8.2)";
      break;
    case Op::Log:
    case Op::Log2:
      test([&](int l) { return a[l] <= 0.0f; });
      kind = CheckKind::LogDomain;
      message = "log of x <= 0 is undefined (GLSL ES 1.00 §8.2)";
      break;
    case Op::Sqrt:
      test([&](int l) { return a[l] < 0.0f; });
      kind = CheckKind::SqrtDomain;
      message = "sqrt of x < 0 is undefined (GLSL ES 1.00 §8.2)";
      break;
    case Op::InverseSqrt:
      test([&](int l) { return a[l] <= 0.0f; });
      if (at_call_of(pc, "normalize")) {
        kind = CheckKind::NormalizeZero;
        message = "normalize of a zero vector is undefined (GLSL ES 1.00 §8.4)";
      } else {
        kind = CheckKind::InverseSqrtDomain;
        message = "inversesqrt of x <= 0 is undefined (GLSL ES 1.00 §8.2)";
      }
      break;
    case Op::Asin:
    case Op::Acos:
      test([&](int l) { return std::fabs(a[l]) > 1.0f; });
      kind = CheckKind::AsinAcosDomain;
      message = "asin or acos of x outside [-1, 1] is undefined (GLSL ES 1.00 §8.1)";
      break;
    case Op::Atan2:
      test([&](int l) { return a[l] == 0.0f && b[l] == 0.0f; });
      kind = CheckKind::AtanZero;
      message = "atan(y, x) with x = y = 0 is undefined (GLSL ES 1.00 §8.1)";
      break;
    case Op::FloatDivide:
      test([&](int l) { return b[l] == 0.0f; });
      kind = CheckKind::DivideByZero;
      message = "division by zero gives Inf or NaN (GLSL ES 1.00 §4.5.1: unspecified)";
      break;
    case Op::Mod:
      test([&](int l) { return b[l] == 0.0f; });
      kind = CheckKind::ModZero;
      message = "mod(x, 0) divides by zero (x - y * floor(x / y), GLSL ES 1.00 §8.3)";
      break;
    case Op::Clamp:
      test([&](int l) { return b[l] > c[l]; });
      kind = CheckKind::ClampBounds;
      message = "clamp(x, minVal, maxVal) with minVal > maxVal is undefined (GLSL ES 1.00 §8.3)";
      break;
    case Op::Smoothstep:
      test([&](int l) { return a[l] >= b[l]; });
      kind = CheckKind::SmoothstepEdges;
      message = "smoothstep(edge0, edge1, x) with edge0 >= edge1 is undefined (GLSL ES 1.00 §8.3)";
      break;
    default: return;
  }
  if (hit != 0) report(kind, pc, hit, operand_text(instruction, std::countr_zero(hit & real_lanes_)), message);
}

void DynamicChecker::after_instruction(uint32_t pc, LaneMask active) {
  if (executor_ == nullptr) return;
  const Instruction& instruction = program_.code[pc];
  const uint32_t count = program_.register_count();
  const auto index_of = [&](int lane) { return index_value(instruction.b, lane); };
  for_each_write(instruction, active, index_of, [&](uint32_t reg, LaneMask lanes) {
    if (reg < count) written_[reg] |= lanes;
  });
  if (options_.shadow_fp64) shadow_after(pc, instruction, active);
  if (!is_float_op(instruction.op) || program_.register_kinds[instruction.dst] != ScalarKind::Float) return;
  const Scalar* result = executor_->lanes(instruction.dst);
  near_singular_.observe(pc, instruction, source_values_, result, active & real_lanes_ & finite_sources_,
                         [&](int lane) {
                           LaneName name = lane_name(lane);
                           const float* x = source_values_[0];
                           const float* y = source_values_[1];
                           const std::string value = " = " + number(result[lane].f);
                           if (instruction.op == Op::FloatDivide)
                             name.text += ": " + number(x[lane]) + " / " + number(y[lane]) + value;
                           else if (instruction.op == Op::Pow)
                             name.text += ": pow(" + number(x[lane]) + ", " + number(y[lane]) + ")" + value;
                           else
                             name.text += ": inversesqrt(" + number(x[lane]) + ")" + value;
                           return name;
                         });
  LaneMask produced = 0;
  for (LaneMask lanes = active & real_lanes_ & finite_sources_; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    if (!std::isfinite(result[lane].f)) produced |= LaneMask{1} << lane;
  }
  if (produced == 0) return;
  // A domain error already reported at this op says more than "NaN".
  for (CheckKind specific : {CheckKind::PowDomain, CheckKind::LogDomain, CheckKind::SqrtDomain, CheckKind::InverseSqrtDomain,
                             CheckKind::NormalizeZero, CheckKind::AsinAcosDomain, CheckKind::AtanZero,
                             CheckKind::DivideByZero, CheckKind::ModZero, CheckKind::ClampBounds,
                             CheckKind::SmoothstepEdges}) {
    auto it = entries_.find({instruction.location, specific});
    if (it != entries_.end()) produced &= ~it->second.batch_lanes;
  }
  if (produced == 0) return;
  const int lane = std::countr_zero(produced);
  report(CheckKind::NanOrInf, pc, produced, operand_text(instruction, lane) + " = " + number(result[lane].f),
         "this operation turns finite values into NaN or Inf (overflow, or an undefined case)");
}

void DynamicChecker::shadow_after(uint32_t pc, const Instruction& instruction, LaneMask active) {
  const uint32_t count = program_.register_count();
  if (instruction.dst >= count) return;
  const auto shadow_of = [&](uint32_t reg) { return &shadow_[static_cast<size_t>(reg) * kBatchLanes]; };
  const auto index_of = [&](int lane) { return index_value(instruction.b, lane); };
  const Scalar* result = executor_->lanes(instruction.dst);
  double* out = shadow_of(instruction.dst);
  const auto copy_result = [&] {
    const bool is_float = program_.register_kinds[instruction.dst] == ScalarKind::Float;
    for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
      const int lane = std::countr_zero(lanes);
      out[lane] = is_float ? result[lane].f : result[lane].i;
    }
  };
  switch (instruction.op) {
    case Op::Move:
      for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        out[lane] = shadow_of(instruction.a)[lane];
      }
      return;
    case Op::Select:
      for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        // The branch fp32 took is the one followed, as a shadow run does.
        out[lane] = executor_->lanes(instruction.a)[lane].i != 0 ? shadow_of(instruction.b)[lane]
                                                                 : shadow_of(instruction.c)[lane];
      }
      return;
    case Op::LoadIndexed:
      for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        const uint32_t reg = loaded_register(instruction, lane);
        if (reg < count) out[lane] = shadow_of(reg)[lane];
      }
      return;
    case Op::StoreIndexed:
      for_each_write(instruction, active, index_of, [&](uint32_t reg, LaneMask lanes) {
        const int lane = std::countr_zero(lanes);
        if (reg < count) shadow_of(reg)[lane] = shadow_of(instruction.a)[lane];
      });
      return;
    case Op::IntToFloat:
    case Op::BoolToFloat: copy_result(); return;
    default: break;
  }
  if (!is_float_op(instruction.op) || program_.register_kinds[instruction.dst] != ScalarKind::Float) {
    // Ints, bools, textures and derivatives: the shadow takes the fp32 value.
    for_each_write(instruction, active, index_of, [&](uint32_t reg, LaneMask lanes) {
      if (reg >= count) return;
      const Scalar* values = executor_->lanes(reg);
      double* target = shadow_of(reg);
      const bool is_float = program_.register_kinds[reg] == ScalarKind::Float;
      for (; lanes != 0; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        target[lane] = is_float ? values[lane].f : values[lane].i;
      }
    });
    return;
  }
  const int sources = op_source_count(instruction.op);
  const double* sa = sources > 0 ? shadow_of(instruction.a) : nullptr;
  const double* sb = sources > 1 ? shadow_of(instruction.b) : nullptr;
  const double* sc = sources > 2 ? shadow_of(instruction.c) : nullptr;
  for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    const double a = sa ? sa[lane] : 0.0, b = sb ? sb[lane] : 0.0, c = sc ? sc[lane] : 0.0;
    const double reference = kernels::float_op_at_run_time(instruction.op, a, b, c);
    out[lane] = reference;
    if (options_.measure_statements && ((real_lanes_ >> lane) & 1u) != 0)
      measure_statement(pc, instruction, lane, a, b, c, reference, result[lane].f);
    Amplifier& amplifier = amplifiers_[lane];
    if (amplifier.pc != kNoRegister || ((real_lanes_ >> lane) & 1u) == 0) continue;
    // An op that turns fp32's roundoff into a visible error: the output error
    // is large and far beyond what its inputs carried in.
    const double output_error = relative_error(result[lane].f, reference);
    if (!(output_error > 1e-3)) continue;
    double input_error = 0.0;
    if (sa) input_error = std::max(input_error, relative_error(source_values_[0][lane], a));
    if (sb) input_error = std::max(input_error, relative_error(source_values_[1][lane], b));
    if (sc) input_error = std::max(input_error, relative_error(source_values_[2][lane], c));
    if (output_error > 100.0 * std::max(input_error, kFloatEpsilon)) {
      amplifier.pc = pc;
      amplifier.condition = std::max(condition_number(instruction.op, a, b, c, reference),
                                     output_error / std::max(input_error, kFloatEpsilon));
      amplifier.digits = std::log10(output_error / std::max(input_error, kFloatEpsilon));
      // fp64 at full precision (17 digits), so the two values show where they part.
      char exact[40];
      std::snprintf(exact, sizeof exact, "%.17g", reference);
      amplifier.operands = operand_text(instruction, lane) + " = " + number(result[lane].f) + " (fp64: " + exact + ")";
    }
  }
}

namespace {

// Distance in fp32 ulps: how many floats lie between the two.
double ulps_apart(float x, float y) {
  const auto ordered = [](float v) {
    const int32_t bits = std::bit_cast<int32_t>(v);
    return bits < 0 ? static_cast<int64_t>(INT32_MIN) - bits : static_cast<int64_t>(bits);
  };
  return static_cast<double>(std::llabs(ordered(x) - ordered(y)));
}

std::string hex_of(float value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", std::bit_cast<uint32_t>(value));
  return text;
}

std::string full_precision(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

void DynamicChecker::measure_statement(uint32_t pc, const Instruction& instruction, int lane, double a, double b,
                                       double c, double reference, float computed) {
  if (statements_.empty()) statements_.resize(program_.code.size());
  Statement& statement = statements_[pc];
  const double condition = condition_number(instruction.op, a, b, c, reference);
  // A result that is exactly 0 in both (an underflow, a product with 0) carries no relative error to amplify.
  const bool both_zero = reference == 0.0 && computed == 0.0f;
  if (!both_zero && std::isfinite(condition) && condition > statement.condition) {
    statement.condition = condition;
    const LaneName name = lane_name(lane);
    statement.condition_example = name.text + ": " + operand_text(instruction, lane) + " = " + number(computed) +
                                  " (fp64: " + full_precision(reference) + ")";
    statement.condition_tag = name.tag;
  }
  const LaneMask bit = LaneMask{1} << lane;
  if ((departed_ & bit) != 0 || !std::isfinite(computed) || !std::isfinite(reference)) return;
  const float rounded = static_cast<float>(reference);
  const double ulps = ulps_apart(computed, rounded);
  if (ulps <= options_.ulps_threshold) return;
  departed_ |= bit;
  ++statement.departures;
  if (ulps > statement.worst_ulps) {
    statement.worst_ulps = ulps;
    const LaneName name = lane_name(lane);
    statement.departure_example = name.text + ": " + operand_text(instruction, lane) + " gives fp32 " +
                                  number(computed) + " (" + hex_of(computed) + "), fp64 " + full_precision(reference) +
                                  " (" + hex_of(rounded) + " in fp32), " + number(ulps) + " ulps apart";
    statement.departure_tag = name.tag;
  }
}

std::vector<DynamicFinding> DynamicChecker::findings() const {
  std::vector<DynamicFinding> list;
  for (const auto& [key, entry] : entries_) {
    if (entry.finding.count > 0 || entry.batch_lanes != 0) {
      DynamicFinding finding = entry.finding;
      finding.count += static_cast<uint64_t>(std::popcount(entry.batch_lanes));
      list.push_back(finding);
    }
  }
  // Each statement's op that amplifies most, and the lines fp32 first departs at.
  std::map<uint32_t, std::pair<DynamicFinding, DynamicFinding>> by_location;
  for (uint32_t pc = 0; pc < statements_.size(); ++pc) {
    const Statement& statement = statements_[pc];
    if (statement.condition <= 0.0 && statement.departures == 0) continue;
    auto [it, inserted] = by_location.try_emplace(program_.code[pc].location);
    auto& [amplification, departure] = it->second;
    if (statement.condition > amplification.condition) {
      amplification.kind = CheckKind::Amplification;
      amplification.stage = program_.stage;
      amplification.pc = pc;
      amplification.where = student_location(pc);
      amplification.condition = statement.condition;
      amplification.example = statement.condition_example;
      amplification.example_tag = statement.condition_tag;
      amplification.count = 1;
      const double digits = std::log10(std::max(1.0, statement.condition));
      amplification.message = "this line amplifies its inputs' relative error by " +
                              (digits >= 7.0 ? std::string("more than 10^7") : "~10^" + std::to_string(static_cast<int>(std::lround(digits)))) +
                              " (relative condition number " + number(statement.condition) + ", from the fp64 shadow)";
    }
    if (statement.departures > 0) {
      if (departure.count == 0) {
        departure.kind = CheckKind::UlpDeparture;
        departure.stage = program_.stage;
        departure.pc = pc;
        departure.where = student_location(pc);
      }
      departure.count += statement.departures;
      if (statement.worst_ulps > departure.departure) {
        departure.departure = statement.worst_ulps;
        departure.example = statement.departure_example;
        departure.example_tag = statement.departure_tag;
      }
      departure.message = "the first line at which fp32 departs from fp64 by more than " +
                          std::to_string(options_.ulps_threshold) + " ulps, in " + std::to_string(departure.count) +
                          (departure.count == 1 ? " invocation" : " invocations");
    }
  }
  for (const auto& [location, pair] : by_location) {
    if (pair.first.count > 0) list.push_back(pair.first);
    if (pair.second.count > 0) list.push_back(pair.second);
  }
  for (const NearSingularReport& report : near_singular_.reports()) {
    DynamicFinding finding;
    finding.kind = report.kind == NearSingularReport::Kind::NearSingular ? CheckKind::NearSingular
                                                                         : CheckKind::DivisorSignChange;
    finding.stage = program_.stage;
    finding.pc = report.pc;
    finding.where = student_location(report.pc);
    finding.count = report.count;
    finding.message = report.message;
    finding.example = report.example;
    finding.example_tag = report.example_tag;
    list.push_back(finding);
  }
  std::sort(list.begin(), list.end(), [](const DynamicFinding& x, const DynamicFinding& y) {
    if (x.where.line != y.where.line) return x.where.line < y.where.line;
    return x.kind < y.kind;
  });
  return list;
}

void DynamicChecker::merge(const DynamicChecker& other) {
  invocations_ += other.invocations_;
  if (statements_.empty()) statements_.resize(other.statements_.size());
  for (size_t pc = 0; pc < other.statements_.size() && pc < statements_.size(); ++pc) {
    Statement& mine = statements_[pc];
    const Statement& theirs = other.statements_[pc];
    if (theirs.condition > mine.condition) {
      mine.condition = theirs.condition;
      mine.condition_example = theirs.condition_example;
      mine.condition_tag = theirs.condition_tag;
    }
    mine.departures += theirs.departures;
    if (theirs.worst_ulps > mine.worst_ulps) {
      mine.worst_ulps = theirs.worst_ulps;
      mine.departure_example = theirs.departure_example;
      mine.departure_tag = theirs.departure_tag;
    }
  }
  near_singular_.merge(other.near_singular_);
  for (const auto& [key, entry] : other.entries_) {
    auto [it, inserted] = entries_.try_emplace(key, entry);
    if (!inserted) {
      it->second.finding.count += entry.finding.count;
      it->second.finding.departure = std::max(it->second.finding.departure, entry.finding.departure);
    }
  }
}

}  // namespace glint
