// Definite-assignment over the IR's structured control flow (if/else,
// loops, inlined calls, return, discard): which locals, and which
// components of gl_Position, are written on every path to a point.
#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "frontend/static_checks.h"
#include "interp/op_writes.h"

namespace glint {

namespace {

// The registers written on every path that reaches a point; `live` is false
// where no path reaches (after return, break, discard).
struct FlowState {
  std::vector<bool> written;
  bool live = true;
};

FlowState meet(const FlowState& a, const FlowState& b) {
  if (!a.live) return b;
  if (!b.live) return a;
  FlowState result = a;
  for (size_t i = 0; i < result.written.size(); ++i) result.written[i] = a.written[i] && b.written[i];
  return result;
}

FlowState dead_state(size_t size) {
  FlowState state;
  state.written.assign(size, true);
  state.live = false;
  return state;
}

struct FlowFrame {
  enum class Kind { If, Loop, Call } kind = Kind::If;
  uint32_t begin_pc = 0;
  FlowState before;   // If: state at the if
  FlowState then;     // If: state at the end of the then-branch
  bool in_else = false;
  FlowState exit;     // Loop: meet of the states that leave; Call: of the returns
  FlowState resumed;  // Loop: meet of the states at `continue`
};

class FlowWalk {
 public:
  FlowWalk(const Program& program, const ShaderSource& source) : program_(program), source_(source) {
    const uint32_t count = program.register_count();
    local_of_register_.assign(count, -1);
    for (size_t i = 0; i < program.locals.size(); ++i) {
      const LocalVariable& local = program.locals[i];
      // Arrays are indexed dynamically; their elements cannot be followed statically.
      if (local.is_parameter || local.variable.type.is_array() || local.variable.first_register == kNoRegister) continue;
      for (uint32_t r = 0; r < local.variable.type.register_count(); ++r) {
        if (local.variable.first_register + r < count) local_of_register_[local.variable.first_register + r] = static_cast<int>(i);
      }
    }
    if (program.stage == Stage::Vertex && program.builtins.position != kNoRegister) {
      for (uint32_t c = 0; c < 4; ++c) position_registers_.push_back(program.builtins.position + c);
    }
  }

