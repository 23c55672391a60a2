// interp/: the IR and what runs it. This header is the IR: a checked,
// scalarized, inlined shader and its interface; frontend/ produces a
// Program, interp/ runs it, runtime/ feeds it. interp/ includes nothing of
// glint's outside itself and knows nothing of scenes or pixels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "interp/serial.h"

namespace glint {

enum class Op : uint16_t {
#define GLINT_OP(name, mnemonic, sources, group, writes) name,
#include "interp/ops.def"
#undef GLINT_OP
  Count
};

enum class OpGroup : uint8_t { Control, Move, Float, Int, Bool, Convert, Index, Texture, Derivative, Fused };

// The registers an op's dst names (ops.def's `writes` column); the registers
// themselves are enumerated by interp/op_writes.h.
enum class OpWrites : uint8_t {
  None,     // control ops
  One,      // dst
  Four,     // dst .. dst + 3 (a texture lookup's RGBA)
  Vector,   // dst .. dst + imm - 1 (a fused op's vector)
  Indexed,  // one element of an array: dst + clamp(index) * imm, per lane
};

namespace op_table {

struct OpFacts {
  const char* mnemonic;
  int source_count;
  OpGroup group;
  OpWrites writes;
};

// Expanded from ops.def, so the facts cannot drift from the enum; constexpr
// so that the executor's tables and compile-time checks can read them.
inline constexpr OpFacts kOpFacts[] = {
#define GLINT_OP(name, mnemonic, sources, group, writes) {mnemonic, sources, OpGroup::group, OpWrites::writes},
#include "interp/ops.def"
#undef GLINT_OP
};

static_assert(sizeof(kOpFacts) / sizeof(kOpFacts[0]) == static_cast<size_t>(Op::Count),
              "every op in ops.def has one row of facts");

constexpr bool is_known_op(Op op) { return static_cast<size_t>(op) < static_cast<size_t>(Op::Count); }

}  // namespace op_table

constexpr const char* op_mnemonic(Op op) {
  return op_table::is_known_op(op) ? op_table::kOpFacts[static_cast<size_t>(op)].mnemonic : "?";
}
constexpr int op_source_count(Op op) {
  return op_table::is_known_op(op) ? op_table::kOpFacts[static_cast<size_t>(op)].source_count : 0;
}
constexpr OpGroup op_group(Op op) {
  return op_table::is_known_op(op) ? op_table::kOpFacts[static_cast<size_t>(op)].group : OpGroup::Control;
}
constexpr OpWrites op_writes(Op op) {
  return op_table::is_known_op(op) ? op_table::kOpFacts[static_cast<size_t>(op)].writes : OpWrites::None;
}

enum class Stage : uint8_t { Vertex, Fragment };
const char* stage_name(Stage stage);

// What one 32-bit register holds. Bools are ints holding 0 or 1.
enum class ScalarKind : uint8_t { Float, Int, Bool };

enum class Precision : uint8_t { None, Low, Medium, High };

constexpr uint32_t kNoRegister = 0xffffffffu;

// A GLSL type. Scalarized layout: a vector takes vector_size registers, a
// matrix takes columns * vector_size (column-major), a struct its fields in
// order, an array array_size copies of its element, element-major.
struct Type {
  enum class Base : uint8_t { Void, Float, Int, Bool, Sampler2D, SamplerCube, Struct };
  struct Field;

  Base base = Base::Void;
  uint8_t vector_size = 1;     // rows of a matrix, components of a vector, 1 for a scalar
  uint8_t matrix_columns = 0;  // 0 when not a matrix
  uint32_t array_size = 0;     // 0 when not an array
  std::string struct_name;
  std::vector<Field> fields;

