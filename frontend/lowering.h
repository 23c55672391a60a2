// Lowering of glslang's checked AST to glint's scalarized, inlined IR.
// Internal to frontend/, the one folder that includes glslang.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <glslang/Include/intermediate.h>
#include <glslang/MachineIndependent/localintermediate.h>

#include "frontend/frontend.h"
#include "interp/program.h"

namespace glint {

// A value after scalarization: one register per scalar, in the layout of
// program.h's Type. The registers may belong to a variable or a constant
// (swizzles and constructors are renames), so a Value is never written.
struct Value {
  Type type;
  std::vector<uint32_t> registers;
  ScalarKind kind() const;
};

// Where an assignment writes. Static when every component's register is
// known; dynamic when one index is only known at run time, in which case
// components are offsets into the element selected by `index`.
struct LValue {
  Type type;
  std::vector<uint32_t> registers;  // static: one per component
  bool dynamic = false;
  uint32_t base = kNoRegister;      // dynamic: first register of the indexed aggregate
  uint32_t index = kNoRegister;     // dynamic: register holding the index
  uint32_t stride = 0;              // dynamic: registers per element
  uint32_t count = 0;               // dynamic: number of elements
  std::vector<uint32_t> offsets;    // dynamic: components, relative to base
};

// An unsupported construct or an internal inconsistency, reported as a
// Diagnostic at the node's line rather than crashing.
class LoweringError : public std::runtime_error {
 public:
  LoweringError(const std::string& message, const glslang::TSourceLoc& where)
      : std::runtime_error(message), where(where) {}
  glslang::TSourceLoc where;
};

// The glint type of a glslang type; fails on types glint does not model.
Type glint_type(const glslang::TType& type, const glslang::TSourceLoc& where);
ScalarKind scalar_kind(const Type& type);
Precision glint_precision(const glslang::TType& type);
// The type of one component of a vector or matrix, or of one element.
Type scalar_type(ScalarKind kind);
Type vector_type(ScalarKind kind, int size);

// What the lowering needs to know about the shader it lowers.
struct LoweringInput {
  const glslang::TIntermediate* intermediate = nullptr;
  Stage stage = Stage::Vertex;
  const ShaderSource* source = nullptr;
  int student_string = 0;      // glslang's string index of the student's text
  std::string prelude;         // the prelude's text ("" when none)
};

// Lowers a parsed and linked shader. Throws LoweringError.
Program lower_shader(const LoweringInput& input);

class Lowerer {
 public:
  explicit Lowerer(const LoweringInput& input);
  Program run();

  // ---- registers, constants, code (lower_program.cpp) ----
  uint32_t new_register(ScalarKind kind);
  Value new_value(const Type& type);
  uint32_t float_constant(float value);
  uint32_t int_constant(int32_t value);
  uint32_t bool_constant(bool value);
  uint32_t emit(Op op, uint32_t dst, uint32_t a = kNoRegister, uint32_t b = kNoRegister,
                uint32_t c = kNoRegister, int32_t imm = 0);
  uint32_t pc() const { return static_cast<uint32_t>(program_.code.size()); }
  void patch_imm(uint32_t at, int32_t imm) { program_.code[at].imm = imm; }
  void set_location(const glslang::TSourceLoc& where);
  [[noreturn]] void fail(const std::string& message, const TIntermNode* node) const;
  Stage stage() const { return input_.stage; }
  SourceLocation source_location(const glslang::TSourceLoc& where) const;

  // ---- scalar helpers shared by the built-ins (lower_arithmetic.cpp) ----
  // One op on one set of scalar sources, into a fresh register.
  uint32_t scalar(Op op, ScalarKind kind, uint32_t a, uint32_t b = kNoRegister,
                  uint32_t c = kNoRegister);
  // Applies `op` component by component; scalar arguments are repeated to
  // the size of the widest one (GLSL ES 1.00 §5.9, §8: genType and float).
  Value componentwise(Op op, ScalarKind result_kind, const std::vector<Value>& arguments);
  // x0*y0 + x1*y1 + ..., left to right as a driver evaluates it.
  uint32_t dot(const Value& x, const Value& y);
  Value component(const Value& value, uint32_t index) const;
  Value splat(uint32_t reg, ScalarKind kind, int size) const;
  Value float_vector_constant(const std::vector<float>& values);
  Value convert(const Value& value, ScalarKind to);
  Value copy_to_temporary(const Value& value);
  Value contiguous(const Value& value);
  Value select(uint32_t condition, const Value& if_true, const Value& if_false);
  // All components equal (== on any type), giving one bool.
  uint32_t all_equal(const Value& left, const Value& right, bool not_equal);
  Value matrix_times_vector(const Value& matrix, const Value& vector);
  Value vector_times_matrix(const Value& vector, const Value& matrix);
  Value matrix_times_matrix(const Value& left, const Value& right);

