// Variables: the shader's interface (uniforms, attributes, varyings), the
// built-in gl_* variables, globals and their initializers, and locals, each
// given registers the first time reachable code refers to it.
#include <cctype>
#include <set>

#include "frontend/diagnostics.h"
#include "frontend/lowering.h"

namespace glint {

namespace {

bool is_word_character(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// The 1-based line and column of the declaration of interface variable
// `name` in `text`, or {0, 0}. glslang keeps no declaration location for
// globals in its linker objects, so the text is searched: the first whole
// word `name` that follows a storage qualifier in the same declaration
// (nothing of ; { } ( ) between them), outside comments.
std::pair<uint32_t, uint32_t> find_declaration(const std::string& text, const std::string& name) {
  static const std::set<std::string> qualifiers = {"uniform", "attribute", "varying", "in", "out"};
  const std::string clean = blank_comments(text);
  bool qualified = false;  // a qualifier was seen since the last ; { } ( or )
  uint32_t line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < clean.size();) {
    const char c = clean[i];
    if (!is_word_character(c)) {
      if (c == ';' || c == '{' || c == '}' || c == '(' || c == ')') qualified = false;
      if (c == '\n') {
        ++line;
        line_start = i + 1;
      }
      ++i;
      continue;
    }
    size_t end = i;
    while (end < clean.size() && is_word_character(clean[end])) ++end;
    const size_t length = end - i;
    if (qualified && length == name.size() && clean.compare(i, length, name) == 0) {
      return {line, static_cast<uint32_t>(i - line_start + 1)};
    }
    if (!qualified && qualifiers.count(clean.substr(i, length)) != 0) qualified = true;
    i = end;
  }
  return {0, 0};
}

// Marks every function a function calls and every symbol it names.
class ReachabilityCollector : public glslang::TIntermTraverser {
 public:
  std::set<long long>* symbols = nullptr;
  std::vector<std::string> calls;

