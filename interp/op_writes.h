// Which registers an instruction writes, stated once: ops.def's `writes`
// column says what dst names, and registers_written() turns that into the
// registers, for the executor (its Fp64 narrowing and fp16 rounding), its
// validation, the trace, the dynamic checks and the flow analysis.
#pragma once

#include <cstdint>

#include "interp/program.h"

namespace glint {

// The element an indexed op reaches for `index` in an array of `count`
// elements: clamped to [0, count - 1]. GLSL ES 1.00 §4.1.9 leaves
// out-of-range indexing undefined; clamping never leaves the array.
constexpr uint32_t clamped_element(int32_t index, uint32_t count) {
  const int64_t last = static_cast<int64_t>(count) - 1;
  return index <= 0 || last <= 0 ? 0u : static_cast<uint32_t>(index > last ? last : index);
}

// Registers first, first + stride, ..., first + (count - 1) * stride.
struct WrittenRegisters {
  uint32_t first = kNoRegister;
  uint32_t count = 0;
  uint32_t stride = 1;
  // Each lane writes one of them (which one its index says), not all.
  bool one_per_lane = false;

  constexpr uint32_t at(uint32_t k) const { return first + k * stride; }
  // The highest one, computed wide so that a malformed stride cannot wrap.
  constexpr uint64_t last() const {
    return count == 0 ? first : static_cast<uint64_t>(first) + static_cast<uint64_t>(count - 1) * stride;
  }
  template <class Visit>
  void for_each(Visit visit) const {
    for (uint32_t k = 0; k < count; ++k) visit(at(k));
  }
};

// Every register the instruction may write; for an indexed store that is
// every element of its array (dst + e * imm for e < c), of which each lane
// writes one.
constexpr WrittenRegisters registers_written(const Instruction& instruction) {
  switch (op_writes(instruction.op)) {
    case OpWrites::None: return {};
    case OpWrites::One: return {instruction.dst, 1, 1, false};
    case OpWrites::Four: return {instruction.dst, 4, 1, false};
    case OpWrites::Vector: return {instruction.dst, static_cast<uint32_t>(instruction.imm), 1, false};
    case OpWrites::Indexed:
      return {instruction.dst, instruction.c, static_cast<uint32_t>(instruction.imm), instruction.c > 1};
  }
  return {};
}

// Whether the instruction may write `reg` in some lane.
constexpr bool may_write(const Instruction& instruction, uint32_t reg) {
  const WrittenRegisters written = registers_written(instruction);
  for (uint32_t k = 0; k < written.count; ++k) {
    if (written.at(k) == reg) return true;
  }
  return false;
}

// Whether the instruction names `reg` as a source. Registers it reaches
// beyond one (an array's elements, a lookup's coordinates, a fused op's
// vectors) are not counted; RegisterUse::ranged (interp/copy_elision.h)
// marks those.
constexpr bool names_as_source(const Instruction& instruction, uint32_t reg) {
  const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
  for (int k = 0; k < op_source_count(instruction.op) && k < 4; ++k) {
    if (sources[k] == reg) return true;
  }
  return false;
}

// The registers the instruction writes in a lane whose index operand (b of
// an indexed store) holds `index`; `index` is ignored by every other op.
constexpr WrittenRegisters registers_written(const Instruction& instruction, int32_t index) {
  if (op_writes(instruction.op) != OpWrites::Indexed) return registers_written(instruction);
  const uint32_t element = clamped_element(index, instruction.c);
  return {instruction.dst + element * static_cast<uint32_t>(instruction.imm), 1, 1, false};
}

}  // namespace glint
