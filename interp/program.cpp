// The IR's tables and type layout. Op facts are expanded from interp/ops.def
// so that they cannot drift from the enum.
#include "interp/program.h"

#include <string>

namespace glint {

namespace {

// What ops.def's `writes` column may say of each group; an op added with a
// contradicting column stops the build here.
#define GLINT_OP(name, mnemonic, sources, group, writes)                                                  \
  static_assert((OpGroup::group == OpGroup::Control) == (OpWrites::writes == OpWrites::None),             \
                "ops.def: " #name ": control ops write no register and every data op writes dst");        \
  static_assert((OpGroup::group == OpGroup::Texture) == (OpWrites::writes == OpWrites::Four),             \
                "ops.def: " #name ": texture lookups, and only they, write the four registers of RGBA"); \
  static_assert(OpWrites::writes != OpWrites::Indexed || OpGroup::group == OpGroup::Index,                \
                "ops.def: " #name ": only indexing ops write an element chosen by an index");            \
  static_assert(OpWrites::writes != OpWrites::Vector || OpGroup::group == OpGroup::Fused,                 \
                "ops.def: " #name ": only fused ops write a vector of imm registers");
#include "interp/ops.def"
#undef GLINT_OP

const Variable* find_by_name(const std::vector<Variable>& variables, const std::string& name) {
  for (const Variable& variable : variables) {
    if (variable.name == name) return &variable;
  }
  return nullptr;
}

}  // namespace

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::Vertex: return "vertex";
    case Stage::Fragment: return "fragment";
  }
  return "?";
}

uint32_t Type::element_register_count() const {
  switch (base) {
    case Base::Void: return 0;
    case Base::Struct: {
      uint32_t total = 0;
      for (const Field& field : fields) total += field.type.register_count();
      return total;
    }
    case Base::Sampler2D:
    case Base::SamplerCube:
      // A sampler is one register holding its texture unit.
      return 1;
    case Base::Float:
    case Base::Int:
    case Base::Bool:
      break;
  }
  uint32_t columns = is_matrix() ? matrix_columns : 1u;
  return columns * vector_size;
}

uint32_t Type::register_count() const {
  return element_register_count() * (is_array() ? array_size : 1u);
}

std::string Type::glsl_name() const {
  std::string name;
  std::string size = std::to_string(vector_size);
  switch (base) {
    case Base::Void: name = "void"; break;
    case Base::Sampler2D: name = "sampler2D"; break;
    case Base::SamplerCube: name = "samplerCube"; break;
    case Base::Struct: name = struct_name; break;
    case Base::Float:
      if (is_matrix()) {
        name = matrix_columns == vector_size ? "mat" + size
                                             : "mat" + std::to_string(matrix_columns) + "x" + size;
      } else {
        name = vector_size == 1 ? "float" : "vec" + size;
      }
      break;
    case Base::Int: name = vector_size == 1 ? "int" : "ivec" + size; break;
    case Base::Bool: name = vector_size == 1 ? "bool" : "bvec" + size; break;
  }
  if (is_array()) name += "[" + std::to_string(array_size) + "]";
  return name;
}

const Variable* Program::find_uniform(const std::string& name) const { return find_by_name(uniforms, name); }

const Variable* Program::find_attribute(const std::string& name) const {
  return find_by_name(attributes, name);
}

const Variable* Program::find_varying(const std::string& name) const { return find_by_name(varyings, name); }

}  // namespace glint