  std::vector<StaticFinding> run() {
    const size_t size = program_.register_count();
    FlowState state;
    state.written.assign(size, false);
    for (uint32_t reg = 0; reg < size; ++reg) {
      if (local_of_register_[reg] < 0 && !is_position(reg)) state.written[reg] = true;
    }
    std::vector<FlowFrame> frames;
    for (uint32_t pc = 0; pc < program_.code.size(); ++pc) {
      const Instruction& instruction = program_.code[pc];
      switch (instruction.op) {
        case Op::IfBegin: {
          check_reads(pc, instruction, state);
          FlowFrame frame;
          frame.kind = FlowFrame::Kind::If;
          frame.begin_pc = pc;
          frame.before = state;
          frames.push_back(frame);
          break;
        }
        case Op::Else:
          if (!frames.empty()) {
            frames.back().then = state;
            frames.back().in_else = true;
            state = frames.back().before;
          }
          break;
        case Op::EndIf:
          if (!frames.empty()) {
            const FlowFrame frame = frames.back();
            frames.pop_back();
            const FlowState other = frame.in_else ? frame.then : frame.before;
            const FlowState merged = meet(state, other);
            if (!position_written(merged) && (position_written(state) || position_written(other)) && lost_at_ == 0) {
              lost_at_ = program_.code[frame.begin_pc].location;
            }
            state = merged;
          }
          break;
        case Op::LoopBegin: {
          FlowFrame frame;
          frame.kind = FlowFrame::Kind::Loop;
          frame.begin_pc = pc;
          frame.exit = dead_state(size);
          frame.resumed = dead_state(size);
          frames.push_back(frame);
          break;
        }
        case Op::BreakIfFalse:
          check_reads(pc, instruction, state);
          if (FlowFrame* loop = innermost(frames, FlowFrame::Kind::Loop)) loop->exit = meet(loop->exit, state);
          break;
        case Op::Break:
          if (FlowFrame* loop = innermost(frames, FlowFrame::Kind::Loop)) loop->exit = meet(loop->exit, state);
          state = dead_state(size);
          break;
        case Op::Continue:
          if (FlowFrame* loop = innermost(frames, FlowFrame::Kind::Loop)) loop->resumed = meet(loop->resumed, state);
          state = dead_state(size);
          break;
        case Op::LoopContinue:
          if (FlowFrame* loop = innermost(frames, FlowFrame::Kind::Loop)) {
            state = meet(state, loop->resumed);
            loop->resumed = dead_state(size);
          }
          break;
        case Op::LoopEnd:
          if (!frames.empty()) {
            // The body may run no time at all: what follows sees only what every exit wrote.
            if (frames.back().exit.live) state = frames.back().exit;
            frames.pop_back();
          }
          break;
        case Op::CallBegin: {
          FlowFrame frame;
          frame.kind = FlowFrame::Kind::Call;
          frame.begin_pc = pc;
          frame.exit = dead_state(size);
          frames.push_back(frame);
          break;
        }
        case Op::Return:
          if (FlowFrame* call = innermost(frames, FlowFrame::Kind::Call)) {
            call->exit = meet(call->exit, state);
          } else {
            check_position_at_end(state, pc);
          }
          state = dead_state(size);
          break;
        case Op::CallEnd:
          if (!frames.empty()) {
            state = meet(state, frames.back().exit);
            frames.pop_back();
          }
          break;
        case Op::Discard: state = dead_state(size); break;
        default:
          check_reads(pc, instruction, state);
          write(instruction, state);
          break;
      }
    }
    check_position_at_end(state, static_cast<uint32_t>(program_.code.size()));
    return findings_;
  }

 private:
  static FlowFrame* innermost(std::vector<FlowFrame>& frames, FlowFrame::Kind kind) {
    for (size_t i = frames.size(); i-- > 0;) {
      if (frames[i].kind == kind) return &frames[i];
      // A loop's break never crosses an inlined call.
      if (frames[i].kind == FlowFrame::Kind::Call && kind == FlowFrame::Kind::Loop) return nullptr;
    }
    return nullptr;
  }

  bool is_position(uint32_t reg) const {
    return std::find(position_registers_.begin(), position_registers_.end(), reg) != position_registers_.end();
  }

  bool position_written(const FlowState& state) const {
    if (!state.live) return true;
    for (uint32_t reg : position_registers_) {
      if (!state.written[reg]) return false;
    }
    return true;
  }

  void write(const Instruction& instruction, FlowState& state) const {
    const WrittenRegisters written = registers_written(instruction);
    // An indexed store writes one of its elements, so none is written on every path.
    if (written.one_per_lane) return;
    written.for_each([&](uint32_t reg) {
      if (reg < state.written.size()) state.written[reg] = true;
    });
  }

  void check_reads(uint32_t, const Instruction& instruction, const FlowState& state) {
    if (!state.live) return;
    const uint32_t operands[4] = {instruction.a, instruction.b, instruction.c, instruction.d};
    const int sources = op_source_count(instruction.op);
    for (int s = 0; s < sources; ++s) {
      if (instruction.op == Op::LoadIndexed && s == 0) continue;
      const uint32_t reg = operands[s];
      if (reg >= state.written.size() || state.written[reg] || local_of_register_[reg] < 0) continue;
      const int local = local_of_register_[reg];
      if (std::find(reported_.begin(), reported_.end(), local) != reported_.end()) continue;
      reported_.push_back(local);
      const SourceLocation where = student_location(instruction.location);
      if (where.line == 0) continue;
      StaticFinding finding;
      finding.kind = "read-before-write";
      finding.severity = Diagnostic::Severity::Warning;
      finding.file = source_.file;
      finding.line = where.line;
      finding.column = where.column;
      finding.stage = program_.stage;
      const std::string& name = program_.locals[local].variable.name;
      finding.message = "'" + name + "' is read here, but on some path to this line nothing was written to it; its "
                        "value is undefined (GLSL ES 1.00 §4.3)";
      finding.hint = "initialize it where it is declared (line " +
                     std::to_string(program_.locals[local].variable.declared.line) + "), e.g. " +
                     program_.locals[local].variable.type.glsl_name() + " " + name + " = " +
                     program_.locals[local].variable.type.glsl_name() +
                     (program_.locals[local].variable.type.base == Type::Base::Float &&
                              program_.locals[local].variable.type.vector_size == 1 &&
                              !program_.locals[local].variable.type.is_matrix()
                          ? "(0.0);"
                          : "(0);");
      findings_.push_back(finding);
    }
  }