  void visitSymbol(glslang::TIntermSymbol* symbol) override { symbols->insert(symbol->getId()); }
  bool visitAggregate(glslang::TVisit, glslang::TIntermAggregate* node) override {
    if (node->getOp() == glslang::EOpFunctionCall) calls.push_back(node->getName().c_str());
    return true;
  }
};

}  // namespace

void Lowerer::collect_globals() {
  glslang::TIntermAggregate* root = input_.intermediate->getTreeRoot()->getAsAggregate();
  for (TIntermNode* child : root->getSequence()) {
    glslang::TIntermAggregate* aggregate = child->getAsAggregate();
    if (aggregate == nullptr || aggregate->getOp() != glslang::EOpLinkerObjects) continue;
    for (TIntermNode* object : aggregate->getSequence()) {
      glslang::TIntermSymbol* symbol = object->getAsSymbolNode();
      if (symbol == nullptr || symbol->getQualifier().builtIn != glslang::EbvNone) continue;
      GlobalVariable global;
      global.symbol = symbol;
      const glslang::TQualifier& qualifier = symbol->getQualifier();
      bool vertex = input_.stage == Stage::Vertex;
      switch (qualifier.storage) {
        case glslang::EvqUniform: global.role = GlobalVariable::Role::Uniform; break;
        case glslang::EvqVaryingIn:
          global.role = vertex ? GlobalVariable::Role::Attribute : GlobalVariable::Role::Varying;
          break;
        case glslang::EvqVaryingOut:
          global.role = vertex ? GlobalVariable::Role::Varying : GlobalVariable::Role::Output;
          break;
        case glslang::EvqGlobal: global.role = GlobalVariable::Role::Global; break;
        case glslang::EvqConst: global.role = GlobalVariable::Role::Constant; break;
        default:
          fail("the global '" + std::string(symbol->getName().c_str()) + "' has a storage qualifier glint does not support",
               symbol);
      }
      global.variable.name = symbol->getName().c_str();
      global.variable.type = glint_type(symbol->getType(), symbol->getLoc());
      global.variable.precision = glint_precision(symbol->getType());
      auto [line, column] = find_declaration(input_.source->text, global.variable.name);
      if (line != 0) {
        global.variable.declared.line = line + input_.source->first_line - 1;
        global.variable.declared.column = line == 1 ? column + input_.source->first_column - 1 : column;
      } else if (!input_.prelude.empty()) {
        auto [prelude_line, prelude_column] = find_declaration(input_.prelude, global.variable.name);
        if (prelude_line != 0) {
          global.variable.from_prelude = true;
          global.variable.declared = SourceLocation{1, prelude_line, prelude_column, 0};
        }
      }
      global_index_[symbol->getId()] = globals_.size();
      globals_.push_back(global);
    }
  }
  // A global's initializer is an assignment at file scope; it runs at the start of main.
  for (TIntermNode* child : root->getSequence()) {
    std::vector<TIntermNode*> nodes{child};
    glslang::TIntermAggregate* aggregate = child->getAsAggregate();
    if (aggregate != nullptr) {
      if (aggregate->getOp() != glslang::EOpSequence) continue;
      nodes.assign(aggregate->getSequence().begin(), aggregate->getSequence().end());
    }
    for (TIntermNode* node : nodes) {
      glslang::TIntermBinary* assignment = node->getAsBinaryNode();
      glslang::TIntermSymbol* target =
          assignment != nullptr && assignment->getOp() == glslang::EOpAssign ? assignment->getLeft()->getAsSymbolNode()
                                                                              : nullptr;
      if (target == nullptr || global_index_.count(target->getId()) == 0) {
        fail("unsupported code at file scope", node);
      }
      globals_[global_index_[target->getId()]].initializer = assignment->getRight();
    }
  }
}

void Lowerer::collect_reachable(const std::string& function) {
  std::vector<std::string> pending{function};
  std::set<size_t> initializers_seen;
  for (;;) {
    while (!pending.empty()) {
      std::string name = pending.back();
      pending.pop_back();
      if (!reachable_.insert(name).second) continue;
      auto found = functions_.find(name);
      if (found == functions_.end()) continue;  // glslang's link step reports missing bodies.
      ReachabilityCollector collector;
      collector.symbols = &referenced_ids_;
      found->second->traverse(&collector);
      pending.insert(pending.end(), collector.calls.begin(), collector.calls.end());
    }
    // Initializers of the globals that are used may use further globals and functions.
    bool changed = false;
    for (size_t i = 0; i < globals_.size(); ++i) {
      const GlobalVariable& global = globals_[i];
      if (global.initializer == nullptr || referenced_ids_.count(global.symbol->getId()) == 0 ||
          !initializers_seen.insert(i).second) {
        continue;
      }
      ReachabilityCollector collector;
      collector.symbols = &referenced_ids_;
      global.initializer->traverse(&collector);
      pending.insert(pending.end(), collector.calls.begin(), collector.calls.end());
      changed = true;
    }
    if (!changed && pending.empty()) return;
  }
}

Value Lowerer::builtin_registers(glslang::TIntermSymbol* symbol) {
  std::string name = symbol->getName().c_str();
  auto found = builtin_values_.find(name);
  if (found != builtin_values_.end()) return found->second;
  Type type = glint_type(symbol->getType(), symbol->getLoc());
  Value value = new_value(type);
  BuiltinRegisters& builtins = program_.builtins;
  switch (symbol->getQualifier().builtIn) {
    case glslang::EbvPosition: builtins.position = value.registers[0]; break;
    case glslang::EbvPointSize: builtins.point_size = value.registers[0]; break;
    case glslang::EbvFragCoord: builtins.frag_coord = value.registers[0]; break;
    case glslang::EbvFace: builtins.front_facing = value.registers[0]; break;
    case glslang::EbvPointCoord: builtins.point_coord = value.registers[0]; break;
    case glslang::EbvFragColor: builtins.frag_color = value.registers[0]; break;
    case glslang::EbvFragData:
      builtins.frag_data = value.registers[0];
      builtins.frag_data_count = type.is_array() ? type.array_size : 1;
      break;
    default: fail("the built-in variable '" + name + "' is not supported yet", symbol);
  }
  builtin_values_[name] = value;
  return value;
}

Value Lowerer::symbol_registers(glslang::TIntermSymbol* symbol) {
  long long id = symbol->getId();
  if (!frames_.empty()) {
    auto local = frames_.back().locals.find(id);
    if (local != frames_.back().locals.end()) return local->second;
  }
  auto global = global_values_.find(id);
  if (global != global_values_.end()) return global->second;
  if (symbol->getName() == "gl_DepthRange") {
    // GLSL ES 1.00 §7.5: gl_DepthRange holds glDepthRange's values, which
    // WebGL starts at (0, 1) and three.js never changes.
    Value range;
    range.type = glint_type(symbol->getType(), symbol->getLoc());
    range.registers = {float_constant(0.0f), float_constant(1.0f), float_constant(1.0f)};
    return range;
  }
  if (symbol->getQualifier().builtIn != glslang::EbvNone) return builtin_registers(symbol);
  if (!symbol->getConstArray().empty()) return lower_constant(symbol->getConstArray(), symbol->getType(), symbol);
  auto declared = global_index_.find(id);
  if (declared != global_index_.end()) {
    GlobalVariable& variable = globals_[declared->second];
    if (variable.role == GlobalVariable::Role::Constant) {
      fail("the constant '" + variable.variable.name + "' has no value", symbol);
    }
    Value value = new_value(variable.variable.type);
    variable.referenced = true;
    global_values_[id] = value;
    if (variable.role == GlobalVariable::Role::Output) {
      // A GLSL ES 3.00 fragment output plays the part of gl_FragColor.
      if (program_.builtins.frag_color != kNoRegister) fail("only one fragment output is supported", symbol);
      program_.builtins.frag_color = value.registers[0];
    }
    return value;
  }
  // A local seen for the first time: glslang leaves no node for `float x;`.
  Value value = new_value(glint_type(symbol->getType(), symbol->getLoc()));
  declare_local(symbol, value, false);
  return value;
}

void Lowerer::declare_local(glslang::TIntermSymbol* symbol, const Value& value, bool is_parameter) {
  Frame& frame = frames_.back();
  frame.locals[symbol->getId()] = value;
  LocalVariable local;
  local.variable.name = symbol->getName().c_str();
  local.variable.type = value.type;
  local.variable.precision = glint_precision(symbol->getType());
  local.variable.first_register = value.registers.empty() ? kNoRegister : value.registers[0];
  local.variable.declared = source_location(symbol->getLoc());
  local.call = frame.call;
  local.first_pc = pc();
  local.is_parameter = is_parameter;
  program_.locals.push_back(local);
}

void Lowerer::initialize_globals() {
  for (GlobalVariable& global : globals_) {
    if (global.role != GlobalVariable::Role::Global || referenced_ids_.count(global.symbol->getId()) == 0) continue;
    Value target = symbol_registers(global.symbol);
    LValue lvalue;
    lvalue.type = target.type;
    lvalue.registers = target.registers;
    if (global.initializer != nullptr) {
      set_location(global.initializer->getLoc());
      emit(Op::Statement, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(statement_count_++));
      store(lvalue, lower_expression(global.initializer));
    } else {
      // Drivers start globals without an initializer at zero; glint does the same.
      for (size_t i = 0; i < target.registers.size(); ++i) {
        ScalarKind kind = program_.register_kinds[target.registers[i]];
        uint32_t zero = kind == ScalarKind::Float ? float_constant(0.0f)
                        : kind == ScalarKind::Int ? int_constant(0)
                                                  : bool_constant(false);
        emit(Op::Move, target.registers[i], zero);
      }
    }
  }
}

void Lowerer::finish_interface() {
  for (GlobalVariable& global : globals_) {
    Variable variable = global.variable;
    auto found = global_values_.find(global.symbol->getId());
    variable.first_register = found != global_values_.end() ? found->second.registers[0] : kNoRegister;
    switch (global.role) {
      case GlobalVariable::Role::Uniform: program_.uniforms.push_back(variable); break;
      case GlobalVariable::Role::Attribute: program_.attributes.push_back(variable); break;
      case GlobalVariable::Role::Varying: program_.varyings.push_back(variable); break;
      case GlobalVariable::Role::Global:
        if (variable.first_register != kNoRegister) program_.globals.push_back(variable);
        break;
      default: break;
    }
  }
}

}  // namespace glint
