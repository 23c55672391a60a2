// Scopes, expression evaluation and value text for the debugger.
#include "tools/debug/evaluate.h"

#include <algorithm>

#include "tools/trace/trace_format.h"

namespace glint {

namespace {

Type element_of(const Type& type) {
  Type element = type;
  element.array_size = 0;
  return element;
}

void add(Scope& scope, const Variable& variable) {
  for (const ScopeVariable& existing : scope.variables) {
    if (existing.name == variable.name) return;  // shadowed by a local, or listed twice
  }
  scope.variables.push_back(ScopeVariable{variable.name, variable.type});
  scope.first_registers.push_back(variable.first_register);
  scope.key += variable.name + ':' + variable.type.glsl_name() + ';';
}

// A variable held after the program's own registers, from `next` on.
void add_next(Scope& scope, const std::string& name, const Type& type, uint32_t& next) {
  Variable variable;
  variable.name = name;
  variable.type = type;
  variable.first_register = next;
  add(scope, variable);
  next += type.register_count();
}

// A built-in variable both Programs may use, copied into the expression's lanes.
struct BuiltinPair {
  uint32_t from, to, count;
};

std::vector<BuiltinPair> builtin_pairs(const BuiltinRegisters& from, const BuiltinRegisters& to) {
  std::vector<BuiltinPair> pairs;
  const auto pair = [&](uint32_t source, uint32_t target, uint32_t count) {
    if (source != kNoRegister && target != kNoRegister) pairs.push_back(BuiltinPair{source, target, count});
  };
  pair(from.position, to.position, 4);
  pair(from.point_size, to.point_size, 1);
  pair(from.frag_coord, to.frag_coord, 4);
  pair(from.front_facing, to.front_facing, 1);
  pair(from.point_coord, to.point_coord, 2);
  pair(from.frag_color, to.frag_color, 4);
  return pairs;
}

}  // namespace

Scope scope_at(const Program& program, uint32_t pc, uint32_t call) {
  Scope scope;
  // The lowering gives a local its registers where it is first used, which
  // may come after the stop (`float w[3];` leaves no code), so every local
  // of the call is in scope, as gdb shows a whole function's locals. Of two
  // with one name, the latest begun before `pc` wins, else the first.
  std::vector<const LocalVariable*> locals;
  for (const LocalVariable& local : program.locals) {
    if (local.call != call || local.variable.first_register == kNoRegister) continue;
    locals.push_back(&local);
  }
  std::stable_sort(locals.begin(), locals.end(), [pc](const LocalVariable* a, const LocalVariable* b) {
    const bool a_begun = a->first_pc <= pc, b_begun = b->first_pc <= pc;
    if (a_begun != b_begun) return a_begun;
    return a_begun ? a->first_pc > b->first_pc : a->first_pc < b->first_pc;
  });
  scope.builtins = program.builtins;
  for (const LocalVariable* local : locals) add(scope, local->variable);
  for (const std::vector<Variable>* list :
       {&program.globals, &program.uniforms, &program.varyings, &program.attributes}) {
    for (const Variable& variable : *list) {
      if (variable.first_register != kNoRegister) add(scope, variable);
    }
  }
  return scope;
}

void add_unread_inputs(Scope& scope, const std::vector<UnreadInput>& unread, uint32_t first_register) {
  uint32_t next = first_register;
  for (const UnreadInput& input : unread) {
    if (!input.known()) continue;
    if (input.role == UnreadInput::Role::BuiltIn) {
      // Built-ins are not declared to the expression; their registers are copied across.
      if (input.name == "gl_FragCoord") scope.builtins.frag_coord = next;
      if (input.name == "gl_FrontFacing") scope.builtins.front_facing = next;
      if (input.name == "gl_PointCoord") scope.builtins.point_coord = next;
      next += input.type.register_count();
      continue;
    }
    add_next(scope, input.name, input.type, next);
  }
}

void append_unread_values(std::vector<Scalar>& registers, const std::vector<UnreadInput>& unread, int lane) {
  for (const UnreadInput& input : unread) {
    if (!input.known()) continue;
    const std::vector<Scalar>& values = input.lanes[std::min<size_t>(static_cast<size_t>(lane), input.lanes.size() - 1)];
    registers.insert(registers.end(), values.begin(), values.end());
  }
}

void add_bound_values(Scope& scope, const std::vector<BoundValue>& values, uint32_t first_register) {
  uint32_t next = first_register;
  for (const BoundValue& value : values) add_next(scope, value.name, value.type, next);
}

void append_bound_values(std::vector<Scalar>& registers, const std::vector<BoundValue>& values, size_t lane) {
  for (const BoundValue& value : values) {
    const std::vector<Scalar>& scalars = value.lane(lane);
    registers.insert(registers.end(), scalars.begin(), scalars.end());
  }
}

std::string format_value(const Type& type, const Scalar* values, const ScalarKind* kinds, const uint8_t* assigned,
                         Digits digits) {
  const auto at = [&](uint32_t offset) { return assigned != nullptr ? assigned + offset : nullptr; };
  if (type.is_array()) {
    const Type element = element_of(type);
    const uint32_t size = element.register_count();
    std::string text = "{";
    for (uint32_t i = 0; i < type.array_size; ++i) {
      if (i > 0) text += ", ";
      text += format_value(element, values + i * size, kinds + i * size, at(i * size), digits);
    }
    return text + "}";
  }
  if (type.base == Type::Base::Struct) {
    std::string text = "{";
    uint32_t offset = 0;
    for (size_t i = 0; i < type.fields.size(); ++i) {
      if (i > 0) text += ", ";
      text += type.fields[i].name + " = " +
              format_value(type.fields[i].type, values + offset, kinds + offset, at(offset), digits);
      offset += type.fields[i].type.register_count();
    }
    return text + "}";
  }
  NamedValue leaf;
  leaf.type = type;
  const uint32_t count = std::max<uint32_t>(1, type.register_count());
  leaf.values.assign(values, values + count);
  leaf.kinds.assign(kinds, kinds + count);
  if (assigned != nullptr && std::find(assigned, assigned + count, 0) != assigned + count) {
    leaf.assigned.assign(assigned, assigned + count);
  }
  return value_text(leaf, digits);
}

const CompiledExpression& Evaluator::compiled(const std::string& expression, Stage stage, const Scope& scope) {
  const std::string key = std::string(stage_name(stage)) + '\n' + scope.key + '\n' + expression;
  auto found = cache_.find(key);
  if (found != cache_.end()) return *found->second;
  if (cache_.size() >= 512) cache_.clear();  // bounded: a long session must not grow without end
  auto compiled = std::make_unique<CompiledExpression>(compile_expression(expression, stage, scope.variables));
  return *cache_.emplace(key, std::move(compiled)).first->second;
}

std::vector<size_t> Evaluator::variables_read(const std::string& expression, Stage stage, const Scope& scope) {
  std::vector<size_t> read;
  const CompiledExpression& expression_program = compiled(expression, stage, scope);
  if (!expression_program.ok()) return read;
  for (const Variable& uniform : expression_program.program.uniforms) {
    if (uniform.first_register == kNoRegister) continue;
    for (size_t i = 0; i < scope.variables.size(); ++i) {
      if (scope.variables[i].name == uniform.name) read.push_back(i);
    }
  }
  return read;
}

Evaluation Evaluator::evaluate(const std::string& expression, const Program& program, const Scope& scope,
                               const std::vector<const std::vector<Scalar>*>& lane_registers,
                               const ExecutionOptions& execution) {
  Evaluation evaluation;
  const CompiledExpression& expression_program = compiled(expression, program.stage, scope);
  if (!expression_program.ok()) {
    evaluation.error = expression_program.error;
    return evaluation;
  }
  const Program& evaluated = expression_program.program;
  Executor executor(evaluated);
  const std::vector<BuiltinPair> builtins = builtin_pairs(scope.builtins, evaluated.builtins);
  for (size_t lane = 0; lane < lane_registers.size(); ++lane) {
    const std::vector<Scalar>& registers = *lane_registers[lane];
    const auto copy = [&](uint32_t from, uint32_t to, uint32_t count) {
      for (uint32_t k = 0; k < count; ++k) {
        if (from + k < registers.size() && to + k < evaluated.register_count()) {
          executor.lanes(to + k)[lane] = registers[from + k];
        }
      }
    };
    for (const Variable& uniform : evaluated.uniforms) {
      if (uniform.first_register == kNoRegister) continue;
      for (size_t i = 0; i < scope.variables.size(); ++i) {
        if (scope.variables[i].name == uniform.name) {
          copy(scope.first_registers[i], uniform.first_register, uniform.type.register_count());
        }
      }
    }
    for (const BuiltinPair& builtin : builtins) copy(builtin.from, builtin.to, builtin.count);
  }
  const LaneMask present = first_lanes(static_cast<int>(lane_registers.size()));
  ExecutionOptions options = execution;
  options.step_budget = std::min<uint64_t>(options.step_budget, 1'000'000);
  const ExecutionError error = executor.run(present, options);
  if (error.failed()) {
    evaluation.error = error.message;
    return evaluation;
  }
  evaluation.type = expression_program.type;
  for (uint32_t reg : expression_program.result_registers) evaluation.kinds.push_back(evaluated.register_kinds[reg]);
  for (size_t lane = 0; lane < lane_registers.size(); ++lane) {
    std::vector<Scalar> values;
    for (uint32_t reg : expression_program.result_registers) values.push_back(executor.lanes(reg)[lane]);
    evaluation.lanes.push_back(std::move(values));
  }
  return evaluation;
}

}  // namespace glint
