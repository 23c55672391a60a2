#include "tools/invocation/unread_inputs.h"

#include <cmath>
#include <cstring>

#include "runtime/threejs/texture.h"
#include "runtime/threejs/uniforms.h"

namespace glint {

namespace {

void append_kinds(const Type& type, std::vector<ScalarKind>& kinds) {
  const uint32_t elements = type.is_array() ? type.array_size : 1;
  for (uint32_t element = 0; element < elements; ++element) {
    if (type.base == Type::Base::Struct) {
      for (const Type::Field& field : type.fields) append_kinds(field.type, kinds);
      continue;
    }
    const ScalarKind kind = type.base == Type::Base::Float  ? ScalarKind::Float
                            : type.base == Type::Base::Bool ? ScalarKind::Bool
                                                            : ScalarKind::Int;
    kinds.insert(kinds.end(), type.element_register_count(), kind);
  }
}

UnreadInput input(const std::string& name, const Type& type, UnreadInput::Role role) {
  UnreadInput unread;
  unread.name = name;
  unread.type = type;
  unread.role = role;
  append_kinds(type, unread.kinds);
  return unread;
}

Type float_vector(uint8_t components) {
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = components;
  return type;
}

void add_unread_uniforms(const LoadedScene& loaded, size_t mesh_index, const Program& program, size_t lanes,
                         std::vector<UnreadInput>& inputs) {
  const Mesh& mesh = loaded.scene.meshes[mesh_index];
  const MeshTransforms transforms = mesh_transforms(mesh, *loaded.camera);
  const std::map<std::string, int> units = sampler_units(program);
  for (const Variable& uniform : program.uniforms) {
    if (uniform.first_register != kNoRegister) continue;
    UnreadInput unread = input(uniform.name, uniform.type, UnreadInput::Role::Uniform);
    std::vector<std::string> warnings;
    const std::vector<Scalar> values = uniform_value(uniform, *mesh.material, transforms, units, warnings);
    unread.lanes.assign(lanes, values);
    if (!warnings.empty()) unread.note = warnings.front();
    inputs.push_back(std::move(unread));
  }
}

}  // namespace

void barycentrics(const glm::vec4 corners[3], double ndc_x, double ndc_y, float screen[3], float perspective[3]) {
  double rows[3][3];
  for (int k = 0; k < 3; ++k) {
    rows[0][k] = corners[k].x - ndc_x * corners[k].w;
    rows[1][k] = corners[k].y - ndc_y * corners[k].w;
    rows[2][k] = 1.0;
  }
  const auto determinant = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double whole = determinant(rows);
  double weights[3] = {0, 0, 0};
  if (std::fabs(whole) > 1e-30) {
    for (int k = 0; k < 3; ++k) {
      double replaced[3][3];
      std::memcpy(replaced, rows, sizeof rows);
      for (int r = 0; r < 3; ++r) replaced[r][k] = r == 2 ? 1.0 : 0.0;
      weights[k] = determinant(replaced) / whole;
    }
  }
  double screen_sum = 0;
  for (int k = 0; k < 3; ++k) screen_sum += weights[k] * corners[k].w;
  for (int k = 0; k < 3; ++k) {
    perspective[k] = static_cast<float>(weights[k]);
    screen[k] = screen_sum != 0 ? static_cast<float>(weights[k] * corners[k].w / screen_sum) : 0.0f;
  }
}

std::vector<UnreadInput> unread_fragment_inputs(const LoadedScene& loaded, const SceneOptions& scene,
                                                const ProbedFragment& fragment) {
  const Program& program = *loaded.programs[fragment.mesh].fragment;
  const Program& vertex = *loaded.programs[fragment.mesh].vertex;
  std::vector<UnreadInput> inputs;
  const BuiltinRegisters& builtins = program.builtins;
  if (builtins.frag_coord == kNoRegister) {
    UnreadInput frag_coord = input("gl_FragCoord", float_vector(4), UnreadInput::Role::BuiltIn);
    for (int lane = 0; lane < 4; ++lane) {
      std::vector<Scalar> values(4);
      for (int c = 0; c < 4; ++c) values[c].f = fragment.frag_coord[lane][c];
      frag_coord.lanes.push_back(values);
    }
    inputs.push_back(std::move(frag_coord));
  }
  if (builtins.front_facing == kNoRegister) {
    Type boolean;
    boolean.base = Type::Base::Bool;
    UnreadInput facing = input("gl_FrontFacing", boolean, UnreadInput::Role::BuiltIn);
    Scalar value;
    value.i = fragment.front_facing ? 1 : 0;
    facing.lanes.assign(4, std::vector<Scalar>{value});
    inputs.push_back(std::move(facing));
  }
  if (builtins.point_coord == kNoRegister && loaded.scene.meshes[fragment.mesh].primitive == PrimitiveKind::Points) {
    UnreadInput coord = input("gl_PointCoord", float_vector(2), UnreadInput::Role::BuiltIn);
    coord.note = "not computed: the fragment shader does not read gl_PointCoord";
    inputs.push_back(std::move(coord));
  }
  add_unread_uniforms(loaded, fragment.mesh, program, 4, inputs);

  // Varyings the fragment shader declares and does not read are never
  // interpolated; they are interpolated here from the vertex outputs.
  std::vector<const Variable*> unread_varyings;
  for (const Variable& varying : program.varyings) {
    if (varying.first_register == kNoRegister) unread_varyings.push_back(&varying);
  }
  if (unread_varyings.empty()) return inputs;
  const VaryingLayout all = vertex_output_layout(vertex);
  const MeshVertices vertices = shade_mesh_vertices(loaded, fragment.mesh, loaded.render_options(scene), &all);
  const Mesh& mesh = loaded.scene.meshes[fragment.mesh];
  const std::vector<uint32_t> corner_vertices = primitive_vertices(*mesh.geometry, mesh.primitive, fragment.triangle);
  glm::vec4 corners[3];
  uint32_t slots[3];
  // A point's varyings are its vertex's; a line segment's weights glint does not recompute, so they stay unknown.
  const bool point = corner_vertices.size() == 1;
  bool shaded = !vertices.error.failed() && (corner_vertices.size() == 3 || point);
  for (size_t k = 0; shaded && k < corner_vertices.size(); ++k) {
    slots[k] = vertices.shaded.slot_of(corner_vertices[k]);
    shaded = shaded && slots[k] != kNotShaded;
    if (shaded) corners[k] = vertices.shaded.positions[slots[k]];
  }
  for (const Variable* varying : unread_varyings) {
    UnreadInput unread = input(varying->name, varying->type, UnreadInput::Role::Varying);
    const VaryingLink* link = nullptr;
    for (const VaryingLink& candidate : all.links) {
      if (candidate.name == varying->name) link = &candidate;
    }
    if (link == nullptr || !shaded || unread.type.base != Type::Base::Float) {
      unread.note = link == nullptr ? "not written by the vertex shader; the fragment shader does not read it"
                                    : "not interpolated: the fragment shader does not read it";
      inputs.push_back(std::move(unread));
      continue;
    }
    for (int lane = 0; lane < 4; ++lane) {
      const double ndc_x = (quad_lane_x(fragment.quad, lane) + 0.5) / scene.width * 2.0 - 1.0;
      const double ndc_y = (quad_lane_y(fragment.quad, lane) + 0.5) / scene.height * 2.0 - 1.0;
      float screen[3], perspective[3] = {1, 0, 0};
      if (!point) barycentrics(corners, ndc_x, ndc_y, screen, perspective);
      std::vector<Scalar> values(std::min(link->components, unread.type.register_count()));
      for (size_t c = 0; c < values.size(); ++c) {
        double sum = 0;
        for (size_t k = 0; k < corner_vertices.size(); ++k)
          sum += perspective[k] * vertices.shaded.varyings_of(slots[k])[link->offset + c];
        values[c].f = static_cast<float>(sum);
      }
      values.resize(unread.type.register_count());
      unread.lanes.push_back(values);
    }
    unread.note = point ? "its vertex's value, shown by glint: the fragment shader does not read it"
                        : "interpolated by glint for display: the fragment shader does not read it";
    inputs.push_back(std::move(unread));
  }
  return inputs;
}

std::vector<UnreadInput> unread_vertex_inputs(const LoadedScene& loaded, size_t mesh, uint32_t vertex) {
  const Program& program = *loaded.programs[mesh].vertex;
  const Geometry& geometry = *loaded.scene.meshes[mesh].geometry;
  std::vector<UnreadInput> inputs;
  add_unread_uniforms(loaded, mesh, program, 1, inputs);
  for (const Variable& attribute : program.attributes) {
    if (attribute.first_register != kNoRegister) continue;
    UnreadInput unread = input(attribute.name, attribute.type, UnreadInput::Role::Attribute);
    const VertexAttribute* data = geometry.find(attribute.name);
    if (attribute.type.is_matrix() || attribute.type.base != Type::Base::Float) {
      unread.note = "not loaded: the vertex shader does not read it";
    } else {
      // GL ES 2.0 §2.7: components the buffer lacks read as (0, 0, 0, 1).
      std::vector<Scalar> values(attribute.type.register_count());
      for (size_t c = 0; c < values.size(); ++c) {
        const bool present = data != nullptr && c < static_cast<size_t>(data->item_size) &&
                             static_cast<size_t>(vertex) * data->item_size + c < data->data.size();
        values[c].f = present ? data->data[static_cast<size_t>(vertex) * data->item_size + c] : (c == 3 ? 1.0f : 0.0f);
      }
      unread.lanes.push_back(values);
      if (data == nullptr) unread.note = "the geometry has no '" + attribute.name + "' attribute; it reads (0, 0, 0, 1)";
    }
    inputs.push_back(std::move(unread));
  }
  return inputs;
}

}  // namespace glint
