#include "tools/trace/assignments.h"

#include "interp/defined_values.h"

namespace glint {

Assignments::Assignments(const Program& program)
    : tracked_(registers_written_before_read(program, true)), writes_(program.register_count(), 0) {}

void Assignments::apply(const TraceStep& step) {
  for (const TraceWrite& write : step.writes) {
    if (write.reg < writes_.size()) ++writes_[write.reg];
  }
}

void Assignments::undo(const TraceStep& step) {
  for (const TraceWrite& write : step.writes) {
    if (write.reg < writes_.size() && writes_[write.reg] > 0) --writes_[write.reg];
  }
}

bool Assignments::assigned(uint32_t first_register, uint32_t count) const {
  for (uint32_t k = 0; k < count; ++k) {
    if (!assigned(first_register + k)) return false;
  }
  return true;
}

void Assignments::mark(NamedValue& value, uint32_t first_register) const {
  value.assigned.clear();
  bool all = true;
  for (size_t k = 0; k < value.values.size(); ++k) all = all && assigned(first_register + static_cast<uint32_t>(k));
  if (all) return;
  for (size_t k = 0; k < value.values.size(); ++k) {
    value.assigned.push_back(assigned(first_register + static_cast<uint32_t>(k)) ? 1 : 0);
  }
}

}  // namespace glint