  SourceLocation student_location(uint32_t index) const {
    SourceLocation where = index < program_.locations.size() ? program_.locations[index] : SourceLocation{};
    for (int depth = 0; (where.line == 0 || where.file != 0) && where.call != 0 && where.call < program_.calls.size() &&
                        depth < 64;
         ++depth) {
      where = program_.calls[where.call].call_site;
    }
    if (where.file != 0) where.line = 0;
    return where;
  }

  void check_position_at_end(const FlowState& state, uint32_t pc) {
    if (program_.stage != Stage::Vertex || position_reported_) return;
    if (position_registers_.empty()) {
      position_reported_ = true;
      StaticFinding finding = position_finding(main_line());
      finding.severity = Diagnostic::Severity::Error;
      finding.message = "the vertex shader never writes gl_Position, so nothing it draws has a position";
      finding.hint = "end main() with gl_Position = projectionMatrix * modelViewMatrix * vec4( position, 1.0 );";
      findings_.push_back(finding);
      return;
    }
    if (position_written(state)) return;
    position_reported_ = true;
    SourceLocation where;
    if (pc < program_.code.size()) {
      where = student_location(program_.code[pc].location);
    } else if (lost_at_ != 0) {
      where = student_location(lost_at_);
    } else {
      where.line = main_line();
    }
    StaticFinding finding = position_finding(where.line);
    finding.column = where.column;
    finding.message = pc < program_.code.size()
                          ? "main() returns here before gl_Position is written; on this path the vertex's position is "
                            "undefined"
                          : "on a path through main() gl_Position is never written (here a branch writes it and "
                            "another does not); the vertex's position is then undefined";
    finding.hint = "write gl_Position on every path, e.g. once before the if, or in both branches";
    findings_.push_back(finding);
  }

  StaticFinding position_finding(uint32_t line) const {
    StaticFinding finding;
    finding.kind = "position-not-written";
    finding.severity = Diagnostic::Severity::Warning;
    finding.file = source_.file;
    finding.line = line;
    finding.stage = Stage::Vertex;
    return finding;
  }

  uint32_t main_line() const {
    const std::string code = blank_comments(source_.text);
    for (size_t at = code.find("main"); at != std::string::npos; at = code.find("main", at + 1)) {
      const bool starts = at == 0 || !(std::isalnum(static_cast<unsigned char>(code[at - 1])) || code[at - 1] == '_');
      const size_t after = code.find_first_not_of(" \t\r\n", at + 4);
      if (starts && after != std::string::npos && code[after] == '(') {
        return source_.first_line + static_cast<uint32_t>(std::count(code.begin(), code.begin() + at, '\n'));
      }
    }
    return 0;
  }

  const Program& program_;
  const ShaderSource& source_;
  std::vector<int> local_of_register_;
  std::vector<uint32_t> position_registers_;
  std::vector<int> reported_;
  std::vector<StaticFinding> findings_;
  uint32_t lost_at_ = 0;
  bool position_reported_ = false;
};

}  // namespace

std::vector<StaticFinding> check_program_flow(const Program& program, const ShaderSource& source) {
  return FlowWalk(program, source).run();
}

}  // namespace glint
