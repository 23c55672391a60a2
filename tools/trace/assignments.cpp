#include "tools/trace/assignments.h"

namespace glint {

Assignments::Assignments(const Program& program)
    : tracked_(program.register_count(), 0), writes_(program.register_count(), 0) {
  const auto track = [&](uint32_t first, uint32_t count) {
    if (first == kNoRegister) return;
    for (uint32_t k = 0; k < count && first + k < tracked_.size(); ++k) tracked_[first + k] = 1;
  };
  for (const LocalVariable& local : program.locals) {
    track(local.variable.first_register, local.variable.type.register_count());
  }
  for (const Variable& global : program.globals) track(global.first_register, global.type.register_count());
  const BuiltinRegisters& builtins = program.builtins;
  if (program.stage == Stage::Vertex) {
    // A vertex shader's varyings are its outputs, written like locals.
    for (const Variable& varying : program.varyings) track(varying.first_register, varying.type.register_count());
    track(builtins.position, 4);
    track(builtins.point_size, 1);
  } else {
    track(builtins.frag_color, 4);
    track(builtins.frag_data, 4 * builtins.frag_data_count);
  }
}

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
