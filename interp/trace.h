// Recording one invocation's execution, statement by statement, for
// `glint trace` and the debugger. A Trace holds the lane's registers at the
// start and, per step, every write with the value before and after, so a
// debugger can replay it forwards (apply) and backwards (undo) without
// running the shader again.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"

namespace glint {

constexpr uint32_t kNoStatement = 0xffffffffu;

// One register the lane wrote.
struct TraceWrite {
  uint32_t pc = 0;   // the instruction that wrote it
  uint32_t reg = 0;
  Scalar before{}, after{};
};

// An `if` the lane reached and which way it went.
struct TraceBranch {
  uint32_t pc = 0;  // the IfBegin
  bool took_then = false;
};

// One executed source statement (the code from one Statement marker to the next).
struct TraceStep {
  uint32_t first_pc = 0;            // its Statement marker, or the first instruction run
  uint32_t statement = kNoStatement;  // the marker's statement id
  SourceLocation where;             // the statement's place in the student's text
  LaneMask active = 0;              // the batch's active lanes when it began
  std::vector<uint32_t> loop_iterations;  // 1-based iteration of each enclosing loop, outermost first
  std::vector<TraceBranch> branches;
  std::vector<TraceWrite> writes;
  uint32_t instructions = 0;        // instructions the lane ran in it
  bool discarded = false;           // the lane ran `discard` here
  bool returned = false;            // the lane ran `return` here
};

struct Trace {
  int lane = 0;
  std::vector<Scalar> initial;  // the lane's registers when the run began
  std::vector<TraceStep> steps;
};

// Replays a step on a register file (one value per register): forwards
// writes `after` in order, backwards restores `before` in reverse order.
void apply_step(const TraceStep& step, std::vector<Scalar>& registers);
void undo_step(const TraceStep& step, std::vector<Scalar>& registers);

// Observes an Executor run and records lane `lane`. Construct it after the
// inputs are loaded and right before Executor::run, which it snapshots.
class TraceRecorder : public ExecutionObserver {
 public:
  TraceRecorder(const Executor& executor, int lane);
  void after_instruction(uint32_t pc, LaneMask active) override;
  const Trace& trace() const { return trace_; }

 private:
  struct OpenLoop {
    uint32_t begin_pc, end_pc;
    uint32_t iteration;
  };
  TraceStep& current_step(uint32_t pc, LaneMask active);
  void start_step(uint32_t pc, LaneMask active);
  void record_write(uint32_t pc, uint32_t reg);

  const Executor& executor_;
  const Program& program_;
  Trace trace_;
  std::vector<Scalar> shadow_;  // the lane's registers as recorded so far
  std::vector<OpenLoop> loops_;
};

// A value as a person names it: a variable (or an element or field of one)
// and its registers, or an unnamed temporary shown by its expression's place.
struct NamedValue {
  std::string name;            // "L", "lights[1].color", "gl_FragColor"; empty for a temporary
  SourceLocation expression;   // where a temporary was computed
  Type type;                   // the leaf type: scalar, vector or matrix
  std::vector<Scalar> values;  // its registers, column-major for a matrix
  uint32_t first_register = kNoRegister;  // a variable's first register; kNoRegister for a temporary
  std::vector<ScalarKind> kinds;
  // Per register: 0 where the invocation has not yet written a variable of
  // its own, so the register holds a leftover; empty when all are its own.
  std::vector<uint8_t> assigned;
};

// What a register holds at `pc`: the innermost local in scope, else an
// interface variable or built-in. Returns false for a temporary.
bool name_register(const Program& program, uint32_t reg, uint32_t pc, std::string& name, Type& type,
                   uint32_t& first_register);

// The values a step wrote, grouped by variable in the order first written;
// `registers` is the lane's register file after the step.
std::vector<NamedValue> step_values(const Program& program, const TraceStep& step,
                                    const std::vector<Scalar>& registers, bool with_temporaries);

// A named variable's leaf values (e.g. gl_FragColor) from a register file.
NamedValue variable_value(const Program& program, const std::string& name, const Type& type, uint32_t first_register,
                          const std::vector<Scalar>& registers);

// The inline call chain of `call`, outermost first (main not included).
std::vector<uint32_t> call_chain(const Program& program, uint32_t call);

}  // namespace glint
