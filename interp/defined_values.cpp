#include "interp/defined_values.h"

#include <bit>

#include "interp/op_writes.h"

namespace glint {

std::vector<uint8_t> registers_written_before_read(const Program& program, bool globals) {
  std::vector<uint8_t> marked(program.register_count(), 0);
  const auto mark = [&](uint32_t first, uint32_t count) {
    if (first == kNoRegister) return;
    for (uint32_t k = 0; k < count && first + k < marked.size(); ++k) marked[first + k] = 1;
  };
  for (const LocalVariable& local : program.locals)
    mark(local.variable.first_register, local.variable.type.register_count());
  if (globals)
    for (const Variable& global : program.globals) mark(global.first_register, global.type.register_count());
  const BuiltinRegisters& builtins = program.builtins;
  if (program.stage == Stage::Vertex) {
    // A vertex shader's varyings are its outputs, written like locals.
    for (const Variable& varying : program.varyings) mark(varying.first_register, varying.type.register_count());
    mark(builtins.position, 4);
    mark(builtins.point_size, 1);
  } else {
    mark(builtins.frag_color, 4);
    mark(builtins.frag_data, 4 * builtins.frag_data_count);
  }
  return marked;
}

namespace {

// The must-analysis of always_defined_where_written over one Program.
class DefinitelyDefined {
 public:
  DefinitelyDefined(const Program& program, uint32_t first, uint32_t count)
      : program_(program), first_(first), count_(count), match_(program.code.size(), kNoRegister) {
    // Each IfBegin's Else (or EndIf), each Else's EndIf, each LoopBegin's LoopEnd.
    std::vector<uint32_t> open;
    for (uint32_t pc = 0; pc < program.code.size(); ++pc) {
      const Op op = program.code[pc].op;
      if (op == Op::IfBegin || op == Op::LoopBegin) open.push_back(pc);
      if ((op == Op::Else || op == Op::EndIf || op == Op::LoopEnd) && !open.empty()) {
        match_[open.back()] = pc;
        open.pop_back();
        if (op == Op::Else) open.push_back(pc);
      }
    }
  }

  bool run() {
    std::vector<uint8_t> state = registers_written_before_read(program_, false);
    for (uint8_t& bit : state) bit = bit ? 0 : 1;
    walk(0, static_cast<uint32_t>(program_.code.size()), state);
    return verdict_;
  }

 private:
  using State = std::vector<uint8_t>;  // per register: 1 when assigned on every path
  static void meet(State& into, const State& other) {
    for (size_t reg = 0; reg < into.size(); ++reg) into[reg] = into[reg] && other[reg];
  }
  bool defined(const State& state, uint32_t reg) const { return reg >= state.size() || state[reg]; }

  // Runs [begin, end) from `state`, leaving in it the state at `end`.
  void walk(uint32_t begin, uint32_t end, State& state) {
    for (uint32_t pc = begin; pc < end && pc < program_.code.size(); ++pc) {
      const Instruction& instruction = program_.code[pc];
      const uint32_t match = match_[pc];
      if (instruction.op == Op::IfBegin && match != kNoRegister) {
        State taken = state;
        walk(pc + 1, match, taken);
        if (program_.code[match].op == Op::Else && match_[match] != kNoRegister) {
          walk(match + 1, match_[match], state);
          pc = match_[match];
        } else {
          pc = match;
        }
        meet(state, taken);
        continue;
      }
      if (instruction.op == Op::LoopBegin && match != kNoRegister) {
        // The body may run any number of times, none included.
        for (int pass = 0; pass < 64; ++pass) {
          State body = state;
          walk(pc + 1, match, body);
          State joined = state;
          meet(joined, body);
          if (joined == state) break;
          state = std::move(joined);
        }
        pc = match;
        continue;
      }
      step(instruction, state);
    }
  }

