// A listing of a Program for humans, which test failures print. One
// instruction a line, so a pc can be found with grep.
#include <cstdio>
#include <cstring>
#include <string>

#include "interp/program.h"

namespace glint {

namespace {

// Spelled as an append because GCC 12 gives a false -Wrestrict for "literal" + std::string at -O3.
template <class Number>
std::string prefixed(const char* prefix, Number number) {
  std::string text(prefix);
  text += std::to_string(number);
  return text;
}

std::string register_name(uint32_t reg) {
  if (reg == kNoRegister) return "r?";
  return prefixed("r", reg);
}

const char* kind_name(ScalarKind kind) {
  switch (kind) {
    case ScalarKind::Float: return "float";
    case ScalarKind::Int: return "int";
    case ScalarKind::Bool: return "bool";
  }
  return "?";
}

std::string constant_text(const Program& program, const Constant& constant) {
  char text[96];
  ScalarKind kind = constant.reg < program.register_count() ? program.register_kinds[constant.reg]
                                                            : ScalarKind::Int;
  if (kind == ScalarKind::Float) {
    float value;
    std::memcpy(&value, &constant.bits, sizeof value);
    std::snprintf(text, sizeof text, "%.9g (0x%08x)", static_cast<double>(value), constant.bits);
  } else {
    std::snprintf(text, sizeof text, "%d %s", static_cast<int32_t>(constant.bits), kind_name(kind));
  }
  return text;
}

// The operands as the op reads them; control ops show where they jump.
std::string operand_text(const Program& program, const Instruction& instruction) {
  std::string text;
  auto add = [&text](const std::string& part) {
    if (!text.empty()) text += ", ";
    text += part;
  };
  const Op op = instruction.op;
  switch (op) {
    case Op::IfBegin: return register_name(instruction.a) + " -> " + std::to_string(instruction.imm);
    case Op::Else:
    case Op::LoopBegin:
    case Op::LoopEnd: return prefixed("-> ", instruction.imm);
    case Op::CallBegin: {
      text = prefixed("#", instruction.imm);
      if (instruction.imm >= 0 && static_cast<size_t>(instruction.imm) < program.calls.size()) {
        text += " " + program.calls[static_cast<size_t>(instruction.imm)].display_name;
      }
      return text;
    }
    case Op::Statement: return prefixed("#", instruction.imm);
    case Op::LoadIndexed:
      return register_name(instruction.dst) + ", " + register_name(instruction.a) + "[" +
             register_name(instruction.b) + "] count " + std::to_string(instruction.c) + " stride " +
             std::to_string(instruction.imm);
    case Op::StoreIndexed:
      return register_name(instruction.dst) + "[" + register_name(instruction.b) + "] count " +
             std::to_string(instruction.c) + " stride " + std::to_string(instruction.imm) + ", " +
             register_name(instruction.a);
    case Op::Dot: {
      const std::string last = std::to_string(instruction.imm - 1);
      return register_name(instruction.dst) + ", " + register_name(instruction.a) + "+0.." + last + ", " +
             register_name(instruction.b) + "+0.." + last;
    }
    case Op::Normalize: {
      const std::string last = std::to_string(instruction.imm - 1);
      return register_name(instruction.dst) + "+0.." + last + ", " + register_name(instruction.a) + "+0.." + last;
    }
    default: break;
  }
  if (op_group(op) != OpGroup::Control) add(register_name(instruction.dst));
  const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
  for (int i = 0; i < op_source_count(op) && i < 4; ++i) add(register_name(sources[i]));
  return text;
}

std::string location_text(const Program& program, uint32_t index) {
  if (index == 0 || index >= program.locations.size()) return "";
  const SourceLocation& location = program.locations[index];
  std::string text = location.file < program.files.size() ? program.files[location.file] : "?";
  text += prefixed(":", location.line);
  if (location.column != 0) text += prefixed(":", location.column);
  if (location.call != 0 && location.call < program.calls.size()) {
    text += " in " + program.calls[location.call].display_name;
  }
  return text;
}

// Control structure nests; indenting by depth makes the shape visible.
int depth_change_before(Op op) {
  switch (op) {
    case Op::Else:
    case Op::EndIf:
    case Op::LoopEnd:
    case Op::CallEnd: return -1;
    default: return 0;
  }
}

int depth_change_after(Op op) {
  switch (op) {
    case Op::IfBegin:
    case Op::Else:
    case Op::LoopBegin:
    case Op::CallBegin: return 1;
    default: return 0;
  }
}

}  // namespace

std::string disassemble(const Program& program) {
  std::string listing = "; ";
  listing += stage_name(program.stage);
  listing += " program: " + std::to_string(program.code.size()) + " instructions, " +
             std::to_string(program.register_count()) + " registers, " +
             std::to_string(program.constants.size()) + " constants\n";
  for (const Constant& constant : program.constants) {
    listing += "; " + register_name(constant.reg) + " = " + constant_text(program, constant) + "\n";
  }
  int depth = 0;
  for (size_t pc = 0; pc < program.code.size(); ++pc) {
    const Instruction& instruction = program.code[pc];
    depth += depth_change_before(instruction.op);
    if (depth < 0) depth = 0;
    char prefix[64];
    std::snprintf(prefix, sizeof prefix, "%5zu  ", pc);
    std::string line = prefix;
    line.append(static_cast<size_t>(depth) * 2, ' ');
    std::string mnemonic = op_mnemonic(instruction.op);
    mnemonic.resize(mnemonic.size() < 15 ? 15 : mnemonic.size() + 1, ' ');
    line += mnemonic + operand_text(program, instruction);
    std::string where = location_text(program, instruction.location);
    if (!where.empty()) {
      if (line.size() < 56) line.resize(56, ' ');
      line += " ; " + where;
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    listing += line + "\n";
    depth += depth_change_after(instruction.op);
  }
  return listing;
}

}  // namespace glint
