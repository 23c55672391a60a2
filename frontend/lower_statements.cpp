// Statements and structured control flow, and the inlining of user
// functions (GLSL ES 1.00 §6.1: no recursion, so every call can be inlined).
#include "frontend/lowering.h"

namespace glint {

namespace {

// Where a statement begins: glslang places an assignment at its operator,
// so the leftmost location of the statement's first line is taken instead.
class StatementStart : public glslang::TIntermTraverser {
 public:
  glslang::TSourceLoc start;
  explicit StatementStart(const glslang::TSourceLoc& where) : start(where) {}
  void consider(const glslang::TSourceLoc& where) {
    if (where.line <= 0 || where.string != start.string || where.column <= 0) return;
    if (where.line < start.line || (where.line == start.line && where.column < start.column)) start = where;
  }
  void visitSymbol(glslang::TIntermSymbol* node) override { consider(node->getLoc()); }
  void visitConstantUnion(glslang::TIntermConstantUnion* node) override { consider(node->getLoc()); }
  bool visitBinary(glslang::TVisit, glslang::TIntermBinary* node) override {
    consider(node->getLoc());
    return true;
  }
  bool visitUnary(glslang::TVisit, glslang::TIntermUnary* node) override {
    consider(node->getLoc());
    return true;
  }
  bool visitAggregate(glslang::TVisit, glslang::TIntermAggregate* node) override {
    consider(node->getLoc());
    return true;
  }
};

glslang::TSourceLoc statement_start(TIntermNode* node) {
  StatementStart finder(node->getLoc());
  if (node->getAsTyped() != nullptr && node->getAsSelectionNode() == nullptr) node->traverse(&finder);
  return finder.start;
}

}  // namespace

void Lowerer::lower_statement(TIntermNode* node) {
  if (node == nullptr) return;
  glslang::TIntermAggregate* aggregate = node->getAsAggregate();
  if (aggregate != nullptr && (aggregate->getOp() == glslang::EOpSequence || aggregate->getOp() == glslang::EOpScope)) {
    for (TIntermNode* child : aggregate->getSequence()) lower_statement(child);
    return;
  }
  set_location(statement_start(node));
  emit(Op::Statement, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(statement_count_++));
  if (glslang::TIntermLoop* loop = node->getAsLoopNode()) return lower_loop(loop);
  if (glslang::TIntermBranch* branch = node->getAsBranchNode()) return lower_branch(branch);
  if (glslang::TIntermSelection* selection = node->getAsSelectionNode()) {
    if (selection->getBasicType() == glslang::EbtVoid) return lower_if(selection);
  }
  if (node->getAsSwitchNode() != nullptr) fail("switch statements are not supported (GLSL ES 1.00 has none)", node);
  glslang::TIntermTyped* expression = node->getAsTyped();
  if (expression == nullptr) fail("this statement is not supported yet", node);
  lower_discarded_expression(expression);
}

void Lowerer::lower_if(glslang::TIntermSelection* node) {
  Value condition = lower_expression(node->getCondition());
  set_location(node->getLoc());
  uint32_t begin = emit(Op::IfBegin, kNoRegister, condition.registers[0]);
  lower_statement(node->getTrueBlock());
  set_location(node->getLoc());
  if (node->getFalseBlock() != nullptr) {
    uint32_t otherwise = emit(Op::Else, kNoRegister);
    patch_imm(begin, static_cast<int32_t>(otherwise));
    lower_statement(node->getFalseBlock());
    set_location(node->getLoc());
    patch_imm(otherwise, static_cast<int32_t>(emit(Op::EndIf, kNoRegister)));
  } else {
    patch_imm(begin, static_cast<int32_t>(emit(Op::EndIf, kNoRegister)));
  }
}

// for:      init; loop; cond; break_if_false; body; continue_point; increment; endloop
// while:    loop; cond; break_if_false; body; continue_point; endloop
// do-while: loop; body; continue_point; cond; break_if_false; endloop
void Lowerer::lower_loop(glslang::TIntermLoop* loop) {
  set_location(loop->getLoc());
  uint32_t begin = emit(Op::LoopBegin, kNoRegister);
  auto test = [&] {
    if (loop->getTest() == nullptr) return;
    set_location(statement_start(loop->getTest()));
    emit(Op::Statement, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(statement_count_++));
    Value condition = lower_expression(loop->getTest());
    emit(Op::BreakIfFalse, kNoRegister, condition.registers[0]);
  };
  if (loop->testFirst()) test();
  lower_statement(loop->getBody());
  set_location(loop->getLoc());
  emit(Op::LoopContinue, kNoRegister);
  if (!loop->testFirst()) test();
  if (loop->getTerminal() != nullptr) {
    set_location(statement_start(loop->getTerminal()));
    emit(Op::Statement, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(statement_count_++));
    lower_discarded_expression(loop->getTerminal());
  }
  set_location(loop->getLoc());
  uint32_t end = emit(Op::LoopEnd, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(begin));
  patch_imm(begin, static_cast<int32_t>(end));
}

void Lowerer::lower_branch(glslang::TIntermBranch* node) {
  switch (node->getFlowOp()) {
    case glslang::EOpKill: emit(Op::Discard, kNoRegister); return;
    case glslang::EOpBreak: emit(Op::Break, kNoRegister); return;
    case glslang::EOpContinue: emit(Op::Continue, kNoRegister); return;
    case glslang::EOpReturn: {
      if (node->getExpression() != nullptr) {
        Value value = lower_expression(node->getExpression());
        set_location(node->getLoc());
        LValue target;
        target.type = frames_.back().return_value.type;
        target.registers = frames_.back().return_value.registers;
        store(target, value);
      }
      emit(Op::Return, kNoRegister);
      return;
    }
    default: fail("this jump statement is not supported", node);
  }
}

void Lowerer::lower_function_body(glslang::TIntermAggregate* function) {
  glslang::TIntermSequence& parts = function->getSequence();
  if (parts.size() > 1) lower_statement(parts[1]);
}

Value Lowerer::lower_call(glslang::TIntermAggregate* call) {
  std::string name = call->getName().c_str();
  std::string display_name = name.substr(0, name.find('('));
  auto found = functions_.find(name);
  if (!call->isUserDefined() || found == functions_.end()) {
    fail("the function '" + display_name + "' is not supported yet", call);
  }
  for (const std::string& active : active_calls_) {
    if (active == name) fail("'" + display_name + "' calls itself; GLSL ES 1.00 §6.1 forbids recursion", call);
  }
  glslang::TIntermAggregate* definition = found->second;
  glslang::TIntermSequence& parameters = definition->getSequence()[0]->getAsAggregate()->getSequence();
  glslang::TIntermSequence& arguments = call->getSequence();
  if (parameters.size() != arguments.size()) fail("internal error: call to '" + display_name + "' has the wrong arity", call);

  // Arguments are evaluated in the caller, left to right (GLSL ES 1.00 §6.1.1).
  struct Passed {
    Value value;
    LValue target;
    bool copy_in = true, copy_out = false;
  };
  std::vector<Passed> passed(arguments.size());
  for (size_t i = 0; i < arguments.size(); ++i) {
    glslang::TIntermSymbol* parameter = parameters[i]->getAsSymbolNode();
    glslang::TStorageQualifier storage = parameter->getQualifier().storage;
    glslang::TIntermTyped* argument = arguments[i]->getAsTyped();
    bool later_side_effects = false;
    for (size_t later = i + 1; later < arguments.size(); ++later) {
      later_side_effects = later_side_effects || has_side_effects(arguments[later]);
    }
    if (storage == glslang::EvqOut || storage == glslang::EvqInOut) {
      passed[i].target = lower_lvalue(argument);
      passed[i].copy_out = true;
      passed[i].copy_in = storage == glslang::EvqInOut;
      if (passed[i].copy_in) passed[i].value = load(passed[i].target);
    } else {
      passed[i].value = lower_expression(argument);
    }
    if (passed[i].copy_in && later_side_effects) passed[i].value = copy_to_temporary(passed[i].value);
  }

  set_location(call->getLoc());
  InlineCall inline_call;
  inline_call.function = name;
  inline_call.display_name = display_name;
  inline_call.call_site = source_location(call->getLoc());
  inline_call.parent = frames_.back().call;
  program_.calls.push_back(inline_call);
  uint32_t call_index = static_cast<uint32_t>(program_.calls.size() - 1);

  Frame frame;
  frame.call = call_index;
  frame.first_local = static_cast<uint32_t>(program_.locals.size());
  if (definition->getBasicType() != glslang::EbtVoid) {
    frame.return_value = new_value(glint_type(definition->getType(), definition->getLoc()));
  } else {
    frame.return_value.type = Type{};
  }
  frames_.push_back(frame);
  set_location(call->getLoc());
  emit(Op::CallBegin, kNoRegister, kNoRegister, kNoRegister, kNoRegister, static_cast<int32_t>(call_index));
  std::vector<Value> parameter_values;
  for (size_t i = 0; i < parameters.size(); ++i) {
    glslang::TIntermSymbol* parameter = parameters[i]->getAsSymbolNode();
    Value value = new_value(glint_type(parameter->getType(), parameter->getLoc()));
    declare_local(parameter, value, true);
    if (passed[i].copy_in) {
      LValue target;
      target.type = value.type;
      target.registers = value.registers;
      store(target, passed[i].value);
    }
    parameter_values.push_back(value);
  }
  active_calls_.push_back(name);
  lower_function_body(definition);
  active_calls_.pop_back();
  set_location(call->getLoc());
  emit(Op::CallEnd, kNoRegister);
  for (size_t i = frames_.back().first_local; i < program_.locals.size(); ++i) {
    if (program_.locals[i].end_pc == 0) program_.locals[i].end_pc = pc();
  }
  Value result = frames_.back().return_value;
  frames_.pop_back();

  // out and inout parameters are copied back after the call, left to right (§6.1.1).
  set_location(call->getLoc());
  for (size_t i = 0; i < passed.size(); ++i) {
    if (passed[i].copy_out) store(passed[i].target, parameter_values[i]);
  }
  return result;
}

}  // namespace glint
