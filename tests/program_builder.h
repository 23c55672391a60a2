// A helper for tests that build Programs by hand, instruction by
// instruction, instead of compiling GLSL.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "interp/program.h"

namespace glint::testing_support {

// Appends instructions and allocates registers; fills in the jump immediates
// of structured control flow the way the frontend does.
class ProgramBuilder {
 public:
  explicit ProgramBuilder(Stage stage = Stage::Fragment) {
    program.stage = stage;
    program.files = {"test.frag"};
    program.locations.push_back(SourceLocation{});
    program.calls.push_back(InlineCall{"main(", "main", {}, 0});
  }

  uint32_t reg(ScalarKind kind, uint32_t count = 1) {
    uint32_t first = program.register_count();
    for (uint32_t i = 0; i < count; ++i) program.register_kinds.push_back(kind);
    return first;
  }
  uint32_t float_reg() { return reg(ScalarKind::Float); }
  uint32_t int_reg() { return reg(ScalarKind::Int); }
  uint32_t bool_reg() { return reg(ScalarKind::Bool); }

  uint32_t float_constant(float value) {
    uint32_t r = float_reg();
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    program.constants.push_back({r, bits});
    return r;
  }
  uint32_t int_constant(int32_t value) {
    uint32_t r = int_reg();
    program.constants.push_back({r, static_cast<uint32_t>(value)});
    return r;
  }

  // Instructions emitted from now on carry this source line.
  void at_line(uint32_t line) {
    program.locations.push_back(SourceLocation{0, line, 1, 0});
    location_ = static_cast<uint32_t>(program.locations.size() - 1);
  }

  uint32_t emit(Op op, uint32_t dst = kNoRegister, uint32_t a = kNoRegister, uint32_t b = kNoRegister,
                uint32_t c = kNoRegister, int32_t imm = 0) {
    program.code.push_back(Instruction{.op = op, .dst = dst, .a = a, .b = b, .c = c, .imm = imm, .location = location_});
    return static_cast<uint32_t>(program.code.size() - 1);
  }

  // Interface variables of float type, `size` components each.
  static Variable float_variable(const std::string& name, uint8_t size, uint32_t first) {
    Variable variable;
    variable.name = name;
    variable.type.base = Type::Base::Float;
    variable.type.vector_size = size;
    variable.first_register = first;
    return variable;
  }
  uint32_t attribute(const std::string& name, uint8_t size) {
    const uint32_t first = reg(ScalarKind::Float, size);
    program.attributes.push_back(float_variable(name, size, first));
    return first;
  }
  // A varying; `read` false declares it with no registers (the pruned case).
  uint32_t varying(const std::string& name, uint8_t size, bool read = true) {
    const uint32_t first = read ? reg(ScalarKind::Float, size) : kNoRegister;
    program.varyings.push_back(float_variable(name, size, first));
    return first;
  }
  uint32_t position() { return program.builtins.position = reg(ScalarKind::Float, 4); }
  uint32_t frag_color() { return program.builtins.frag_color = reg(ScalarKind::Float, 4); }
  uint32_t frag_coord() { return program.builtins.frag_coord = reg(ScalarKind::Float, 4); }
  uint32_t front_facing() { return program.builtins.front_facing = bool_reg(); }

  void if_begin(uint32_t condition) { open_.push_back(emit(Op::IfBegin, kNoRegister, condition)); }
  void else_branch() {
    uint32_t pc = emit(Op::Else);
    program.code[open_.back()].imm = static_cast<int32_t>(pc);
    open_.back() = pc;
  }
  void end_if() {
    uint32_t pc = emit(Op::EndIf);
    program.code[open_.back()].imm = static_cast<int32_t>(pc);
    open_.pop_back();
  }
  void loop_begin() { open_.push_back(emit(Op::LoopBegin)); }
  void loop_end() {
    uint32_t begin = open_.back();
    open_.pop_back();
    uint32_t pc = emit(Op::LoopEnd, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(begin));
    program.code[begin].imm = static_cast<int32_t>(pc);
  }

  Program program;

 private:
  uint32_t location_ = 0;
  std::vector<uint32_t> open_;
};

}  // namespace glint::testing_support
