// The trace recorder and the naming of registers for people.
#include "interp/trace.h"

#include <algorithm>

#include "interp/op_writes.h"

namespace glint {

void apply_step(const TraceStep& step, std::vector<Scalar>& registers) {
  for (const TraceWrite& write : step.writes) {
    if (write.reg < registers.size()) registers[write.reg] = write.after;
  }
}

void undo_step(const TraceStep& step, std::vector<Scalar>& registers) {
  for (size_t i = step.writes.size(); i > 0; --i) {
    const TraceWrite& write = step.writes[i - 1];
    if (write.reg < registers.size()) registers[write.reg] = write.before;
  }
}

TraceRecorder::TraceRecorder(const Executor& executor, int lane)
    : executor_(executor), program_(executor.program()) {
  trace_.lane = lane;
  const uint32_t registers = program_.register_count();
  trace_.initial.resize(registers);
  for (uint32_t reg = 0; reg < registers; ++reg) trace_.initial[reg] = executor.lanes(reg)[lane];
  shadow_ = trace_.initial;
}

void TraceRecorder::start_step(uint32_t pc, LaneMask active) {
  TraceStep step;
  step.first_pc = pc;
  const Instruction& instruction = program_.code[pc];
  if (instruction.op == Op::Statement) step.statement = static_cast<uint32_t>(instruction.imm);
  if (instruction.location < program_.locations.size()) step.where = program_.locations[instruction.location];
  step.active = active;
  for (const OpenLoop& loop : loops_) step.loop_iterations.push_back(loop.iteration);
  trace_.steps.push_back(std::move(step));
}

TraceStep& TraceRecorder::current_step(uint32_t pc, LaneMask active) {
  if (trace_.steps.empty()) start_step(pc, active);
  return trace_.steps.back();
}

void TraceRecorder::record_write(uint32_t pc, uint32_t reg) {
  if (reg >= shadow_.size()) return;
  TraceWrite write;
  write.pc = pc;
  write.reg = reg;
  write.before = shadow_[reg];
  write.after = executor_.lanes(reg)[trace_.lane];
  shadow_[reg] = write.after;
  trace_.steps.back().writes.push_back(write);
}

void TraceRecorder::after_instruction(uint32_t pc, LaneMask active) {
  if (((active >> trace_.lane) & 1u) == 0) return;  // this lane sat it out
  const Instruction& instruction = program_.code[pc];

  // Loops the lane has left are closed; a loop's first body instruction
  // starts its next iteration (LoopEnd jumps back to begin + 1).
  while (!loops_.empty() && (pc < loops_.back().begin_pc || pc > loops_.back().end_pc)) loops_.pop_back();
  if (!loops_.empty() && pc == loops_.back().begin_pc + 1) ++loops_.back().iteration;

  if (instruction.op == Op::Statement) start_step(pc, active);
  TraceStep& step = current_step(pc, active);
  ++step.instructions;

  switch (instruction.op) {
    case Op::LoopBegin:
      loops_.push_back(OpenLoop{pc, static_cast<uint32_t>(instruction.imm), 0});
      return;
    case Op::IfBegin:
      step.branches.push_back(TraceBranch{pc, executor_.lanes(instruction.a)[trace_.lane].i != 0});
      return;
    case Op::Discard: step.discarded = true; return;
    case Op::Return: step.returned = true; return;
    default: break;
  }
  if (op_writes(instruction.op) == OpWrites::None || instruction.dst == kNoRegister) return;
  // An indexed store writes the one element this lane's index names.
  const int32_t index =
      op_writes(instruction.op) == OpWrites::Indexed ? executor_.lanes(instruction.b)[trace_.lane].i : 0;
  registers_written(instruction, index).for_each([&](uint32_t reg) { record_write(pc, reg); });
}

namespace {

Type element_type(const Type& array) {
  Type element = array;
  element.array_size = 0;
  return element;
}

// Walks down arrays and structs to the scalar, vector or matrix holding
// register `offset` of a value of `type`, extending its name as it goes.
void find_leaf(Type type, uint32_t offset, std::string& name, Type& leaf, uint32_t& first_register) {
  for (;;) {
    if (type.is_array()) {
      const uint32_t size = std::max<uint32_t>(1, type.element_register_count());
      const uint32_t index = offset / size;
      // Appended piece by piece: GCC 12 gives a false -Wrestrict for "literal" + std::string at -O3.
      name += '[';
      name += std::to_string(index);
      name += ']';
      first_register += index * size;
      offset %= size;
      type = element_type(type);
      continue;
    }
    if (type.base == Type::Base::Struct) {
      bool found = false;
      for (const Type::Field& field : type.fields) {
        const uint32_t size = field.type.register_count();
        if (offset < size) {
          name += '.';
          name += field.name;
          Type next = field.type;
          type = next;
          found = true;
          break;
        }
        offset -= size;
        first_register += size;
      }
      if (found) continue;
    }
    leaf = type;
    return;
  }
}

bool within(uint32_t reg, uint32_t first, const Type& type) {
  return first != kNoRegister && reg >= first && reg < first + type.register_count();
}

Type vector_type(uint8_t components) {
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = components;
  return type;
}

}  // namespace

bool name_register(const Program& program, uint32_t reg, uint32_t pc, std::string& name, Type& type,
                   uint32_t& first_register) {
  const LocalVariable* best = nullptr;
  for (const LocalVariable& local : program.locals) {
    if (!within(reg, local.variable.first_register, local.variable.type)) continue;
    if (pc < local.first_pc || pc >= local.end_pc) continue;
    if (best == nullptr || local.end_pc - local.first_pc < best->end_pc - best->first_pc) best = &local;
  }
  const Variable* variable = best != nullptr ? &best->variable : nullptr;
  if (variable == nullptr) {
    for (const std::vector<Variable>* list : {&program.varyings, &program.uniforms, &program.attributes}) {
      for (const Variable& candidate : *list) {
        if (within(reg, candidate.first_register, candidate.type)) variable = &candidate;
      }
    }
  }
  if (variable != nullptr) {
    name = variable->name;
    first_register = variable->first_register;
    find_leaf(variable->type, reg - variable->first_register, name, type, first_register);
    return true;
  }
  const BuiltinRegisters& builtins = program.builtins;
  struct Builtin {
    const char* name;
    uint32_t first;
    uint8_t components;
  };
  const Builtin simple[] = {{"gl_Position", builtins.position, 4},   {"gl_PointSize", builtins.point_size, 1},
                            {"gl_FragColor", builtins.frag_color, 4}, {"gl_FragCoord", builtins.frag_coord, 4},
                            {"gl_PointCoord", builtins.point_coord, 2}};
  for (const Builtin& builtin : simple) {
    if (builtin.first != kNoRegister && reg >= builtin.first && reg < builtin.first + builtin.components) {
      name = builtin.name;
      type = vector_type(builtin.components);
      first_register = builtin.first;
      return true;
    }
  }
  if (builtins.frag_data != kNoRegister && reg >= builtins.frag_data &&
      reg < builtins.frag_data + 4 * builtins.frag_data_count) {
    const uint32_t index = (reg - builtins.frag_data) / 4;
    name = "gl_FragData[" + std::to_string(index) + "]";
    type = vector_type(4);
    first_register = builtins.frag_data + index * 4;
    return true;
  }
  return false;
}

NamedValue variable_value(const Program& program, const std::string& name, const Type& type, uint32_t first_register,
                          const std::vector<Scalar>& registers) {
  NamedValue value;
  value.name = name;
  value.type = type;
  value.first_register = first_register;
  const uint32_t count = std::max<uint32_t>(1, type.register_count());
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t reg = first_register + k;
    value.values.push_back(reg < registers.size() ? registers[reg] : Scalar{});
    value.kinds.push_back(reg < program.register_kinds.size() ? program.register_kinds[reg] : ScalarKind::Float);
  }
  return value;
}

