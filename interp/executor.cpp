// Executor set-up: checking a Program once so that run() can trust it, and
// linking its control structure so that run() never searches for a jump.
#include <algorithm>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/float_kernels.h"
#include "interp/op_writes.h"

namespace glint {

namespace {

struct OpenConstruct {
  enum class Kind : uint8_t { If, Loop, Call };
  Kind kind;
  uint32_t begin_pc;
  uint32_t else_pc;  // If only; kNoPc until an Else is seen
};

}  // namespace

Executor::Executor(const Program& program)
    : program_(program), registers_(static_cast<size_t>(program.register_count()) * kBatchLanes) {
  const uint32_t size = static_cast<uint32_t>(program.code.size());
  whole_.instructions = program.code.data();
  whole_.size = size;
  whole_.steps.assign(size, 1);
  whole_.original_pc.resize(size);
  for (uint32_t pc = 0; pc < size; ++pc) whole_.original_pc[pc] = pc;
  check_code(whole_.instructions, size, whole_.links);
  for (const Constant& constant : program_.constants) {
    Scalar value;
    value.u = constant.bits;
    broadcast(constant.reg, value);
  }
}

void Executor::broadcast(uint32_t reg, Scalar value) {
  if (reg >= program_.register_count()) {
    throw ProgramError("broadcast to register r" + std::to_string(reg) + " of a program with " +
                       std::to_string(program_.register_count()) + " registers");
  }
  Scalar* destination = lanes(reg);
  std::fill(destination, destination + kBatchLanes, value);
}

// Everything run() relies on without checking again: operands name real
// registers, indexed accesses stay inside the register file for any index,
// and every begin has its end.
void Executor::check_code(const Instruction* code, uint32_t size, std::vector<ControlLink>& links) {
  const uint64_t register_count = program_.register_count();
  links.assign(size, ControlLink{});
  std::vector<OpenConstruct> open;
  size_t deepest = 0;
  // Constants are loaded once per Executor, so no instruction may write them.
  std::vector<bool> is_constant(register_count, false);
  for (const Constant& constant : program_.constants) {
    if (constant.reg >= register_count) {
      throw ProgramError("invalid program: constant in register r" + std::to_string(constant.reg) +
                         " but there are " + std::to_string(register_count) + " registers");
    }
    is_constant[constant.reg] = true;
  }

  for (size_t pc = 0; pc < size; ++pc) {
    const Instruction& instruction = code[pc];
    const uint32_t here = static_cast<uint32_t>(pc);
    auto fail = [&](const std::string& why) {
      std::string op_name = static_cast<size_t>(instruction.op) < static_cast<size_t>(Op::Count)
                                ? op_mnemonic(instruction.op)
                                : "op " + std::to_string(static_cast<unsigned>(instruction.op));
      throw ProgramError("invalid program at pc " + std::to_string(pc) + " (" + op_name + "): " + why);
    };
    auto check_register = [&](uint32_t reg, const char* operand) {
      if (reg >= register_count) {
        fail(std::string("operand ") + operand + " is " +
             (reg == kNoRegister ? std::string("missing") : std::string("r").append(std::to_string(reg))) + " but there are " +
             std::to_string(register_count) + " registers");
      }
    };
    auto innermost_open_loop = [&]() -> const OpenConstruct* {
      for (auto it = open.rbegin(); it != open.rend(); ++it) {
        if (it->kind == OpenConstruct::Kind::Loop) return &*it;
        if (it->kind == OpenConstruct::Kind::Call) return nullptr;  // break cannot leave a function
      }
      return nullptr;
    };
    auto expect_top = [&](OpenConstruct::Kind kind, const char* what) -> OpenConstruct& {
      if (open.empty() || open.back().kind != kind) fail(std::string("no open ") + what + " to match");
      return open.back();
    };

    if (static_cast<size_t>(instruction.op) >= static_cast<size_t>(Op::Count)) fail("unknown op");
    const Op op = instruction.op;

    if (op_group(op) != OpGroup::Control) {
      check_register(instruction.dst, "dst");
      const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
      const char* names[] = {"a", "b", "c", "d"};
      const int source_count = op_source_count(op);
      for (int i = 0; i < source_count; ++i) check_register(sources[i], names[i]);
      if (op == Op::LoadIndexed || op == Op::StoreIndexed) {
        // c is the element count as a plain number here, imm the stride.
        if (instruction.c == 0 || instruction.c == kNoRegister) fail("element count c must be at least 1");
        if (instruction.imm < 1) fail("stride imm must be at least 1");
        uint64_t base = op == Op::LoadIndexed ? instruction.a : instruction.dst;
        uint64_t last = base + (static_cast<uint64_t>(instruction.c) - 1) * static_cast<uint64_t>(instruction.imm);
        if (last >= register_count) {
          fail("array of " + std::to_string(instruction.c) + " elements at r" + std::to_string(base) +
               " ends past the last register");
        }
      }
      if (op_group(op) == OpGroup::Texture) {
        // Two or three coordinates in consecutive registers.
        check_register(instruction.b + (op == Op::TextureCube ? 2 : 1), "b (last coordinate)");
      }
      if (op == Op::Dot || op == Op::Normalize) {
        // Before registers_written, which takes imm as the count of a Normalize.
        if (instruction.imm < 2 || instruction.imm > 4) fail("component count imm must be 2, 3 or 4");
        const uint32_t last = static_cast<uint32_t>(instruction.imm) - 1;
        check_register(instruction.a + last, "a (last component)");
        if (op == Op::Dot) check_register(instruction.b + last, "b (last component)");
      }
      const WrittenRegisters written = registers_written(instruction);
      if (written.last() >= register_count) {
        fail("writes r" + std::to_string(written.last()) + " but there are " + std::to_string(register_count) +
             " registers");
      }
      for (uint32_t k = 0; k < written.count; ++k) {
        if (is_constant[written.at(k)]) fail("writes constant register r" + std::to_string(written.at(k)));
      }
      continue;
    }

    switch (op) {
      case Op::IfBegin:
        check_register(instruction.a, "a");
        open.push_back({OpenConstruct::Kind::If, here, kNoPc});
        break;
      case Op::Else: {
        OpenConstruct& construct = expect_top(OpenConstruct::Kind::If, "if");
        if (construct.else_pc != kNoPc) fail("a second else for the if at pc " + std::to_string(construct.begin_pc));
        construct.else_pc = here;
        links[construct.begin_pc].jump = here;
        break;
      }
      case Op::EndIf: {
        OpenConstruct& construct = expect_top(OpenConstruct::Kind::If, "if");
        links[construct.else_pc != kNoPc ? construct.else_pc : construct.begin_pc].jump = here;
        open.pop_back();
        break;
      }
      case Op::LoopBegin: open.push_back({OpenConstruct::Kind::Loop, here, kNoPc}); break;
      case Op::LoopContinue: {
        OpenConstruct& construct = expect_top(OpenConstruct::Kind::Loop, "loop");
        if (links[construct.begin_pc].continue_point != kNoPc) fail("a second continue point in one loop");
        links[construct.begin_pc].continue_point = here;
        break;
      }
      case Op::LoopEnd: {
        OpenConstruct& construct = expect_top(OpenConstruct::Kind::Loop, "loop");
        links[construct.begin_pc].jump = here;
        links[pc].jump = construct.begin_pc;
        open.pop_back();
        break;
      }
      case Op::BreakIfFalse:
        check_register(instruction.a, "a");
        [[fallthrough]];
      case Op::Break:
      case Op::Continue:
        if (innermost_open_loop() == nullptr) fail("not inside a loop");
        break;
      case Op::CallBegin: open.push_back({OpenConstruct::Kind::Call, here, kNoPc}); break;
      case Op::CallEnd: {
        OpenConstruct& construct = expect_top(OpenConstruct::Kind::Call, "call");
        links[construct.begin_pc].jump = here;
        open.pop_back();
        break;
      }
      case Op::Nop:
      case Op::Return:
      case Op::Discard:
      case Op::Statement: break;
      default: fail("control op the executor does not know");
    }
    deepest = std::max(deepest, open.size());
  }
  if (!open.empty()) {
    throw ProgramError("invalid program: the " + std::string(op_mnemonic(code[open.back().begin_pc].op)) +
                       " at pc " + std::to_string(open.back().begin_pc) + " is never closed");
  }
  frames_.assign(deepest, Frame{});
}

void Executor::widen_register(uint32_t reg) {
  const Scalar* narrow = lanes(reg);
  WideScalar* wide = &wide_registers_[static_cast<size_t>(reg) * kBatchLanes];
  if (program_.register_kinds[reg] == ScalarKind::Float) {
    for (int lane = 0; lane < kBatchLanes; ++lane) wide[lane].f = narrow[lane].f;
  } else {
    for (int lane = 0; lane < kBatchLanes; ++lane) wide[lane].i = narrow[lane].i;
  }
}

void Executor::narrow_register(uint32_t reg) {
  Scalar* narrow = lanes(reg);
  const WideScalar* wide = &wide_registers_[static_cast<size_t>(reg) * kBatchLanes];
  if (program_.register_kinds[reg] == ScalarKind::Float) {
    for (int lane = 0; lane < kBatchLanes; ++lane) narrow[lane].f = static_cast<float>(wide[lane].f);
  } else {
    for (int lane = 0; lane < kBatchLanes; ++lane) narrow[lane].i = static_cast<int32_t>(wide[lane].i);
  }
}

void Executor::widen_registers() {
  wide_registers_.resize(registers_.size());
  for (uint32_t reg = 0; reg < program_.register_count(); ++reg) widen_register(reg);
}

void Executor::narrow_registers() {
  for (uint32_t reg = 0; reg < program_.register_count(); ++reg) narrow_register(reg);
}

// A mobile GPU holds mediump and lowp inputs in half registers too.
void Executor::round_half_inputs() {
  for (const std::vector<Variable>* variables : {&program_.uniforms, &program_.attributes, &program_.varyings}) {
    for (const Variable& variable : *variables) {
      if (variable.first_register == kNoRegister || variable.type.base != Type::Base::Float) continue;
      if (variable.precision != Precision::Medium && variable.precision != Precision::Low) continue;
      const uint32_t last = variable.first_register + variable.type.register_count();
      for (uint32_t reg = variable.first_register; reg < last && reg < program_.register_count(); ++reg) {
        Scalar* values = lanes(reg);
        for (int lane = 0; lane < kBatchLanes; ++lane) values[lane].f = kernels::round_to_half(values[lane].f);
      }
    }
  }
}

SourceLocation Executor::location_of(uint32_t original_pc) const {
  if (original_pc >= program_.code.size()) return {};
  uint32_t index = program_.code[original_pc].location;
  return index < program_.locations.size() ? program_.locations[index] : SourceLocation{};
}

}  // namespace glint