  void step(const Instruction& instruction, State& state) {
    const OpWrites writes = op_writes(instruction.op);
    if (writes == OpWrites::None) return;
    bool sources = true;
    const uint32_t operands[4] = {instruction.a, instruction.b, instruction.c, instruction.d};
    const int count = op_source_count(instruction.op);
    for (int s = 0; s < count; ++s) sources = sources && defined(state, operands[s]);
    if (instruction.op == Op::LoadIndexed)
      for (uint32_t e = 0; e < instruction.c; ++e)
        sources = sources && defined(state, instruction.a + e * static_cast<uint32_t>(instruction.imm));
    const WrittenRegisters written = registers_written(instruction);
    written.for_each([&](uint32_t reg) {
      if (reg >= first_ && reg < first_ + count_ && !sources) verdict_ = false;
      if (reg >= state.size()) return;
      // Of an indexed store's elements, which one a lane writes is not known here.
      if (written.one_per_lane)
        state[reg] = state[reg] && sources;
      else
        state[reg] = sources;
    });
  }

  const Program& program_;
  uint32_t first_, count_;
  std::vector<uint32_t> match_;
  bool verdict_ = true;
};

}  // namespace

bool always_defined_where_written(const Program& program, uint32_t first, uint32_t count) {
  return DefinitelyDefined(program, first, count).run();
}

DefinedValues::DefinedValues(const Program& program)
    : program_(program),
      starts_undefined_(registers_written_before_read(program, false)),
      defined_(program.register_count(), 0) {}

void DefinedValues::begin_batch(const Executor& executor) {
  executor_ = &executor;
  for (size_t reg = 0; reg < defined_.size(); ++reg) defined_[reg] = starts_undefined_[reg] ? 0 : ~LaneMask{0};
}

int32_t lane_index(const Program& program, const Executor& executor, uint32_t reg, int lane) {
  const Scalar value = executor.lanes(reg)[lane];
  return program.register_kinds[reg] == ScalarKind::Float ? static_cast<int32_t>(value.f) : value.i;
}

LaneMask DefinedValues::element_defined(const Instruction& instruction, uint32_t base, LaneMask active) const {
  LaneMask result = 0;
  for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    const int32_t value = lane_index(program_, *executor_, instruction.b, lane);
    const uint32_t element = base + clamped_element(value, instruction.c) * static_cast<uint32_t>(instruction.imm);
    result |= defined(element) & (LaneMask{1} << lane);
  }
  return result;
}

void DefinedValues::set(uint32_t reg, LaneMask active, LaneMask defined) {
  if (reg < defined_.size()) defined_[reg] = (defined_[reg] & ~active) | (defined & active);
}

void DefinedValues::before_instruction(uint32_t pc, LaneMask active) {
  const Instruction& instruction = program_.code[pc];
  const OpWrites writes = op_writes(instruction.op);
  if (writes == OpWrites::None || active == 0) return;
  LaneMask sources = ~LaneMask{0};
  if (instruction.op == Op::Select) {
    const Scalar* condition = executor_->lanes(instruction.a);
    LaneMask picks_b = 0;
    for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
      const int lane = std::countr_zero(lanes);
      if (condition[lane].i != 0) picks_b |= LaneMask{1} << lane;
    }
    sources = defined(instruction.a) & ((defined(instruction.b) & picks_b) | (defined(instruction.c) & ~picks_b));
  } else if (instruction.op == Op::LoadIndexed) {
    sources = defined(instruction.b) & element_defined(instruction, instruction.a, active);
  } else {
    const uint32_t operands[4] = {instruction.a, instruction.b, instruction.c, instruction.d};
    const int count = op_source_count(instruction.op);
    for (int s = 0; s < count; ++s) sources &= defined(operands[s]);
  }
  if (writes != OpWrites::Indexed) {
    registers_written(instruction).for_each([&](uint32_t reg) { set(reg, active, sources); });
    return;
  }
  // An indexed store writes, in each lane, the element its index names.
  for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    const int32_t value = lane_index(program_, *executor_, instruction.b, lane);
    const LaneMask bit = LaneMask{1} << lane;
    set(registers_written(instruction, value).first, bit, sources);
  }
}

}  // namespace glint
