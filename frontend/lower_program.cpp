// The lowering's driver and its bookkeeping: registers, constants, code,
// source locations, and the mapping of glslang types to glint types.
#include <cstring>

#include "frontend/lowering.h"

namespace glint {

namespace {

void append_kinds(const Type& type, std::vector<ScalarKind>& kinds) {
  uint32_t copies = type.is_array() ? type.array_size : 1;
  for (uint32_t copy = 0; copy < copies; ++copy) {
    if (type.base == Type::Base::Struct) {
      for (const Type::Field& field : type.fields) append_kinds(field.type, kinds);
      continue;
    }
    ScalarKind kind = ScalarKind::Float;
    if (type.base == Type::Base::Int || type.is_sampler()) kind = ScalarKind::Int;
    if (type.base == Type::Base::Bool) kind = ScalarKind::Bool;
    uint32_t components = type.vector_size * (type.is_matrix() ? type.matrix_columns : 1);
    for (uint32_t i = 0; i < components; ++i) kinds.push_back(kind);
  }
}

}  // namespace

ScalarKind Value::kind() const { return scalar_kind(type); }

ScalarKind scalar_kind(const Type& type) {
  switch (type.base) {
    case Type::Base::Int:
    case Type::Base::Sampler2D:
    case Type::Base::SamplerCube: return ScalarKind::Int;
    case Type::Base::Bool: return ScalarKind::Bool;
    default: return ScalarKind::Float;
  }
}

Type scalar_type(ScalarKind kind) { return vector_type(kind, 1); }

Type vector_type(ScalarKind kind, int size) {
  Type type;
  type.base = kind == ScalarKind::Float ? Type::Base::Float
              : kind == ScalarKind::Int ? Type::Base::Int
                                        : Type::Base::Bool;
  type.vector_size = static_cast<uint8_t>(size);
  return type;
}

Precision glint_precision(const glslang::TType& type) {
  switch (type.getQualifier().precision) {
    case glslang::EpqLow: return Precision::Low;
    case glslang::EpqMedium: return Precision::Medium;
    case glslang::EpqHigh: return Precision::High;
    default: return Precision::None;
  }
}

Type glint_type(const glslang::TType& source, const glslang::TSourceLoc& where) {
  Type type;
  switch (source.getBasicType()) {
    case glslang::EbtVoid: type.base = Type::Base::Void; break;
    case glslang::EbtFloat: type.base = Type::Base::Float; break;
    case glslang::EbtInt: type.base = Type::Base::Int; break;
    case glslang::EbtBool: type.base = Type::Base::Bool; break;
    case glslang::EbtSampler:
      if (source.getSampler().dim == glslang::Esd2D && !source.getSampler().isShadow() &&
          !source.getSampler().isArrayed()) {
        type.base = Type::Base::Sampler2D;
      } else if (source.getSampler().dim == glslang::EsdCube && !source.getSampler().isShadow()) {
        type.base = Type::Base::SamplerCube;
      } else {
        throw LoweringError("the sampler type '" + std::string(source.getBasicTypeString().c_str()) +
                                "' is not supported yet",
                            where);
      }
      break;
    case glslang::EbtStruct:
      type.base = Type::Base::Struct;
      type.struct_name = source.getTypeName().c_str();
      for (const glslang::TTypeLoc& member : *source.getStruct()) {
        type.fields.push_back({member.type->getFieldName().c_str(), glint_type(*member.type, where)});
      }
      break;
    default:
      throw LoweringError("the type '" + std::string(source.getCompleteString().c_str()) +
                              "' is not supported (GLSL ES 1.00 has float, int, bool and their vectors)",
                          where);
  }
  if (source.isMatrix()) {
    type.vector_size = static_cast<uint8_t>(source.getMatrixRows());
    type.matrix_columns = static_cast<uint8_t>(source.getMatrixCols());
  } else if (type.base != Type::Base::Struct) {
    type.vector_size = static_cast<uint8_t>(source.getVectorSize());
  }
  if (source.isArray()) {
    if (source.isArrayOfArrays() || source.isUnsizedArray()) {
      throw LoweringError("arrays of arrays and unsized arrays are not supported", where);
    }
    type.array_size = static_cast<uint32_t>(source.getOuterArraySize());
  }
  return type;
}

Lowerer::Lowerer(const LoweringInput& input) : input_(input) {
  program_.stage = input.stage;
  program_.files.push_back(input.source->file);
  if (!input.prelude.empty()) program_.files.push_back("three.js prelude");
  program_.locations.push_back(SourceLocation{});
  location_index_[{0, 0, 0, 0}] = 0;
}

uint32_t Lowerer::new_register(ScalarKind kind) {
  program_.register_kinds.push_back(kind);
  return program_.register_count() - 1;
}

Value Lowerer::new_value(const Type& type) {
  Value value;
  value.type = type;
  std::vector<ScalarKind> kinds;
  append_kinds(type, kinds);
  if (kinds.size() != type.register_count()) {
    throw LoweringError("internal error: layout of " + type.glsl_name() + " disagrees with program.h",
                        glslang::TSourceLoc{});
  }
  for (ScalarKind kind : kinds) value.registers.push_back(new_register(kind));
  return value;
}

namespace {
uint32_t float_bits(float value) {
  uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}
}  // namespace

uint32_t Lowerer::float_constant(float value) {
  uint32_t bits = float_bits(value);
  auto key = std::make_pair(static_cast<int>(ScalarKind::Float), bits);
  auto found = constants_.find(key);
  if (found != constants_.end()) return found->second;
  uint32_t reg = new_register(ScalarKind::Float);
  program_.constants.push_back({reg, bits});
  constants_[key] = reg;
  return reg;
}

uint32_t Lowerer::int_constant(int32_t value) {
  uint32_t bits = static_cast<uint32_t>(value);
  auto key = std::make_pair(static_cast<int>(ScalarKind::Int), bits);
  auto found = constants_.find(key);
  if (found != constants_.end()) return found->second;
  uint32_t reg = new_register(ScalarKind::Int);
  program_.constants.push_back({reg, bits});
  constants_[key] = reg;
  return reg;
}

uint32_t Lowerer::bool_constant(bool value) {
  uint32_t bits = value ? 1u : 0u;
  auto key = std::make_pair(static_cast<int>(ScalarKind::Bool), bits);
  auto found = constants_.find(key);
  if (found != constants_.end()) return found->second;
  uint32_t reg = new_register(ScalarKind::Bool);
  program_.constants.push_back({reg, bits});
  constants_[key] = reg;
  return reg;
}

uint32_t Lowerer::emit(Op op, uint32_t dst, uint32_t a, uint32_t b, uint32_t c, int32_t imm) {
  program_.code.push_back(Instruction{.op = op, .precision = current_precision_, .dst = dst, .a = a, .b = b, .c = c,
                                      .imm = imm, .location = current_location_});
  return pc() - 1;
}

SourceLocation Lowerer::source_location(const glslang::TSourceLoc& where) const {
  SourceLocation location;
  location.call = frames_.empty() ? 0 : frames_.back().call;
  if (where.line <= 0) return location;
  if (where.string == input_.student_string) {
    const ShaderSource& source = *input_.source;
    location.file = 0;
    location.line = static_cast<uint32_t>(where.line) + source.first_line - 1;
    location.column = where.column > 0 ? static_cast<uint32_t>(where.column) : 0;
    if (where.line == 1 && location.column > 0) location.column += source.first_column - 1;
  } else if (!input_.prelude.empty()) {
    // Code of the three.js prelude is shown as such, never as a student's line.
    location.file = 1;
    location.line = static_cast<uint32_t>(where.line);
    location.column = where.column > 0 ? static_cast<uint32_t>(where.column) : 0;
  }
  return location;
}

void Lowerer::set_location(const glslang::TSourceLoc& where) {
  if (where.line <= 0) return;  // Keeps the enclosing node's location.
  SourceLocation location = source_location(where);
  auto key = std::make_tuple(location.file, location.line, location.column, location.call);
  auto found = location_index_.find(key);
  if (found != location_index_.end()) {
    current_location_ = found->second;
    return;
  }
  program_.locations.push_back(location);
  current_location_ = static_cast<uint32_t>(program_.locations.size() - 1);
  location_index_[key] = current_location_;
}

void Lowerer::fail(const std::string& message, const TIntermNode* node) const {
  glslang::TSourceLoc where{};
  where.init();
  if (node != nullptr) where = node->getLoc();
  throw LoweringError(message, where);
}

Program Lowerer::run() {
  TIntermNode* root = input_.intermediate->getTreeRoot();
  glslang::TIntermAggregate* sequence = root != nullptr ? root->getAsAggregate() : nullptr;
  if (sequence == nullptr) fail("the shader has no code", root);
  for (TIntermNode* child : sequence->getSequence()) {
    glslang::TIntermAggregate* aggregate = child->getAsAggregate();
    if (aggregate != nullptr && aggregate->getOp() == glslang::EOpFunction) {
      functions_[aggregate->getName().c_str()] = aggregate;
    }
  }
  collect_globals();
  auto main = functions_.find("main(");
  if (main == functions_.end()) fail("the shader has no 'void main()'", root);
  collect_reachable("main(");

  InlineCall main_call;
  main_call.function = "main(";
  main_call.display_name = "main";
  program_.calls.push_back(main_call);
  frames_.push_back(Frame{});
  set_location(main->second->getLoc());
  initialize_globals();
  lower_function_body(main->second);
  for (LocalVariable& local : program_.locals) {
    if (local.end_pc == 0) local.end_pc = pc();
  }
  frames_.pop_back();
  finish_interface();
  return std::move(program_);
}

Program lower_shader(const LoweringInput& input) {
  Lowerer lowerer(input);
  return lowerer.run();
}

}  // namespace glint
