// Which registers of a batch's lanes hold a value the invocation itself
// computed. GLSL ES 1.00 §4.5.3 leaves a variable undefined until it is
// assigned, and the executor does not clear a local or an output between
// invocations, so until the shader writes one its register holds another
// invocation's leftover. A value computed from an undefined one is
// undefined too; this follows definedness through every op, as a memory
// checker follows uninitialized bytes, so that a tool can say "not
// assigned on its path" instead of showing that leftover.
#pragma once

#include <cstdint>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"

namespace glint {

// Per register, 1 for those that hold nothing of an invocation until it
// writes them: its locals and its outputs, and with `globals` also the
// file-scope variables (main's first statements write every one of them).
std::vector<uint8_t> registers_written_before_read(const Program& program, bool globals);

// The index register `reg` holds in lane `lane` of the executor's batch, as
// an indexed op reads it: a float index is truncated toward zero.
int32_t lane_index(const Program& program, const Executor& executor, uint32_t reg, int lane);

// Whether, on every path, each write of registers [first, first + count)
// stores a value computed only from assigned variables: a forward
// must-analysis over the structured code (an if joins both branches, a
// loop runs to a fixpoint from "never entered"). True means a run needs no
// DefinedValues to know that; false only that it cannot be ruled out.
bool always_defined_where_written(const Program& program, uint32_t first, uint32_t count);

class DefinedValues {
 public:
  explicit DefinedValues(const Program& program);

  // Before each run: the locals and outputs hold nothing of the coming
  // invocations; inputs, constants and globals (written as main starts) do.
  void begin_batch(const Executor& executor);
  // Before `program.code[pc]` runs on `active`: what it writes is defined
  // where everything it reads is. A select reads only the operand it picks.
  void before_instruction(uint32_t pc, LaneMask active);

  // The lanes in which register `reg` holds a defined value.
  LaneMask defined(uint32_t reg) const { return reg < defined_.size() ? defined_[reg] : ~LaneMask{0}; }

 private:
  // The lanes of `reg` an indexed op reads element by element.
  LaneMask element_defined(const Instruction& instruction, uint32_t base, LaneMask active) const;
  void set(uint32_t reg, LaneMask active, LaneMask defined);

  const Program& program_;
  const Executor* executor_ = nullptr;
  std::vector<uint8_t> starts_undefined_;  // per register: a local's or an output's
  std::vector<LaneMask> defined_;
};

}  // namespace glint
