// Eliding the copies of a Program: the lowering copies every argument into
// its parameter, every result into its variable and every variable into the
// expression that names it; a run that only reads outputs needs none of them.
#include "interp/copy_elision.h"

#include "interp/op_writes.h"

namespace glint {

namespace {

// Ops a jump lands on (the executor's links and rejoin points).
bool is_jump_target(Op op) {
  return op == Op::Else || op == Op::EndIf || op == Op::LoopContinue || op == Op::LoopEnd || op == Op::CallEnd;
}

}  // namespace

std::vector<RegisterUse> register_uses(const Program& program, const std::vector<Instruction>& code) {
  std::vector<RegisterUse> uses(program.register_count());
  auto mark = [&](uint64_t first, uint64_t count, bool RegisterUse::*flag) {
    if (first == kNoRegister) return;
    for (uint64_t reg = first; reg < first + count && reg < uses.size(); ++reg) uses[reg].*flag = true;
  };
  const BuiltinRegisters& builtins = program.builtins;
  mark(builtins.position, 4, &RegisterUse::output);
  mark(builtins.point_size, 1, &RegisterUse::output);
  mark(builtins.frag_color, 4, &RegisterUse::output);
  mark(builtins.frag_data, 4ull * builtins.frag_data_count, &RegisterUse::output);
  if (program.stage == Stage::Vertex) {
    for (const Variable& varying : program.varyings) {
      mark(varying.first_register, varying.type.register_count(), &RegisterUse::output);
    }
  }

  for (uint32_t pc = 0; pc < code.size(); ++pc) {
    const Instruction& instruction = code[pc];
    const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
    for (int k = 0; k < op_source_count(instruction.op); ++k) {
      if (sources[k] >= uses.size()) continue;
      if (uses[sources[k]].reads++ == 0) uses[sources[k]].first_read = pc;
    }
    registers_written(instruction).for_each([&](uint32_t reg) {
      if (reg >= uses.size()) return;
      ++uses[reg].writes;
      uses[reg].last_write = pc;
    });
    const uint64_t elements = static_cast<uint64_t>(instruction.c) * static_cast<uint64_t>(instruction.imm);
    const uint64_t components = static_cast<uint64_t>(instruction.imm);
    if (instruction.op == Op::LoadIndexed) mark(instruction.a, elements, &RegisterUse::ranged);
    if (instruction.op == Op::StoreIndexed) mark(instruction.dst, elements, &RegisterUse::ranged);
    if (op_group(instruction.op) == OpGroup::Texture) mark(instruction.b, 3, &RegisterUse::ranged);
    if (instruction.op == Op::Dot || instruction.op == Op::Normalize) mark(instruction.a, components, &RegisterUse::ranged);
    if (instruction.op == Op::Dot) mark(instruction.b, components, &RegisterUse::ranged);
  }
  return uses;
}

ElidedCode elide_copies(const Program& program) {
  const std::vector<Instruction>& code = program.code;
  const std::vector<RegisterUse> uses = register_uses(program, code);
  std::vector<uint32_t> replacement(program.register_count(), kNoRegister);
  auto resolved = [&](uint32_t reg) {
    return reg < replacement.size() && replacement[reg] != kNoRegister ? replacement[reg] : reg;
  };
  std::vector<bool> dropped(code.size(), false);

  // Whether every live lane runs the instruction at hand: no if or loop is
  // open, no lane has returned from a call still open, and none has
  // returned from main or discarded. Lanes that return wait at the end of
  // their own call, so only the outermost open call with a return matters.
  int open_branches = 0;
  size_t open_calls = 0;
  size_t returned_from_call = 0;  // the depth of that call; 0 when there is none
  bool lanes_ended = false;
  for (uint32_t pc = 0; pc < code.size(); ++pc) {
    const Instruction& instruction = code[pc];
    switch (instruction.op) {
      case Op::Statement:
      case Op::Nop: dropped[pc] = true; break;
      case Op::IfBegin:
      case Op::LoopBegin: ++open_branches; break;
      case Op::EndIf:
      case Op::LoopEnd: --open_branches; break;
      case Op::CallBegin: ++open_calls; break;
      case Op::CallEnd:
        if (returned_from_call == open_calls) returned_from_call = 0;
        if (open_calls > 0) --open_calls;
        break;
      case Op::Return:
        if (open_calls == 0) lanes_ended = true;
        else if (returned_from_call == 0) returned_from_call = open_calls;
        break;
      case Op::Discard: lanes_ended = true; break;
      case Op::Move: {
        const bool every_live_lane = open_branches == 0 && returned_from_call == 0 && !lanes_ended;
        const uint32_t copied = resolved(instruction.a), target = instruction.dst;
        if (!every_live_lane || copied >= uses.size() || target >= uses.size() || copied == target) break;
        const RegisterUse& to = uses[target];
        const RegisterUse& from = uses[copied];
        const bool target_is_only_this = to.writes == 1 && !to.ranged && !to.output && to.first_read > pc;
        const bool copied_stays = !from.ranged && (from.last_write == kNever || from.last_write < pc);
        if (target_is_only_this && copied_stays &&
            program.register_kinds[target] == program.register_kinds[copied]) {
          replacement[target] = copied;
          dropped[pc] = true;
        }
        break;
      }
      default: break;
    }
  }

  // A jump to a target skips what comes just before it; so does the end.
  auto keep_before = [&](size_t end) {
    for (size_t pc = end; pc > 0 && dropped[pc - 1]; --pc) dropped[pc - 1] = false;
  };
  for (size_t pc = 0; pc < code.size(); ++pc) {
    if (!dropped[pc] && is_jump_target(code[pc].op)) keep_before(pc);
  }
  keep_before(code.size());

  // The whole code, one step per instruction, each reader reading the copied register.
  ElidedCode whole;
  whole.code = code;
  whole.steps.assign(code.size(), 1);
  whole.original_pc.resize(code.size());
  for (uint32_t pc = 0; pc < code.size(); ++pc) {
    whole.original_pc[pc] = pc;
    Instruction& instruction = whole.code[pc];
    uint32_t* sources[] = {&instruction.a, &instruction.b, &instruction.c, &instruction.d};
    for (int k = 0; k < op_source_count(instruction.op); ++k) *sources[k] = resolved(*sources[k]);
  }
  return keep_undropped(whole, whole.code, dropped);
}

ElidedCode keep_undropped(const ElidedCode& code, const std::vector<Instruction>& rewritten,
                          const std::vector<bool>& dropped) {
  ElidedCode kept;
  uint32_t pending = 0;
  for (size_t pc = 0; pc < rewritten.size(); ++pc) {
    pending += code.steps[pc];
    if (dropped[pc]) continue;
    kept.code.push_back(rewritten[pc]);
    kept.steps.push_back(pending);
    kept.original_pc.push_back(code.original_pc[pc]);
    pending = 0;
  }
  return kept;
}

namespace {

// Whether the function whose body holds `pc` has no return before it, so
// that every lane that entered the call and was not discarded reaches pc.
// Returns of the calls it makes rejoin at their endcall and do not count.
bool returns_only_at_its_end(const std::vector<Instruction>& code, size_t pc) {
  int depth = 0;
  for (size_t at = pc; at > 0; --at) {
    const Op op = code[at - 1].op;
    if (op == Op::CallEnd) ++depth;
    if (op == Op::Return && depth == 0) return false;
    if (op == Op::CallBegin && depth-- == 0) return true;
  }
  return false;  // main's own code
}

}  // namespace

void retarget_copied_results(const Program& program, ElidedCode& code) {
  const std::vector<RegisterUse> uses = register_uses(program, code.code);
  std::vector<Instruction> rewritten = code.code;
  std::vector<bool> dropped(rewritten.size(), false);
  for (size_t pc = 0; pc < rewritten.size(); ++pc) {
    const Instruction& copy = rewritten[pc];
    if (copy.op != Op::Move) continue;
    const uint32_t source = copy.a, target = copy.dst;
    if (source >= uses.size() || target >= uses.size() || source == target) continue;
    const RegisterUse& from = uses[source];
    if (from.writes != 1 || from.reads != 1 || from.ranged || from.output || uses[target].ranged) continue;
    if (program.register_kinds[source] != program.register_kinds[target]) continue;
    const size_t made = from.last_write;
    if (made >= pc || dropped[made]) continue;
    Instruction& producer = rewritten[made];
    if (op_writes(producer.op) != OpWrites::One || producer.dst != source) continue;
    bool apart = true;
    size_t call_end = 0;  // the last `return; endcall` crossed, if any
    for (size_t at = made + 1; at < pc && apart; ++at) {
      const Instruction& between = rewritten[at];
      if (between.op == Op::Return && at + 1 < pc && rewritten[at + 1].op == Op::CallEnd && call_end == 0 &&
          returns_only_at_its_end(rewritten, made)) {
        call_end = ++at;
        continue;
      }
      apart = op_group(between.op) != OpGroup::Control && !names_as_source(between, target) &&
              !may_write(between, target);
    }
    if (!apart) continue;
    producer.dst = target;
    const size_t counter = call_end != 0 ? call_end : made;
    code.steps[counter] += code.steps[pc];
    code.steps[pc] = 0;
    dropped[pc] = true;
  }
  code = keep_undropped(code, rewritten, dropped);
}

}  // namespace glint
