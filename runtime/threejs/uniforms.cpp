// Uniform values for one draw, as r92's WebGLRenderer and WebGLUniforms
// upload them: the built-in matrices computed in float64 from the scene and
// rounded to float32 at upload, and the material's values read by the GLSL
// type the program declares (r92 ignores the JSON's own `type` field).
#include <cmath>

#include "runtime/threejs/geometry.h"
#include "runtime/threejs/texture.h"
#include "runtime/threejs/uniforms.h"

namespace glint {

using nlohmann::json;

namespace {

// WebIDL's conversion of a JS number to GLint (ECMAScript ToInt32).
int32_t to_int32(double value) {
  if (!std::isfinite(value)) return 0;
  double wrapped = std::fmod(std::trunc(value), 4294967296.0);
  if (wrapped < 0) wrapped += 4294967296.0;
  if (wrapped >= 2147483648.0) wrapped -= 4294967296.0;
  return static_cast<int32_t>(wrapped);
}

Scalar scalar_of(Type::Base base, double value) {
  Scalar scalar{};
  if (base == Type::Base::Float) {
    scalar.f = static_cast<float>(value);
  } else if (base == Type::Base::Bool) {
    scalar.i = value != 0 ? 1 : 0;
  } else {
    scalar.i = to_int32(value);
  }
  return scalar;
}

// A JSON number or boolean as a JS number.
bool number_of(const json& value, double& number) {
  if (value.is_number()) {
    number = value.get<double>();
    return true;
  }
  if (value.is_boolean()) {
    number = value.get<bool>() ? 1 : 0;
    return true;
  }
  return false;
}

Type element_type(const Type& type) {
  Type element = type;
  element.array_size = 0;
  return element;
}

// Components one element of `type` takes in a flat array (0 for structs and samplers).
uint32_t flat_components(const Type& type) {
  if (type.base == Type::Base::Struct || type.is_sampler()) return 0;
  return type.vector_size * (type.is_matrix() ? type.matrix_columns : 1u);
}

class UniformReader {
 public:
  UniformReader(std::vector<Scalar>& out, std::string& reason) : out_(out), reason_(reason) {}

  bool read(const json& value, const Type& type, size_t offset) {
    if (type.is_sampler()) return true;  // Textures are bound elsewhere; the register stays 0.
    if (type.is_array()) return read_array(value, type, offset);
    if (type.base == Type::Base::Struct) return read_struct(value, type, offset);
    if (type.is_matrix()) return read_matrix(value, type, offset);
    if (type.vector_size > 1) return read_vector(value, type, offset);
    double number = 0;
    if (!number_of(value, number)) return fail("expected a number for " + type.glsl_name());
    out_[offset] = scalar_of(type.base, number);
    return true;
  }

 private:
  bool fail(const std::string& reason) {
    reason_ = reason;
    return false;
  }

  // A flat list of numbers into consecutive registers.
  bool read_flat(const json& array, const Type& type, size_t offset, uint32_t expected) {
    for (uint32_t i = 0; i < expected; ++i) {
      double number = 0;
      if (!number_of(array[i], number)) return fail("expected numbers for " + type.glsl_name());
      out_[offset + i] = scalar_of(type.base, number);
    }
    return true;
  }

  bool read_vector(const json& value, const Type& type, size_t offset) {
    const uint32_t size = type.vector_size;
    if (value.is_array()) {
      // uniform*fv rejects an array whose length is not the vector's.
      if (value.size() != size) {
        return fail(type.glsl_name() + " needs " + std::to_string(size) + " numbers, the value has " +
                    std::to_string(value.size()));
      }
      return read_flat(value, type, offset, size);
    }
    if (value.is_number() && size == 3 && type.base == Type::Base::Float) {
      // A THREE.Color written as its hex number.
      const int64_t hex = static_cast<int64_t>(std::floor(value.get<double>()));
      out_[offset + 0].f = static_cast<float>(((hex >> 16) & 255) / 255.0);
      out_[offset + 1].f = static_cast<float>(((hex >> 8) & 255) / 255.0);
      out_[offset + 2].f = static_cast<float>((hex & 255) / 255.0);
      return true;
    }
    if (!value.is_object()) return fail("expected {x, y, …} or an array for " + type.glsl_name());
    static const char* const xyzw[] = {"x", "y", "z", "w"};
    static const char* const rgb[] = {"r", "g", "b"};
    // setValue3fv takes x/y/z when there is an x, else a Color's r/g/b.
    const bool color = size == 3 && !value.contains("x") && value.contains("r");
    for (uint32_t i = 0; i < size; ++i) {
      const char* key = color ? rgb[i] : xyzw[i];
      auto found = value.find(key);
      double number = 0;
      if (found == value.end() || !number_of(*found, number)) {
        return fail(type.glsl_name() + " value has no number '" + key + "'");
      }
      out_[offset + i] = scalar_of(type.base, number);
    }
    return true;
  }

