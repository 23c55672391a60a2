#include "tools/debug/function_call.h"

#include <algorithm>

namespace glint {

namespace {

// float, int, bool, their vectors and the matrices, by their GLSL names.
bool basic_type(const std::string& spelled, Type& type) {
  type = Type{};
  const std::pair<const char*, Type::Base> scalars[] = {
      {"float", Type::Base::Float}, {"int", Type::Base::Int}, {"bool", Type::Base::Bool}};
  for (const auto& [name, base] : scalars) {
    if (spelled == name) {
      type.base = base;
      return true;
    }
  }
  const std::pair<const char*, Type::Base> vectors[] = {
      {"vec", Type::Base::Float}, {"ivec", Type::Base::Int}, {"bvec", Type::Base::Bool}};
  for (const auto& [prefix, base] : vectors) {
    const std::string stem = prefix;
    if (spelled.size() == stem.size() + 1 && spelled.rfind(stem, 0) == 0 && spelled.back() >= '2' && spelled.back() <= '4') {
      type.base = base;
      type.vector_size = static_cast<uint8_t>(spelled.back() - '0');
      return true;
    }
  }
  if (spelled.size() == 4 && spelled.rfind("mat", 0) == 0 && spelled[3] >= '2' && spelled[3] <= '4') {
    type.base = Type::Base::Float;
    type.vector_size = static_cast<uint8_t>(spelled[3] - '0');
    type.matrix_columns = type.vector_size;
    return true;
  }
  return false;
}

bool find_struct(const Type& type, const std::string& name, Type& found) {
  if (type.base != Type::Base::Struct) return false;
  if (type.struct_name == name) {
    found = type;
    found.array_size = 0;
    return true;
  }
  for (const Type::Field& field : type.fields) {
    if (find_struct(field.type, name, found)) return true;
  }
  return false;
}

// The type a definition spells, a struct's from a variable of the program that holds one.
bool type_named(const Program& program, const std::string& spelled, Type& type) {
  if (spelled == "void") {
    type = Type{};
    return true;
  }
  if (basic_type(spelled, type)) return true;
  for (const LocalVariable& local : program.locals) {
    if (find_struct(local.variable.type, spelled, type)) return true;
  }
  for (const std::vector<Variable>* list : {&program.globals, &program.uniforms, &program.varyings}) {
    for (const Variable& variable : *list) {
      if (find_struct(variable.type, spelled, type)) return true;
    }
  }
  return false;
}

bool same_parameters(const FunctionDefinition& definition, const std::vector<Variable>& parameters) {
  if (definition.parameters.size() != parameters.size()) return false;
  for (size_t i = 0; i < parameters.size(); ++i) {
    if (definition.parameters[i].type != parameters[i].type.glsl_name()) return false;
  }
  return true;
}

}  // namespace

std::vector<ShaderFunction> shader_functions(const Program& program, const std::vector<FunctionDefinition>& definitions) {
  std::vector<ShaderFunction> functions;
  std::vector<std::string> seen;
  for (uint32_t call = 1; call < program.calls.size(); ++call) {
    const InlineCall& inline_call = program.calls[call];
    if (std::find(seen.begin(), seen.end(), inline_call.function) != seen.end()) continue;
    ShaderFunction function;
    function.name = inline_call.display_name;
    function.call = call;
    bool found_begin = false;
    int nesting = 0;
    for (uint32_t pc = 0; pc < program.code.size(); ++pc) {
      const Instruction& instruction = program.code[pc];
      if (!found_begin) {
        if (instruction.op == Op::CallBegin && static_cast<uint32_t>(instruction.imm) == call) {
          found_begin = true;
          function.begin_pc = pc;
        }
        continue;
      }
      if (instruction.op == Op::CallBegin) ++nesting;
      if (instruction.op == Op::CallEnd && nesting-- == 0) {
        function.end_pc = pc;
        break;
      }
    }
    // The lowering may drop a call whose value nobody uses; another call of the function may remain.
    if (!found_begin || function.end_pc == 0) continue;
    for (const LocalVariable& local : program.locals) {
      if (local.call == call && local.is_parameter) function.parameters.push_back(local.variable);
    }
    const FunctionDefinition* definition = nullptr;
    for (const FunctionDefinition& candidate : definitions) {
      if (candidate.name == function.name && same_parameters(candidate, function.parameters)) definition = &candidate;
    }
    if (definition == nullptr || !type_named(program, definition->return_type, function.return_type)) continue;
    function.signature = definition->signature();
    for (uint32_t pc = function.begin_pc; pc <= function.end_pc; ++pc) {
      if (op_group(program.code[pc].op) == OpGroup::Derivative) function.uses_derivatives = true;
    }
    // `return e;` moves e into the call's result registers right before its Return.
    const uint32_t count = function.return_type.register_count();
    nesting = 0;
    for (uint32_t pc = function.begin_pc + 1; pc < function.end_pc && count > 0; ++pc) {
      const Op op = program.code[pc].op;
      if (op == Op::CallBegin) ++nesting;
      if (op == Op::CallEnd) --nesting;
      if (op != Op::Return || nesting != 0 || pc < function.begin_pc + count) continue;
      bool moves = true;
      for (uint32_t k = 0; k < count; ++k) moves = moves && program.code[pc - count + k].op == Op::Move;
      if (!moves) continue;
      for (uint32_t k = 0; k < count; ++k) function.return_registers.push_back(program.code[pc - count + k].dst);
      break;
    }
    if (count > 0 && function.return_registers.size() != count) continue;
    seen.push_back(inline_call.function);
    functions.push_back(std::move(function));
  }
  return functions;
}

bool reads_before_writing(const Program& program, const ShaderFunction& function, uint32_t first, uint32_t count) {
  const auto within = [&](uint32_t reg) { return reg != kNoRegister && reg >= first && reg < first + count; };
  for (uint32_t pc = function.begin_pc; pc <= function.end_pc; ++pc) {
    const Instruction& instruction = program.code[pc];
    const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
    for (int k = 0; k < op_source_count(instruction.op) && k < 4; ++k) {
      if (within(sources[k])) return true;
    }
    if (op_writes(instruction.op) != OpWrites::None && within(instruction.dst)) return false;
  }
  return false;
}

FunctionResult run_function(const Program& program, const ShaderFunction& function,
                            const std::vector<std::vector<Scalar>>& lanes,
                            const std::vector<std::vector<std::vector<Scalar>>>& arguments,
                            const ExecutionOptions& execution) {
  FunctionResult result;
  // The program's code with all but the inlined call left out, and the
  // call's copies of its caller's arguments too: the parameters get ours.
  Program body = program;
  const auto is_parameter = [&](uint32_t reg) {
    for (const Variable& parameter : function.parameters) {
      if (reg >= parameter.first_register && reg < parameter.first_register + parameter.type.register_count()) return true;
    }
    return false;
  };
  uint32_t first_of_body = function.begin_pc + 1;
  while (first_of_body < function.end_pc && body.code[first_of_body].op == Op::Move &&
         is_parameter(body.code[first_of_body].dst)) {
    ++first_of_body;
  }
  for (uint32_t pc = 0; pc < body.code.size(); ++pc) {
    if (pc == function.begin_pc || (pc >= first_of_body && pc <= function.end_pc)) continue;
    body.code[pc].op = Op::Nop;
    body.code[pc].dst = body.code[pc].a = body.code[pc].b = body.code[pc].c = body.code[pc].d = kNoRegister;
  }
  Executor executor(body);
  const int count = static_cast<int>(lanes.size());
  // A fragment runs in its quad, so that derivatives have their neighbours; one lane stands for all four.
  const int run_lanes = program.stage == Stage::Fragment ? std::max(count, 4) : count;
  for (int lane = 0; lane < run_lanes; ++lane) {
    const size_t from = static_cast<size_t>(std::min(lane, count - 1));
    const std::vector<Scalar>& registers = lanes[from];
    for (uint32_t reg = 0; reg < program.register_count() && reg < registers.size(); ++reg) {
      executor.lanes(reg)[lane] = registers[reg];
    }
    for (size_t i = 0; i < function.parameters.size(); ++i) {
      const std::vector<Scalar>& value = arguments[i][from];
      for (uint32_t k = 0; k < value.size(); ++k) executor.lanes(function.parameters[i].first_register + k)[lane] = value[k];
    }
  }
  ExecutionOptions options = execution;
  options.step_budget = std::min<uint64_t>(options.step_budget, 1'000'000);
  const ExecutionError error = executor.run(first_lanes(run_lanes), options);
  if (error.failed()) {
    result.error = "'" + function.name + "' did not return: " + error.message + ".";
    return result;
  }
  if ((executor.discarded() & first_lanes(count)) != 0) {
    uint32_t line = 0;
    for (uint32_t pc = function.begin_pc; pc <= function.end_pc && line == 0; ++pc) {
      if (program.code[pc].op == Op::Discard && program.code[pc].location < program.locations.size()) {
        line = program.locations[program.code[pc].location].line;
      }
    }
    result.error = "'" + function.name + "' discards the fragment" + (line != 0 ? " (line " + std::to_string(line) + ")" : "") +
                   ", so it returns no value.";
    return result;
  }
  for (uint32_t reg : function.return_registers) result.kinds.push_back(program.register_kinds[reg]);
  for (int lane = 0; lane < count; ++lane) {
    std::vector<Scalar> value;
    for (uint32_t reg : function.return_registers) value.push_back(executor.lanes(reg)[lane]);
    result.lanes.push_back(std::move(value));
  }
  return result;
}

}  // namespace glint