  // ---- expressions (lower_expressions.cpp) ----
  Value lower_expression(glslang::TIntermTyped* node);
  LValue lower_lvalue(glslang::TIntermTyped* node);
  Value load(const LValue& target);
  void store(const LValue& target, const Value& value);
  Value lower_constant(const glslang::TConstUnionArray& constants, const glslang::TType& type,
                       const TIntermNode* node);
  static bool has_side_effects(TIntermNode* node);
  static bool may_be_undefined(TIntermNode* node);

  // ---- statements and calls (lower_statements.cpp) ----
  void lower_statement(TIntermNode* node);
  Value lower_call(glslang::TIntermAggregate* call);

 private:
  // lower_expressions.cpp
  Value lower_binary(glslang::TIntermBinary* node);
  Value lower_unary(glslang::TIntermUnary* node);
  Value lower_aggregate(glslang::TIntermAggregate* node);
  Value lower_selection_value(glslang::TIntermSelection* node);
  Value lower_assignment(glslang::TIntermBinary* node);
  // `value_used` false for x++ as a statement: the old value need not be kept.
  Value lower_increment(glslang::TIntermUnary* node, bool value_used = true);
  void lower_discarded_expression(glslang::TIntermTyped* node);
  Value lower_logical(glslang::TIntermBinary* node);
  Value lower_symbol(glslang::TIntermSymbol* node);
  Value lower_index(glslang::TIntermBinary* node);
  Value arithmetic(glslang::TOperator op, const Value& left, const Value& right,
                   const glslang::TType& result, const TIntermNode* node);
  // lower_constructors.cpp
  Value lower_constructor(glslang::TIntermAggregate* node);
  // lower_declarations.cpp
  void collect_globals();
  void collect_reachable(const std::string& function);
  Value symbol_registers(glslang::TIntermSymbol* symbol);
  Value builtin_registers(glslang::TIntermSymbol* symbol);
  void declare_local(glslang::TIntermSymbol* symbol, const Value& value, bool is_parameter);
  void finish_interface();
  void initialize_globals();
  // lower_statements.cpp
  void lower_loop(glslang::TIntermLoop* loop);
  void lower_if(glslang::TIntermSelection* node);
  void lower_branch(glslang::TIntermBranch* node);
  void lower_function_body(glslang::TIntermAggregate* function);

  struct GlobalVariable {
    glslang::TIntermSymbol* symbol = nullptr;
    Variable variable;
    enum class Role { Uniform, Attribute, Varying, Output, Global, Constant } role = Role::Global;
    glslang::TIntermTyped* initializer = nullptr;  // a global's `= value`, run at the start of main
    bool referenced = false;
  };
  // One inlined call in progress.
  struct Frame {
    uint32_t call = 0;                                  // index into Program::calls
    std::unordered_map<long long, Value> locals;        // symbol id -> registers
    Value return_value;
    uint32_t first_local = 0;                           // first of its entries in Program::locals
  };

  LoweringInput input_;
  Program program_;
  std::map<std::pair<int, uint32_t>, uint32_t> constants_;  // (kind, bits) -> register
  std::map<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>, uint32_t> location_index_;
  uint32_t current_location_ = 0;
  Precision current_precision_ = Precision::None;  // of the expression being lowered; emit() records it
  uint32_t statement_count_ = 0;
  std::map<std::string, glslang::TIntermAggregate*> functions_;  // mangled name -> definition
  std::set<std::string> reachable_;
  std::set<long long> referenced_ids_;
  std::vector<GlobalVariable> globals_;
  std::unordered_map<long long, size_t> global_index_;     // symbol id -> globals_ index
  std::unordered_map<long long, Value> global_values_;     // symbol id -> registers
  std::map<std::string, Value> builtin_values_;            // gl_* name -> registers
  std::vector<Frame> frames_;
  std::vector<std::string> active_calls_;                   // guards against recursion
};

}  // namespace glint