  bool read_matrix(const json& value, const Type& type, size_t offset) {
    const uint32_t count = flat_components(type);
    const json* array = &value;
    if (value.is_object()) {
      auto elements = value.find("elements");
      if (elements == value.end()) return fail(type.glsl_name() + " value has no 'elements'");
      array = &*elements;
    }
    if (!array->is_array() || array->size() != count) {
      return fail(type.glsl_name() + " needs " + std::to_string(count) + " numbers (column-major)");
    }
    return read_flat(*array, type, offset, count);
  }

  bool read_struct(const json& value, const Type& type, size_t offset) {
    if (!value.is_object()) return fail("expected an object of members for struct " + type.glsl_name());
    size_t field_offset = offset;
    for (const Type::Field& field : type.fields) {
      auto member = value.find(field.name);
      if (member == value.end()) {
        // r92 throws when an active member has no value; here it reads 0.
        if (!field.type.is_sampler()) return fail("struct member '" + field.name + "' has no value");
      } else if (!read(*member, field.type, field_offset)) {
        reason_ = "member '" + field.name + "': " + reason_;
        return false;
      }
      field_offset += field.type.register_count();
    }
    return true;
  }

  bool read_array(const json& value, const Type& type, size_t offset) {
    if (!value.is_array()) return fail("expected an array for " + type.glsl_name());
    const Type element = element_type(type);
    const uint32_t registers = element.register_count();
    const uint32_t components = flat_components(element);
    const bool flat = components != 0 && !value.empty() && (value[0].is_number() || value[0].is_boolean());
    if (flat) {
      // uniform*v with a flat array: its length must be whole elements;
      // elements past the end of the GLSL array are ignored, missing ones stay 0.
      if (value.size() % components != 0) {
        return fail(type.glsl_name() + " needs a multiple of " + std::to_string(components) + " numbers");
      }
      const uint32_t given = std::min<uint32_t>(static_cast<uint32_t>(value.size()), components * type.array_size);
      return read_flat(value, element, offset, given);
    }
    // An array of per-element values (Vector3s, Matrix4s, struct objects, …).
    const uint32_t given = std::min<uint32_t>(static_cast<uint32_t>(value.size()), type.array_size);
    for (uint32_t i = 0; i < given; ++i) {
      if (!read(value[i], element, offset + static_cast<size_t>(i) * registers)) {
        reason_ = "element " + std::to_string(i) + ": " + reason_;
        return false;
      }
    }
    return true;
  }