  bool is_matrix() const { return matrix_columns != 0; }
  bool is_array() const { return array_size != 0; }
  bool is_sampler() const { return base == Base::Sampler2D || base == Base::SamplerCube; }
  // Registers taken by one element (ignoring array_size).
  uint32_t element_register_count() const;
  // Registers taken by the whole value.
  uint32_t register_count() const;
  // The GLSL spelling, e.g. "vec3", "mat4", "Light[2]".
  std::string glsl_name() const;
};

struct Type::Field {
  std::string name;
  Type type;
};

// A position in the student's own text (never the prelude's).
struct SourceLocation {
  uint32_t file = 0;    // index into Program::files
  uint32_t line = 0;    // 1-based, in the file the student wrote (a page's line, for a script block)
  uint32_t column = 0;  // 1-based; 0 when unknown
  uint32_t call = 0;    // index into Program::calls: the inline call chain; 0 = main, no call
};

// One inlined call: the function and where it was called from.
struct InlineCall {
  std::string function;  // e.g. "PhongReflection(vec3;vec3;vec3;"
  std::string display_name;  // e.g. "PhongReflection"
  SourceLocation call_site;  // where the call is, in the caller
  uint32_t parent = 0;       // enclosing call, 0 = main
};

struct Instruction {
  Op op = Op::Nop;
  // GLSL ES 1.00 §4.5.2: the precision the op is carried out at (that of its
  // operands, or of its result); None for control ops and constants.
  // MediumpAsFp16 rounds the results of Medium and Low ops. Fits in padding.
  Precision precision = Precision::None;
  uint32_t dst = kNoRegister;
  uint32_t a = kNoRegister, b = kNoRegister, c = kNoRegister, d = kNoRegister;
  int32_t imm = 0;
  uint32_t location = 0;  // index into Program::locations
};

// An interface variable: a uniform, attribute or varying, or a local the
// debugger can show. `first_register` is kNoRegister when the program never
// reads it (the pruned case).
struct Variable {
  std::string name;
  Type type;
  Precision precision = Precision::None;
  uint32_t first_register = kNoRegister;
  SourceLocation declared;
  bool from_prelude = false;  // declared by the three.js prelude, not the student
};

// A constant value loaded once into a register before any batch runs.
struct Constant {
  uint32_t reg = kNoRegister;
  uint32_t bits = 0;  // the raw 32 bits: a float's or an int's
};

// Registers of the built-in variables; kNoRegister when unused.
struct BuiltinRegisters {
  uint32_t position = kNoRegister;        // gl_Position, 4 floats (vertex)
  uint32_t point_size = kNoRegister;      // gl_PointSize (vertex)
  uint32_t frag_coord = kNoRegister;      // gl_FragCoord, 4 floats (fragment input)
  uint32_t front_facing = kNoRegister;    // gl_FrontFacing, bool (fragment input)
  uint32_t point_coord = kNoRegister;     // gl_PointCoord, 2 floats (fragment input)
  uint32_t frag_color = kNoRegister;      // gl_FragColor, 4 floats (fragment output)
  uint32_t frag_data = kNoRegister;       // gl_FragData[0..], 4 floats each (fragment output)
  uint32_t frag_data_count = 0;
};

// A named local in scope over a range of code, for the debugger.
struct LocalVariable {
  Variable variable;
  uint32_t call = 0;             // inline call it belongs to
  uint32_t first_pc = 0, end_pc = 0;  // code range where it is in scope
  bool is_parameter = false;
};

struct Program {
  Stage stage = Stage::Vertex;
  std::vector<Instruction> code;
  std::vector<ScalarKind> register_kinds;  // one per register
  std::vector<Constant> constants;

  std::vector<Variable> uniforms;    // flattened registers, declaration order
  std::vector<Variable> attributes;  // vertex inputs
  std::vector<Variable> varyings;    // vertex outputs, or fragment inputs
  std::vector<LocalVariable> locals; // debugger's view of locals and parameters
  std::vector<Variable> globals;     // file-scope variables the shader uses (its own, not interface ones)
  BuiltinRegisters builtins;

  std::vector<std::string> files;          // student file names, for locations
  std::vector<SourceLocation> locations;   // indexed by Instruction::location; [0] is "unknown"
  std::vector<InlineCall> calls;           // [0] is main itself
  // Which program this is (the Renderer keeps each mesh's stages by it); a
  // Program is not changed once it has been run.
  Serial serial;

  uint32_t register_count() const { return static_cast<uint32_t>(register_kinds.size()); }
  const Variable* find_uniform(const std::string& name) const;
  const Variable* find_attribute(const std::string& name) const;
  const Variable* find_varying(const std::string& name) const;
};

// Human-readable listing of the code, one instruction a line.
std::string disassemble(const Program& program);

}  // namespace glint
