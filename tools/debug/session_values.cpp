// The session's expressions: evaluating them where execution stands (with
// the value history, the shader's own functions and its file-scope
// constants), and printing them.
#include <algorithm>
#include <tuple>

#include "tools/debug/session.h"
#include "tools/trace/trace_format.h"

namespace glint {

namespace {

bool mentions_derivatives(const std::string& expression) {
  return expression.find("dFd") != std::string::npos || expression.find("fwidth") != std::string::npos;
}

std::string types_text(const std::vector<Evaluation>& arguments) {
  std::string text;
  for (size_t i = 0; i < arguments.size(); ++i) text += (i ? ", " : "") + arguments[i].type.glsl_name();
  return text;
}

}  // namespace

const ShaderFacts& Session::facts() {
  const Recording& recording = current().recording;
  auto found = facts_.find(recording.program);
  if (found != facts_.end()) return found->second;
  ShaderFacts facts;
  // sources_of lists a material's vertex shader, then its fragment shader.
  const size_t index = recording.stage == Stage::Vertex ? 0 : 1;
  if (index < recording.sources.size() && recording.sources[index] != nullptr) {
    const ShaderSource& source = *recording.sources[index];
    facts.definitions = list_functions(source, recording.stage, recording.material).functions;
    facts.functions = shader_functions(*recording.program, facts.definitions);
    facts.constants = file_constants(source.text);
  }
  return facts_.emplace(recording.program, std::move(facts)).first->second;
}

const ShaderFunction* Session::function_of_call(uint32_t call) {
  const Program& shader = program();
  if (call == 0 || call >= shader.calls.size()) return nullptr;
  for (const ShaderFunction& function : functions()) {
    if (shader.calls[function.call].function == shader.calls[call].function) return &function;
  }
  return nullptr;
}

Evaluation Session::evaluate(const std::string& expression, bool whole_quad) {
  return evaluate_in(expression, pc_at(current().position), call_at(current().position), whole_quad);
}

Evaluation Session::evaluate_in(const std::string& expression, uint32_t pc, uint32_t call, bool whole_quad) {
  Invocation& invocation = current();
  const Recording& recording = invocation.recording;
  Scope scope = scope_at(program(), pc, call);
  const uint32_t own_registers = program().register_count();
  add_unread_inputs(scope, recording.unread, own_registers);
  uint32_t next_register = own_registers;
  for (const UnreadInput& input : recording.unread) {
    if (input.known()) next_register += input.type.register_count();
  }

  // Only derivatives look at the neighbours (in the expression, or in a
  // function of the shader's it calls); rebuilding their registers is skipped otherwise.
  bool neighbours = whole_quad || mentions_derivatives(expression);
  for (const std::string& name : expression_names(expression)) {
    for (const ShaderFunction& function : functions()) neighbours = neighbours || (function.name == name && function.uses_derivatives);
  }
  std::vector<std::vector<Scalar>> lanes =
      neighbours ? quad_registers() : std::vector<std::vector<Scalar>>{invocation.registers};

  Evaluation failed;
  std::string text = expression;
  std::vector<BoundValue> bound;
  if (!bind_calls(text, pc, call, lanes, neighbours, bound, failed.error)) return failed;
  if (!history_.bind(text, bound, failed.error)) return failed;
  // A constant is folded into the code, so its initializer stands for it (GLSL ES 1.00 §4.3.2: a constant expression).
  text = substitute_constants(text, facts().constants, [&](const std::string& name) {
    return std::any_of(scope.variables.begin(), scope.variables.end(),
                       [&](const ScopeVariable& variable) { return variable.name == name; });
  });
  add_bound_values(scope, bound, next_register);

  // A variable the invocation has not assigned holds another pixel's leftover, not a value of its own.
  std::vector<std::pair<uint32_t, ScalarKind>> unwritten;  // registers of partly assigned values the expression reads
  std::string partly;                                       // the first such value
  uint32_t bound_register = next_register;
  for (const BoundValue& value : bound) {
    for (size_t k = 0; k < value.assigned.size(); ++k) {
      if (value.assigned[k] == 0) unwritten.emplace_back(bound_register + static_cast<uint32_t>(k), value.kinds[k]);
    }
    if (!value.assigned.empty() && partly.empty()) partly = "the value history's " + value.name.substr(12);
    bound_register += value.type.register_count();
  }
  std::vector<std::tuple<std::string, uint32_t, uint32_t>> read;  // name, first register, count
  for (size_t index : evaluator_.variables_read(text, program().stage, scope)) {
    read.emplace_back(scope.variables[index].name, scope.first_registers[index],
                      std::max<uint32_t>(1, scope.variables[index].type.register_count()));
  }
  // The built-in outputs are the shader's own variables too (the expression reads them as built-ins).
  const BuiltinRegisters& builtins = program().builtins;
  for (const std::string& name : expression_names(text)) {
    if (name == "gl_FragColor" && builtins.frag_color != kNoRegister) read.emplace_back(name, builtins.frag_color, 4);
    if (name == "gl_FragData" && builtins.frag_data != kNoRegister) {
      read.emplace_back(name, builtins.frag_data, 4 * builtins.frag_data_count);
    }
    if (name == "gl_Position" && builtins.position != kNoRegister) read.emplace_back(name, builtins.position, 4);
    if (name == "gl_PointSize" && builtins.point_size != kNoRegister) read.emplace_back(name, builtins.point_size, 1);
  }
  for (const auto& [name, first, count] : read) {
    if (first >= own_registers) continue;
    std::vector<uint32_t> missing;
    for (uint32_t k = 0; k < count; ++k) {
      if (!invocation.assignments.assigned(first + k)) missing.push_back(first + k);
    }
    if (missing.empty()) continue;
    if (missing.size() < count) {
      if (partly.empty()) partly = "'" + name + "'";
      for (uint32_t reg : missing) unwritten.emplace_back(reg, program().register_kinds[reg]);
      continue;
    }
    Evaluation unassigned;
    unassigned.unassigned = true;
    unassigned.error = "'" + name + "' has not been assigned yet at this point" + first_assignment_text(first, count) + ".";
    return unassigned;
  }

  for (size_t lane = 0; lane < lanes.size(); ++lane) {
    const size_t quad_lane = lanes.size() == 1 ? static_cast<size_t>(evaluation_lane()) : lane;
    append_unread_values(lanes[lane], recording.unread, static_cast<int>(quad_lane));
    append_bound_values(lanes[lane], bound, quad_lane);
  }
  std::vector<const std::vector<Scalar>*> pointers;
  for (const std::vector<Scalar>& lane : lanes) pointers.push_back(&lane);
  // A fragment's lane is evaluated where it sits in its quad; a vertex alone.
  if (lanes.size() == 1 && recording.stage == Stage::Fragment) {
    while (pointers.size() < kQuadLanes) pointers.push_back(&lanes[0]);
  }
  Evaluation evaluation = unwritten.empty()
                              ? evaluator_.evaluate(text, program(), scope, pointers, recording.execution)
                              : evaluate_partly_assigned(text, scope, lanes, unwritten, partly);
  // glslang sees the scope as uniforms; what the student wrote is an assignment in an expression.
  if (evaluation.error.find("can't modify a uniform") != std::string::npos) {
    evaluation.error = "print and display only read values: 'set var NAME = EXPR' (or 'print NAME = EXPR') changes "
                       "a variable, and ++, -- and assignments inside an expression are not run.";
  }
  // A name glint did not compute for this invocation is not unknown to the shader: say why it has no value.
  for (const UnreadInput& input : recording.unread) {
    if (!input.known() && evaluation.error.find("'" + input.name + "' : undeclared identifier") != std::string::npos) {
      evaluation.error = "'" + input.name + "' has no value here: " + input.note + ".";
    }
  }
  return evaluation;
}

Evaluation Session::evaluate_partly_assigned(const std::string& expression, const Scope& scope,
                                             std::vector<std::vector<Scalar>> lanes,
                                             const std::vector<std::pair<uint32_t, ScalarKind>>& unwritten,
                                             const std::string& variable) {
  // The parts not written yet are given values far apart; a result that
  // comes out the same for all of them does not depend on those parts.
  const Recording& recording = current().recording;
  const size_t debugged = lanes.size() == 1 ? 0 : static_cast<size_t>(evaluation_lane());
  const float floats[] = {-3.0e38f, 3.0e38f, 0.5f};
  const int32_t ints[] = {-2147483647, 2147483647, 3};
  std::vector<Evaluation> runs;
  for (int pattern = 0; pattern < 3; ++pattern) {
    for (const auto& [reg, kind] : unwritten) {
      Scalar& slot = lanes[debugged][reg];
      switch (kind) {
        case ScalarKind::Float: slot.f = floats[pattern]; break;
        case ScalarKind::Int: slot.i = ints[pattern]; break;
        case ScalarKind::Bool: slot.i = pattern & 1; break;
      }
    }
    std::vector<const std::vector<Scalar>*> pointers;
    for (const std::vector<Scalar>& lane : lanes) pointers.push_back(&lane);
    if (lanes.size() == 1 && recording.stage == Stage::Fragment) {
      while (pointers.size() < kQuadLanes) pointers.push_back(&lanes[0]);
    }
    runs.push_back(evaluator_.evaluate(expression, program(), scope, pointers, recording.execution));
    if (!runs.back().ok()) return runs.back();
  }
  Evaluation evaluation = runs[0];
  const size_t lane = static_cast<size_t>(evaluation_lane());
  evaluation.marked_lane = static_cast<int>(lane);
  evaluation.assigned.assign(evaluation.kinds.size(), 1);
  bool any = false;
  for (size_t k = 0; k < evaluation.kinds.size(); ++k) {
    for (const Evaluation& run : runs) {
      if (run.lanes[lane][k].u != evaluation.lanes[lane][k].u) evaluation.assigned[k] = 0;
    }
    any = any || evaluation.assigned[k] != 0;
  }
  if (!any) {
    Evaluation unassigned;
    unassigned.unassigned = true;
    unassigned.error = variable + " is only partly assigned at this point, and the value needs a part not written yet" +
                       first_write_text([&](uint32_t reg) {
                         return std::any_of(unwritten.begin(), unwritten.end(),
                                            [&](const std::pair<uint32_t, ScalarKind>& part) { return part.first == reg; });
                       }) +
                       ".";
    return unassigned;
  }
  if (std::find(evaluation.assigned.begin(), evaluation.assigned.end(), 0) == evaluation.assigned.end()) {
    evaluation.assigned.clear();
  }
  return evaluation;
}

bool Session::bind_calls(std::string& expression, uint32_t pc, uint32_t call,
                         const std::vector<std::vector<Scalar>>& lanes, bool neighbours,
                         std::vector<BoundValue>& bound, std::string& error) {
  const ShaderFacts& known = facts();
  const auto is_function = [&](const std::string& name) {
    return std::any_of(known.definitions.begin(), known.definitions.end(),
                       [&](const FunctionDefinition& definition) { return definition.name == name; });
  };
  const std::vector<CallText> calls = find_calls(expression, is_function);
  if (calls.empty()) return true;
  std::string rewritten;
  size_t copied = 0;
  for (const CallText& text : calls) {
    std::vector<Evaluation> arguments;
    for (const std::string& argument : text.arguments) {
      arguments.push_back(evaluate_in(argument, pc, call, neighbours));
      if (!arguments.back().ok()) {
        error = arguments.back().error;
        return false;
      }
      if (!arguments.back().assigned.empty()) {
        error = "'" + argument + "' is only partly assigned at this point, so '" + text.name + "' cannot be given it.";
        return false;
      }
    }
    std::vector<const ShaderFunction*> named;
    for (const ShaderFunction& function : known.functions) {
      if (function.name == text.name) named.push_back(&function);
    }
    if (named.empty()) {
      error = text.name == "main"
                  ? "'main' is the shader itself, not a function print can call: 'run' runs it, 'start' stops at its "
                    "first line."
                  : "'" + text.name + "' is never called by the shader, so the compiled shader has no code of it to run.";
      return false;
    }
    const ShaderFunction* chosen = nullptr;
    for (const ShaderFunction* function : named) {
      if (function->parameters.size() != arguments.size() || chosen != nullptr) continue;
      bool same = true;
      for (size_t i = 0; i < arguments.size(); ++i) {
        same = same && function->parameters[i].type.glsl_name() == arguments[i].type.glsl_name();
      }
      if (same) chosen = function;
    }
    if (chosen == nullptr) {
      error = "no '" + text.name + "' takes (" + types_text(arguments) + "); the shader has ";
      for (size_t i = 0; i < named.size(); ++i) error += (i ? " and " : "") + named[i]->signature;
      error += ".";
      return false;
    }
    if (chosen->return_type.base == Type::Base::Void) {
      error = "'" + text.name + "' returns nothing (void), so it has no value to show.";
      return false;
    }
    for (const Variable& global : program().globals) {
      const uint32_t count = global.type.register_count();
      if (!reads_before_writing(program(), *chosen, global.first_register, count) ||
          current().assignments.assigned(global.first_register, count)) {
        continue;
      }
      error = "'" + text.name + "' reads '" + global.name + "', which has not been assigned yet at this point" +
              first_assignment_text(global.first_register, count) + ".";
      return false;
    }
    // Each lane's argument from the evaluation's lane of that register file.
    std::vector<std::vector<std::vector<Scalar>>> values(arguments.size());
    for (size_t i = 0; i < arguments.size(); ++i) {
      for (size_t lane = 0; lane < lanes.size(); ++lane) {
        const size_t from = lanes.size() == 1 ? static_cast<size_t>(evaluation_lane()) : lane;
        values[i].push_back(arguments[i].lanes[std::min(from, arguments[i].lanes.size() - 1)]);
      }
    }
    const FunctionResult result = run_function(program(), *chosen, lanes, values, current().recording.execution);
    if (!result.error.empty()) {
      error = result.error;
      return false;
    }
    BoundValue value;
    value.name = "glint_call_" + std::to_string(bound.size() + 1);
    value.type = chosen->return_type;
    value.kinds = result.kinds;
    value.lanes = result.lanes;
    bound.push_back(value);
    rewritten += expression.substr(copied, text.begin - copied) + value.name;
    copied = text.end;
  }
  expression = rewritten + expression.substr(copied);
  return true;
}

int Session::remember(const Evaluation& value) {
  return history_.add(value, std::min(static_cast<size_t>(evaluation_lane()), value.lanes.size() - 1));
}

void Session::print(const std::string& expression) {
  AssignmentText assignment;
  std::string shown = expression;
  if (split_assignment(expression, assignment)) {
    if (!assign(assignment)) return;
    shown = assignment.target;
  }
  const Evaluation value = evaluate(shown);
  if (!value.ok()) {
    out_ << value.error << "\n";
    return;
  }
  out_ << "$" << remember(value) << " = " << value.text(static_cast<size_t>(evaluation_lane())) << "\n";
}

}  // namespace glint
