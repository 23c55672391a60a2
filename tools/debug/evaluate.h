// The debugger's expressions: which variables are in scope at a point of
// the recording, evaluating a GLSL expression over them with the same
// compiler and interpreter as the shader, and printing values gdb's way.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "interp/executor.h"
#include "tools/invocation/unread_inputs.h"
#include "tools/trace/trace_format.h"

namespace glint {

// The variables an expression may name at one point, with their registers
// in the debugged Program. Locals shadow interface variables.
struct Scope {
  std::vector<ScopeVariable> variables;
  std::vector<uint32_t> first_registers;
  BuiltinRegisters builtins;  // where the built-in inputs are in the lanes' registers
  std::string key;  // tells scopes apart, for the compiled-expression cache
};

// Locals and parameters of inline call `call` in scope at `pc`, then the
// file-scope globals, then uniforms, varyings and attributes the program reads.
Scope scope_at(const Program& program, uint32_t pc, uint32_t call);

// Adds the inputs the program does not hold (unread_inputs.h) whose value
// is known, as registers from `first_register` on, in the order
// append_unread_values lays them out. A name the scope has already wins.
void add_unread_inputs(Scope& scope, const std::vector<UnreadInput>& unread, uint32_t first_register);
// Appends lane `lane`'s values of those inputs to a register file.
void append_unread_values(std::vector<Scalar>& registers, const std::vector<UnreadInput>& unread, int lane);

// A value an expression names that is no register of the program: a value
// printed earlier ($1), or what a call of the shader's own function returned.
struct BoundValue {
  std::string name;
  Type type;
  std::vector<ScalarKind> kinds;
  std::vector<std::vector<Scalar>> lanes;  // one per lane of the evaluation, or one for all
  std::vector<uint8_t> assigned;  // per register: 0 where it holds no value of the invocation's; empty: all do
  const std::vector<Scalar>& lane(size_t k) const { return lanes[std::min(k, lanes.size() - 1)]; }
};

// Adds bound values to the scope as registers from `first_register` on, in
// the order append_bound_values lays them out.
void add_bound_values(Scope& scope, const std::vector<BoundValue>& values, uint32_t first_register);
void append_bound_values(std::vector<Scalar>& registers, const std::vector<BoundValue>& values, size_t lane);

// Text of a value of `type` laid out in registers from `values`: numbers
// and vectors as `glint trace` shows them, structs {a = 1, b = (0, 1)},
// arrays {1, 2, 3}. Where `assigned` (one flag per register, or null for
// all) is 0 the register holds no value of the invocation's own yet.
std::string format_value(const Type& type, const Scalar* values, const ScalarKind* kinds,
                         const uint8_t* assigned = nullptr, Digits digits = Digits::Six);

struct Evaluation {
  std::string error;  // the compiler's message; nothing else is set then
  bool unassigned = false;  // the error is that a variable it reads is not yet assigned
  Type type;
  std::vector<ScalarKind> kinds;
  std::vector<std::vector<Scalar>> lanes;  // the value in every lane that ran
  // Per result register of lane `marked_lane`: 0 where the value depends on
  // a register the invocation has not written yet; empty when none does.
  std::vector<uint8_t> assigned;
  int marked_lane = -1;
  bool ok() const { return error.empty(); }
  std::string text(size_t lane, Digits digits = Digits::Six) const {
    const bool marked = static_cast<int>(lane) == marked_lane && !assigned.empty();
    return format_value(type, lanes[lane].data(), kinds.data(), marked ? assigned.data() : nullptr, digits);
  }
};

class Evaluator {
 public:
  // Runs `expression` over lanes holding `lane_registers` (one register file
  // of the debugged Program per lane: 1 for a vertex, 4 for a fragment's
  // quad, so derivatives pair the same neighbours as in the draw).
  Evaluation evaluate(const std::string& expression, const Program& program, const Scope& scope,
                      const std::vector<const std::vector<Scalar>*>& lane_registers,
                      const ExecutionOptions& execution);
  // The compiler's message for `expression` over `scope`, or "" when it compiles.
  std::string check(const std::string& expression, Stage stage, const Scope& scope) {
    return compiled(expression, stage, scope).error;
  }
  // The scope's variables `expression` reads (empty when it does not compile).
  std::vector<size_t> variables_read(const std::string& expression, Stage stage, const Scope& scope);

 private:
  const CompiledExpression& compiled(const std::string& expression, Stage stage, const Scope& scope);
  // glslang runs once per expression and scope; a breakpoint condition then costs one run.
  std::map<std::string, std::unique_ptr<CompiledExpression>> cache_;
};

}  // namespace glint
