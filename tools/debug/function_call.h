// Calling the shader's own functions from the debugger's expressions. The
// IR inlines a function at every call (interp/program.h), so the code of
// one inlined call is the function's compiled code: it runs here on the
// arguments given, over the invocation's registers as they stand.
#pragma once

#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "interp/executor.h"

namespace glint {

// One of the shader's functions as main calls it (each overload once).
struct ShaderFunction {
  std::string name;       // "lambert"
  std::string signature;  // "float lambert(vec3 N, vec3 L)", as declared
  uint32_t call = 0;      // an inlined call of it, whose code is run
  uint32_t begin_pc = 0, end_pc = 0;  // its CallBegin and CallEnd
  std::vector<Variable> parameters;   // in order, with their registers in that call
  Type return_type;                   // Base::Void for a void function
  std::vector<uint32_t> return_registers;
  bool uses_derivatives = false;      // dFdx, dFdy or fwidth: it needs the whole quad
};

// The functions `program` inlines, described by their `definitions`.
std::vector<ShaderFunction> shader_functions(const Program& program, const std::vector<FunctionDefinition>& definitions);

// Whether the function's code reads a register of [first, first + count)
// before writing it: its value then comes from before the call.
bool reads_before_writing(const Program& program, const ShaderFunction& function, uint32_t first, uint32_t count);

struct FunctionResult {
  std::string error;  // why it gave no value; nothing else is set then
  std::vector<ScalarKind> kinds;
  std::vector<std::vector<Scalar>> lanes;  // the return value in each lane
};

// Runs `function` once per register file in `lanes` (one per lane, as the
// draw laid them out), with `arguments[i][lane]` as its i-th parameter.
FunctionResult run_function(const Program& program, const ShaderFunction& function,
                            const std::vector<std::vector<Scalar>>& lanes,
                            const std::vector<std::vector<std::vector<Scalar>>>& arguments,
                            const ExecutionOptions& execution);

}  // namespace glint