  std::vector<Scalar>& out_;
  std::string& reason_;
};

void append_matrix(std::vector<Scalar>& out, const float* values, int count) {
  for (int i = 0; i < count; ++i) {
    Scalar scalar{};
    scalar.f = values[i];
    out.push_back(scalar);
  }
}

// The value three.js itself uploads for a built-in name, if the name is one.
bool builtin_value(const std::string& name, const MeshTransforms& transforms, Type& type, std::vector<Scalar>& out) {
  type = Type{};
  type.base = Type::Base::Float;
  auto matrix4 = [&](const glm::mat4& matrix) {
    type.vector_size = 4;
    type.matrix_columns = 4;
    append_matrix(out, &matrix[0][0], 16);
  };
  if (name == "modelMatrix") {
    matrix4(transforms.model);
  } else if (name == "modelViewMatrix") {
    matrix4(transforms.model_view);
  } else if (name == "projectionMatrix") {
    matrix4(transforms.projection);
  } else if (name == "viewMatrix") {
    matrix4(transforms.view);
  } else if (name == "normalMatrix") {
    type.vector_size = 3;
    type.matrix_columns = 3;
    append_matrix(out, &transforms.normal[0][0], 9);
  } else if (name == "cameraPosition") {
    type.vector_size = 3;
    append_matrix(out, &transforms.camera_position[0], 3);
  } else if (name == "toneMappingExposure" || name == "toneMappingWhitePoint") {
    const float one = 1.0f;  // r92's WebGLRenderer defaults for both
    append_matrix(out, &one, 1);
  } else {
    return false;
  }
  return true;
}

bool same_shape(const Type& a, const Type& b) {
  return a.base == b.base && a.vector_size == b.vector_size && a.matrix_columns == b.matrix_columns &&
         a.array_size == b.array_size;
}

}  // namespace

MeshTransforms mesh_transforms(const Mesh& mesh, const Camera& camera) {
  const glm::dmat4 model = three_exact_or(mesh.world_exact, mesh.world);
  const glm::dmat4 camera_world = three_exact_or(camera.world_exact, camera.world);
  const glm::dmat4 projection = three_exact_or(camera.projection_exact, camera.projection);
  // camera.matrixWorldInverse, then modelViewMatrix and normalMatrix as WebGLRenderer computes them.
  const glm::dmat4 view = three_inverse(camera_world);
  const glm::dmat4 model_view = three_multiply(view, model);

  MeshTransforms transforms;
  transforms.model = glm::mat4(model);
  transforms.view = glm::mat4(view);
  transforms.projection = glm::mat4(projection);
  transforms.model_view = glm::mat4(model_view);
  transforms.normal = glm::mat3(three_normal_matrix(model_view));
  transforms.camera_position = glm::vec3(glm::dvec3(camera_world[3]));
  return transforms;
}

bool read_uniform_value(const json& value, const Type& type, std::vector<Scalar>& out, std::string& reason) {
  out.assign(type.register_count(), Scalar{});
  reason.clear();
  UniformReader reader(out, reason);
  if (reader.read(value, type, 0)) return true;
  out.assign(type.register_count(), Scalar{});
  return false;
}

std::vector<Scalar> uniform_value(const Variable& uniform, const Material& material, const MeshTransforms& transforms,
                                  const std::map<std::string, int>& sampler_units, std::vector<std::string>& warnings) {
  const std::string& name = uniform.name;
  std::vector<Scalar> values(uniform.type.register_count(), Scalar{});
  const json* entry = nullptr;
  if (material.uniforms.is_object()) {
    auto found = material.uniforms.find(name);
    if (found != material.uniforms.end()) entry = &*found;
  }
  // r92 uploads modelMatrix, modelViewMatrix and normalMatrix after the
  // material's uniforms, so those always win; the other built-ins are
  // uploaded first and a material value of the same name replaces them.
  const bool builtin_wins = name == "modelMatrix" || name == "modelViewMatrix" || name == "normalMatrix";
  Type builtin_type;
  std::vector<Scalar> builtin;
  const bool is_builtin = builtin_value(name, transforms, builtin_type, builtin);

  if (is_builtin && (builtin_wins || entry == nullptr)) {
    if (same_shape(builtin_type, uniform.type)) {
      values = builtin;
    } else {
      warnings.push_back("uniform '" + name + "' is declared " + uniform.type.glsl_name() + ", but three.js sets it as " +
                         builtin_type.glsl_name() + "; it reads 0");
    }
  } else if (entry == nullptr) {
    if (!uniform.type.is_sampler()) {
      warnings.push_back("uniform '" + name + "' is not set by the material; it reads 0");
    }
  } else if (!entry->is_object() || !entry->contains("value")) {
    warnings.push_back("uniform '" + name + "' in the material has no 'value'; it reads 0");
  } else {
    std::string reason;
    if (!read_uniform_value((*entry)["value"], uniform.type, values, reason)) {
      warnings.push_back("uniform '" + name + "' (" + uniform.type.glsl_name() + "): " + reason + "; it reads 0");
    }
  }
  if (uniform.type.is_sampler()) {
    // A sampler's register holds its texture unit, one per array element.
    const auto unit = sampler_units.find(name);
    const int first = unit != sampler_units.end() ? unit->second : 0;
    for (size_t i = 0; i < values.size(); ++i) values[i].i = first + static_cast<int32_t>(i);
  }
  return values;
}

std::vector<UniformAssignment> resolve_uniforms(const Program& program, const Material& material,
                                                const MeshTransforms& transforms,
                                                std::vector<std::string>& warnings) {
  std::vector<UniformAssignment> assignments;
  const std::map<std::string, int> units = sampler_units(program);
  for (const Variable& uniform : program.uniforms) {
    if (uniform.first_register == kNoRegister) continue;
    const std::vector<Scalar> values = uniform_value(uniform, material, transforms, units, warnings);
    for (size_t i = 0; i < values.size(); ++i) {
      assignments.push_back({uniform.first_register + static_cast<uint32_t>(i), values[i]});
    }
  }
  return assignments;
}

void set_points_scale(const Program& vertex, const Material& material, int height,
                      std::vector<UniformAssignment>& uniforms) {
  if (material.type != "PointsMaterial") return;
  for (const Variable& uniform : vertex.uniforms) {
    if (uniform.name != "scale" || uniform.first_register == kNoRegister) continue;
    for (UniformAssignment& assignment : uniforms) {
      if (assignment.reg == uniform.first_register) assignment.value.f = static_cast<float>(height) * 0.5f;
    }
  }
}

}  // namespace glint
