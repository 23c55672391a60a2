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

DefinedValues::DefinedValues(const Program& program)
    : program_(program),
      starts_undefined_(registers_written_before_read(program, false)),
      defined_(program.register_count(), 0) {}

void DefinedValues::begin_batch(const Executor& executor) {
  executor_ = &executor;
  for (size_t reg = 0; reg < defined_.size(); ++reg) defined_[reg] = starts_undefined_[reg] ? 0 : ~LaneMask{0};
}

LaneMask DefinedValues::element_defined(const Instruction& instruction, uint32_t base, LaneMask active) const {
  LaneMask result = 0;
  const bool float_index = program_.register_kinds[instruction.b] == ScalarKind::Float;
  const Scalar* index = executor_->lanes(instruction.b);
  for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    const int32_t value = float_index ? static_cast<int32_t>(index[lane].f) : index[lane].i;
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
  const bool float_index = program_.register_kinds[instruction.b] == ScalarKind::Float;
  const Scalar* index = executor_->lanes(instruction.b);
  for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
    const int lane = std::countr_zero(lanes);
    const int32_t value = float_index ? static_cast<int32_t>(index[lane].f) : index[lane].i;
    const LaneMask bit = LaneMask{1} << lane;
    set(registers_written(instruction, value).first, bit, sources);
  }
}

}  // namespace glint
