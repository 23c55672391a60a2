// Which of its own variables an invocation has assigned by some point of its
// trace. The executor does not clear a local, a global or an output between
// invocations (GLSL ES 1.00 §4.5.3 leaves an unassigned value undefined), so
// until the shader writes one its register holds a leftover of another
// pixel; a tool shows it as not yet assigned instead of that leftover.
#pragma once

#include <cstdint>
#include <vector>

#include "interp/program.h"
#include "interp/trace.h"

namespace glint {

class Assignments {
 public:
  // Nothing assigned yet: the state before the trace's first step.
  explicit Assignments(const Program& program);
  void apply(const TraceStep& step);
  void undo(const TraceStep& step);
  // Inputs, constants and temporaries count as assigned; a variable's
  // register only once a step has written it.
  bool assigned(uint32_t reg) const { return reg >= tracked_.size() || !tracked_[reg] || writes_[reg] > 0; }
  // Whether every register of a value of `count` registers is assigned.
  bool assigned(uint32_t first_register, uint32_t count) const;
  // Sets value.assigned for a value read from `first_register` on.
  void mark(NamedValue& value, uint32_t first_register) const;

 private:
  std::vector<uint8_t> tracked_;
  std::vector<uint32_t> writes_;
};

}  // namespace glint
