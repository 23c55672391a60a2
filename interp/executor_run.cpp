// The executor's run loop: one dispatch per instruction for the whole batch,
// structured control flow with lane masks, and the step budget.
//
// Masks: `active_` are the lanes executing now. A lane taken out by an if's
// condition, break, continue or return is held by that construct's frame and
// also marked in `suspended_`; the construct's end gives it back. Lanes that
// discarded or returned from main stay in `suspended_` for good. So whenever
// a construct ends, "entry & ~suspended_" are exactly the lanes that go on.
// When no lane is active the run jumps straight to the next point where some
// could rejoin (an else, an endif, a continue point, a loop's end, a call's end).
#include <cstdlib>
#include <string>
#include <type_traits>
#include <utility>

#include "interp/copy_elision.h"
#include "interp/dot_fusion.h"
#include "interp/executor.h"
#include "interp/float_environment.h"
#include "interp/lane_kernels.h"
#include "interp/op_writes.h"
#include "interp/texture.h"

// A control op missing from the switch below is a build error, not a silent no-op.
#pragma GCC diagnostic error "-Wswitch"

namespace glint {

ExecutionError Executor::run(LaneMask lanes_present, const ExecutionOptions& options,
                             ExecutionObserver* observer) {
  return start_run(lanes_present, options, observer, false);
}

// A MediumpAsFp16 run rounds a mediump copy's result, so its copies stay.
ExecutionError Executor::run_for_outputs(LaneMask lanes_present, const ExecutionOptions& options,
                                         ExecutionObserver* observer) {
  if (observer != nullptr || options.float_model == FloatModel::MediumpAsFp16) {
    return start_run(lanes_present, options, observer, false);
  }
  if (!elided_built_) {
    ElidedCode elided = elide_copies(program_);
    fuse_dot_products(program_, elided);
    fuse_products_into_sums(program_, elided);
    retarget_copied_results(program_, elided);
    elided_instructions_ = std::move(elided.code);
    elided_.instructions = elided_instructions_.data();
    elided_.size = static_cast<uint32_t>(elided_instructions_.size());
    elided_.steps = std::move(elided.steps);
    elided_.original_pc = std::move(elided.original_pc);
    check_code(elided_.instructions, elided_.size, elided_.links);
    elided_built_ = true;
  }
  if (options.float_model == FloatModel::Fp32 && !compile_asked_) find_compiled_code(lanes_present, options);
  running_compiled_ = options.float_model == FloatModel::Fp32 ? compiled_.get() : nullptr;
  const ExecutionError error = start_run(lanes_present, options, nullptr, true);
  running_compiled_ = nullptr;
  return error;
}

// Another executor of the same code may have compiled it already; this one
// compiles it itself once it has run it long enough (or at once, by policy).
void Executor::find_compiled_code(LaneMask lanes_present, const ExecutionOptions& options) {
  const native::CompilePolicy policy = native::compile_policy(options.machine_code);
  if (policy == native::CompilePolicy::Off) {
    compile_asked_ = true;
    return;
  }
  const uint64_t lanes = static_cast<uint64_t>(__builtin_popcountll(lanes_present));
  lanes_before_compiling_ = lanes >= lanes_before_compiling_ ? 0 : lanes_before_compiling_ - lanes;
  const bool compile = policy == native::CompilePolicy::Now || lanes_before_compiling_ == 0;
  if (looked_for_compiled_ && !compile) return;
  looked_for_compiled_ = true;
  compiled_ = native::compiled_code_for(program_, elided_.instructions, elided_.size, elided_.steps.data(), compile);
  compile_asked_ = compile || compiled_ != nullptr;
}

ExecutionError Executor::start_run(LaneMask lanes_present, const ExecutionOptions& options,
                                   ExecutionObserver* observer, bool elided) {
  running_elided_ = elided;
  discarded_ = 0;
  steps_ = 0;
  frame_count_ = 0;
  suspended_ = 0;
  present_ = lanes_present;
  active_ = lanes_present;
  all_active_ = true;
  if (lanes_present == 0) return {};
  const bool observed = observer != nullptr && observer->watches_instructions();
  // The float models compute with denormals flushed, as llvmpipe does; the
  // Fp64 reference keeps IEEE's (interp/float_environment.h).
  const FloatModes modes(options.float_model != FloatModel::Fp64);
  switch (options.float_model) {
    case FloatModel::Fp32: break;
    case FloatModel::MediumpAsFp16:
      round_half_inputs();
      return observed ? run_code_on_this_cpu<true, FloatModel::MediumpAsFp16>(options, observer)
                      : run_code_on_this_cpu<false, FloatModel::MediumpAsFp16>(options, nullptr);
    case FloatModel::Fp64: {
      widen_registers();
      ExecutionError error = observed ? run_code_on_this_cpu<true, FloatModel::Fp64>(options, observer)
                                      : run_code_on_this_cpu<false, FloatModel::Fp64>(options, nullptr);
      narrow_registers();
      return error;
    }
  }
  return observed ? run_code_on_this_cpu<true, FloatModel::Fp32>(options, observer)
                  : run_code_on_this_cpu<false, FloatModel::Fp32>(options, nullptr);
}

// Whether to run the AVX2 copy of the loop: when the CPU has AVX2, FMA and
// BMI2, unless GLINT_KERNELS=baseline forces the baseline (SSE2) one, as a
// CPU without them runs it. Both give the same bits: -ffp-contract=off
// keeps every multiply and add apart, and the lane loops only map.
static bool runs_avx2_kernels() {
  static const bool avx2 = [] {
    const char* forced = std::getenv("GLINT_KERNELS");
    if (forced != nullptr && std::string(forced) == "baseline") return false;
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
  }();
  return avx2;
}

const char* Executor::kernel_set() { return runs_avx2_kernels() ? "avx2" : "baseline"; }

template <bool kObserve, FloatModel kModel>
ExecutionError Executor::run_code_on_this_cpu(const ExecutionOptions& options, ExecutionObserver* observer) {
  return runs_avx2_kernels() ? run_code_avx2<kObserve, kModel>(options, observer)
                             : run_code<kObserve, kModel>(options, observer);
}

namespace {

// Bit `lane % 32` of a 32-bit half mask. Testing against a table instead of
// shifting by the lane number lets both mask loops below vectorize on SSE2,
// which has no per-lane variable shift.
constexpr auto kHalfLaneBits = [] {
  struct Table {
    uint32_t bits[32];
  } table{};
  for (int lane = 0; lane < 32; ++lane) table.bits[lane] = 1u << lane;
  return table;
}();

// Data ops whose result a MediumpAsFp16 run rounds when the register is a
// float; an indexed store only moves a value some earlier op already rounded.
constexpr auto kRoundsToHalf = [] {
  struct Table {
    bool value[static_cast<size_t>(Op::Count)];
    constexpr bool operator[](size_t op) const { return value[op]; }
  } table{};
  for (size_t op = 0; op < static_cast<size_t>(Op::Count); ++op) {
    const OpWrites writes = op_writes(static_cast<Op>(op));
    table.value[op] = writes == OpWrites::One || writes == OpWrites::Four || writes == OpWrites::Vector;
  }
  return table;
}();

}  // namespace

// Texture filtering stays in float: an Fp64 run narrows the sampler,
// coordinates, lod and destination (whose inactive lanes must survive),
// samples in the 32-bit file and widens the four results back.
template <bool kWide>
void Executor::texture(const Instruction& instruction, const ExecutionOptions& options) {
  if constexpr (kWide) {
    const uint32_t coordinates = instruction.op == Op::TextureCube ? 3 : 2;
    narrow_register(instruction.a);
    for (uint32_t component = 0; component < coordinates; ++component) narrow_register(instruction.b + component);
    narrow_register(instruction.c);
    for (uint32_t component = 0; component < 4; ++component) narrow_register(instruction.dst + component);
  }
  execute_texture_instruction(registers_.data(), active_bits_, all_active_, instruction, options.textures,
                              program_.stage);
  if constexpr (kWide) {
    for (uint32_t component = 0; component < 4; ++component) widen_register(instruction.dst + component);
  }
}

void Executor::set_active(LaneMask active) {
  active_ = active;
  all_active_ = active == present_;
  if (!all_active_) {
    const uint32_t low = static_cast<uint32_t>(active), high = static_cast<uint32_t>(active >> 32);
    for (int lane = 0; lane < 32; ++lane) {
      active_bits_[lane] = (low & kHalfLaneBits.bits[lane]) != 0 ? ~0u : 0u;
      active_bits_[lane + 32] = (high & kHalfLaneBits.bits[lane]) != 0 ? ~0u : 0u;
    }
  }
}

template <class Storage>
__attribute__((always_inline)) inline LaneMask Executor::lanes_where_true(const Storage* values) {
  uint32_t low = 0, high = 0;
  for (int lane = 0; lane < 32; ++lane) {
    low |= values[lane].i != 0 ? kHalfLaneBits.bits[lane] : 0u;
    high |= values[lane + 32].i != 0 ? kHalfLaneBits.bits[lane] : 0u;
  }
  return (static_cast<LaneMask>(high) << 32) | low;
}

// The innermost open frame of `kind`; with stop_at_call, none beyond the
// current inlined function (a break never leaves its function).
Executor::Frame* Executor::innermost(Frame::Kind kind, bool stop_at_call) {
  for (size_t i = frame_count_; i > 0; --i) {
    Frame& frame = frames_[i - 1];
    if (frame.kind == kind) return &frame;
    if (stop_at_call && frame.kind == Frame::Kind::Call) return nullptr;
  }
  return nullptr;
}

// Where to go on from `pc` when no lane is active: the next point of the
// innermost construct at which held lanes may come back.
uint32_t Executor::rejoin_pc(uint32_t pc) const {
  const Code& code = running_code();
  if (frame_count_ == 0) return code.size;
  const Frame& frame = frames_[frame_count_ - 1];
  const std::vector<ControlLink>& links = code.links;
  const ControlLink& link = links[frame.begin_pc];
  switch (frame.kind) {
    case Frame::Kind::If:
      // Before the else, its link is the Else (whose lanes may run) or the EndIf.
      return frame.in_else ? links[link.jump].jump : link.jump;
    case Frame::Kind::Loop:
      if (frame.continued != 0 && link.continue_point != kNoPc && link.continue_point > pc) {
        return link.continue_point;
      }
      return link.jump;
    case Frame::Kind::Call: return link.jump;
  }
  return code.size;
}

ExecutionError Executor::budget_error(uint32_t pc, uint64_t budget) const {
  ExecutionError error;
  uint32_t loop_pc = kNoPc;
  for (size_t i = frame_count_; i > 0; --i) {
    if (frames_[i - 1].kind == Frame::Kind::Loop) {
      loop_pc = running_code().original_pc[frames_[i - 1].begin_pc];
      break;
    }
  }
  error.where = location_of(loop_pc != kNoPc ? loop_pc : pc);
  error.stage = program_.stage;
  if (error.where.file < program_.files.size()) error.file = program_.files[error.where.file];
  std::string line = error.where.line != 0 ? "line " + std::to_string(error.where.line) : "an unknown line";
  error.message = "step budget of " + std::to_string(budget) + " instructions exceeded; ";
  error.message += loop_pc != kNoPc ? "the loop at " + line + " may never end" : "stopped at " + line;
  return error;
}

// Flattening puts every kernel the loop calls into the AVX2 copy, compiled
// for it; what stays a call (the observer, libm) is the baseline code, so no
// AVX2 instruction ever reaches a CPU that lacks it.
template <bool kObserve, FloatModel kModel>
__attribute__((target("avx2,fma,bmi,bmi2"), flatten)) ExecutionError
Executor::run_code_avx2(const ExecutionOptions& options, ExecutionObserver* observer) {
  return run_code<kObserve, kModel>(options, observer);
}

template <bool kObserve, FloatModel kModel>
__attribute__((always_inline)) inline ExecutionError Executor::run_code(const ExecutionOptions& options,
                                                                        ExecutionObserver* observer) {
  constexpr bool kWide = kModel == FloatModel::Fp64;
  using Storage = std::conditional_t<kWide, WideScalar, Scalar>;
  const Code& running = running_code();
  const Instruction* const code = running.instructions;
  const uint32_t end = running.size;
  const uint32_t* const step_counts = running.steps.data();
  const std::vector<ControlLink>& links = running.links;
  const uint64_t budget = options.step_budget;
  uint64_t steps = 0;
  Storage* registers;
  if constexpr (kWide) registers = wide_registers_.data();
  else registers = registers_.data();
  lanes::LaneContext<Storage> context{registers, active_bits_, true, options.derivatives};
  auto where_true = [&](uint32_t reg) { return lanes_where_true(context.lanes(reg)); };

  // Compiled regions run only in a float run for outputs, which no one observes.
  constexpr bool kMayRunCompiled = !kObserve && kModel == FloatModel::Fp32;
  const native::CompiledCode* const compiled = kMayRunCompiled ? running_compiled_ : nullptr;

  uint32_t pc = 0;
  while (pc < end) {
    if constexpr (kMayRunCompiled) {
      // A region the budget may not cover runs op by op, to stop where run() would.
      const native::CompiledRegion* region = compiled != nullptr ? compiled->region_at(pc) : nullptr;
      if (region != nullptr && steps + region->steps <= budget) {
        steps += region->function(&registers[0].u, active_, all_active_ ? 1 : 0);
        pc = region->end_pc;
        continue;
      }
    }
    // An elided instruction counts the dropped ones before it, and the
    // budget runs out on the same original instruction as in the whole code.
    const uint64_t before = steps;
    steps += step_counts[pc];
    if (steps > budget) {
      steps_ = budget;
      return budget_error(running.original_pc[pc] - (step_counts[pc] - 1) + static_cast<uint32_t>(budget - before),
                          budget);
    }
    const Instruction& instruction = code[pc];
    const LaneMask ran_with = active_;
    uint32_t next = pc + 1;
    if constexpr (kObserve) observer->before_instruction(pc, ran_with);

    switch (instruction.op) {
      case Op::Nop:
      case Op::Statement: break;

      case Op::IfBegin: {
        Frame& frame = frames_[frame_count_++];
        frame = Frame{Frame::Kind::If, false, pc, active_, active_ & where_true(instruction.a), 0};
        set_active(frame.held);
        if (active_ == 0) next = links[pc].jump;
        break;
      }
      case Op::Else: {
        Frame& frame = frames_[frame_count_ - 1];
        frame.in_else = true;
        set_active(frame.entry & ~frame.held & ~suspended_);
        if (active_ == 0) next = links[pc].jump;
        break;
      }
      case Op::EndIf: {
        const LaneMask going_on = frames_[frame_count_ - 1].entry & ~suspended_;
        --frame_count_;
        set_active(going_on);
        if (active_ == 0) next = rejoin_pc(pc);
        break;
      }

      case Op::LoopBegin:
        frames_[frame_count_++] = Frame{Frame::Kind::Loop, false, pc, active_, 0, 0};
        break;
      case Op::BreakIfFalse: {
        const LaneMask staying = active_ & where_true(instruction.a);
        const LaneMask leaving = active_ & ~staying;
        if (leaving != 0) {
          innermost(Frame::Kind::Loop, true)->held |= leaving;
          suspended_ |= leaving;
          set_active(staying);
          if (active_ == 0) next = rejoin_pc(pc);
        }
        break;
      }
      case Op::Break:
      case Op::Continue: {
        Frame* loop = innermost(Frame::Kind::Loop, true);
        (instruction.op == Op::Break ? loop->held : loop->continued) |= active_;
        suspended_ |= active_;
        set_active(0);
        next = rejoin_pc(pc);
        break;
      }
      case Op::LoopContinue: {
        Frame& frame = frames_[frame_count_ - 1];
        const LaneMask rejoining = frame.continued;
        frame.continued = 0;
        suspended_ &= ~rejoining;
        if (rejoining != 0) set_active(active_ | rejoining);
        break;
      }
      case Op::LoopEnd: {
        Frame& frame = frames_[frame_count_ - 1];
        // Continued lanes rejoin here too when the loop has no continue point.
        const LaneMask again = active_ | frame.continued;
        suspended_ &= ~frame.continued;
        frame.continued = 0;
        if (again != 0) {
          if (again != active_) set_active(again);
          next = frame.begin_pc + 1;
        } else {
          suspended_ &= ~frame.held;
          const LaneMask going_on = frame.entry & ~suspended_;
          --frame_count_;
          set_active(going_on);
          if (active_ == 0) next = rejoin_pc(pc);
        }
        break;
      }

      case Op::CallBegin:
        frames_[frame_count_++] = Frame{Frame::Kind::Call, false, pc, active_, 0, 0};
        break;
      case Op::Return: {
        // A return in main (no call open) ends its lanes for the rest of the run.
        if (Frame* call = innermost(Frame::Kind::Call, false)) call->held |= active_;
        suspended_ |= active_;
        set_active(0);
        next = rejoin_pc(pc);
        break;
      }
      case Op::CallEnd: {
        const LaneMask returned = frames_[frame_count_ - 1].held;
        --frame_count_;
        suspended_ &= ~returned;
        set_active(active_ | returned);
        if (active_ == 0) next = rejoin_pc(pc);
        break;
      }
      case Op::Discard:
        discarded_ |= active_;
        suspended_ |= active_;
        set_active(0);
        next = rejoin_pc(pc);
        break;

#define GLINT_DATA_CASE(name)                                  \
  case Op::name:                                               \
    context.all_active = all_active_;                          \
    lanes::execute_data<Op::name>(context, instruction);       \
    break;
#define GLINT_CASE_OF_GROUP_Control(name)
#define GLINT_CASE_OF_GROUP_Move(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Float(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Int(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Bool(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Convert(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Index(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Texture(name) \
  case Op::name:                          \
    texture<kWide>(instruction, options); \
    break;
#define GLINT_CASE_OF_GROUP_Derivative(name) GLINT_DATA_CASE(name)
#define GLINT_CASE_OF_GROUP_Fused(name) GLINT_DATA_CASE(name)
#define GLINT_OP(name, mnemonic, sources, group, writes) GLINT_CASE_OF_GROUP_##group(name)
#include "interp/ops.def"
#undef GLINT_OP
#undef GLINT_DATA_CASE

      case Op::Count: break;  // check_code() rejects it
    }

    if constexpr (kModel == FloatModel::MediumpAsFp16) {
      if (kRoundsToHalf[static_cast<size_t>(instruction.op)] &&
          (instruction.precision == Precision::Medium || instruction.precision == Precision::Low)) {
        lanes::LaneContext<Scalar> narrow{registers_.data(), active_bits_, all_active_, options.derivatives};
        registers_written(instruction).for_each([&](uint32_t reg) {
          if (program_.register_kinds[reg] == ScalarKind::Float) lanes::round_register_to_half(narrow, reg);
        });
      }
    }
    if constexpr (kObserve) {
      // Observers read lanes(), so a wide result is narrowed as soon as it is written.
      if constexpr (kWide) {
        registers_written(instruction).for_each([&](uint32_t reg) { narrow_register(reg); });
      }
      observer->after_instruction(pc, ran_with);
    }
    pc = next;
  }
  steps_ = steps;
  return {};
}

}  // namespace glint