std::vector<NamedValue> step_values(const Program& program, const TraceStep& step,
                                    const std::vector<Scalar>& registers, bool with_temporaries) {
  std::vector<NamedValue> values;
  std::vector<uint32_t> firsts;  // first register of each named value, to group its components
  for (const TraceWrite& write : step.writes) {
    std::string name;
    Type type;
    uint32_t first = write.reg;
    if (name_register(program, write.reg, write.pc, name, type, first)) {
      if (std::find(firsts.begin(), firsts.end(), first) != firsts.end()) continue;
      firsts.push_back(first);
      values.push_back(variable_value(program, name, type, first, registers));
      continue;
    }
    if (!with_temporaries) continue;
    NamedValue temporary;
    temporary.type.base = Type::Base::Float;
    const uint32_t location = program.code[write.pc].location;
    if (location < program.locations.size()) temporary.expression = program.locations[location];
    temporary.values.push_back(write.after);
    const ScalarKind kind =
        write.reg < program.register_kinds.size() ? program.register_kinds[write.reg] : ScalarKind::Float;
    temporary.kinds.push_back(kind);
    if (kind == ScalarKind::Int) temporary.type.base = Type::Base::Int;
    if (kind == ScalarKind::Bool) temporary.type.base = Type::Base::Bool;
    values.push_back(temporary);
  }
  return values;
}

std::vector<uint32_t> call_chain(const Program& program, uint32_t call) {
  std::vector<uint32_t> chain;
  // Bounded by the number of calls, so a malformed parent link cannot loop.
  while (call != 0 && call < program.calls.size() && chain.size() < program.calls.size()) {
    chain.push_back(call);
    call = program.calls[call].parent;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

}  // namespace glint
