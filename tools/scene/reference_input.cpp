#include "tools/scene/reference_input.h"

#include <cctype>
#include <memory>

#include "runtime/threejs/uniforms.h"
#include "runtime/pipeline/vertex_stage.h"

namespace glint {

namespace {

const CompiledMaterial* compiled_material(const LoadedScene& loaded, const Material* material) {
  for (const auto& compiled : loaded.materials)
    if (compiled->material == material) return compiled.get();
  return nullptr;
}

std::string mesh_label(const Mesh& mesh, size_t index) {
  return "mesh " + std::to_string(index) + (mesh.name.empty() ? std::string() : " '" + mesh.name + "'");
}

}  // namespace

std::string reference_shader_text(const std::string& prelude, const std::string& student, Stage stage) {
  const VersionDirective directive = find_version_directive(student);
  const int version = directive.version;
  const size_t version_line = directive.line_length;
  if (prelude.empty() || version_line == 0) return prelude + student;
  std::string text = student.substr(0, version_line);
  if (text.back() != '\n') text += '\n';
  if (version >= 300) text += stage == Stage::Vertex ? "#define attribute in\n#define varying out\n" : "#define varying in\n";
  return text + prelude + student.substr(version_line);
}

ReferenceInput make_reference_input(const LoadedScene& loaded, int width, int height, bool triangles_only,
                                    std::vector<std::string>& warnings) {
  ReferenceInput input;
  input.scene.scene = &loaded.scene;
  input.scene.camera = loaded.camera;
  input.scene.width = width;
  input.scene.height = height;
  for (size_t index = 0; index < loaded.scene.meshes.size(); ++index) {
    const Mesh& mesh = loaded.scene.meshes[index];
    const MeshPrograms& programs = index < loaded.programs.size() ? loaded.programs[index] : MeshPrograms{};
    if (!mesh.visible || !mesh.geometry || !mesh.material || !programs.vertex || !programs.fragment) continue;
    if (triangles_only && mesh.primitive != PrimitiveKind::Triangles) {
      warnings.push_back(mesh_label(mesh, index) + " is not drawn as triangles, which glint does not rasterize yet; "
                         "it is left out of both sides");
      continue;
    }
    const CompiledMaterial* compiled = compiled_material(loaded, mesh.material.get());
    if (compiled == nullptr) continue;
    ReferenceMesh reference;
    reference.mesh = &mesh;
    reference.vertex_source =
        reference_shader_text(compiled->prelude_vertex, compiled->sources.vertex.text, Stage::Vertex);
    reference.fragment_source =
        reference_shader_text(compiled->prelude_fragment, compiled->sources.fragment.text, Stage::Fragment);
    reference.vertex = programs.vertex;
    reference.fragment = programs.fragment;
    input.scene.meshes.push_back(std::move(reference));
    input.mesh_indices.push_back(index);
  }
  return input;
}

ReferenceFrame draw_with_driver(const LoadedScene& loaded, const std::string& driver, int width, int height,
                                std::vector<std::string>& warnings) {
  std::unique_ptr<ReferenceDriver> reference = make_reference_driver(driver);
  ReferenceInput input = make_reference_input(loaded, width, height, false, warnings);
  input.scene.capture_vertex_outputs = false;
  ReferenceFrame frame = reference->draw(input.scene);
  warnings.insert(warnings.end(), frame.warnings.begin(), frame.warnings.end());
  return frame;
}

GlintVertexOutputs glint_vertex_outputs(const LoadedScene& loaded, size_t mesh_index, const ExecutionOptions& options,
                                        std::vector<std::string>& warnings) {
  GlintVertexOutputs result;
  const Mesh& mesh = loaded.scene.meshes.at(mesh_index);
  const Program& vertex = *loaded.programs.at(mesh_index).vertex;
  const Geometry& geometry = *mesh.geometry;
  const std::vector<UniformAssignment> uniforms =
      resolve_uniforms(vertex, *mesh.material, mesh_transforms(mesh, *loaded.camera), warnings);
  const VaryingLayout layout = vertex_output_layout(vertex);
  ShadedVertices shaded;
  result.error = run_vertex_stage(vertex, geometry, uniforms, layout, options, shaded, warnings);

  VertexOutputTable& table = result.table;
  table.names.push_back("gl_Position");
  table.offsets.push_back(0);
  table.sizes.push_back(4);
  table.floats_per_vertex = 4;
  for (const VaryingLink& link : layout.links) {
    const Variable* variable = vertex.find_varying(link.name);
    // Transform feedback names array elements one by one.
    const uint32_t elements = variable != nullptr && variable->type.is_array() ? variable->type.array_size : 1;
    const uint32_t element_size = link.components / elements;
    for (uint32_t element = 0; element < elements; ++element) {
      table.names.push_back(variable != nullptr && variable->type.is_array()
                                ? link.name + "[" + std::to_string(element) + "]"
                                : link.name);
      table.offsets.push_back(4 + link.offset + element * element_size);
      table.sizes.push_back(element_size);
    }
    table.floats_per_vertex += link.components;
  }
  table.vertex_count = geometry.vertex_count;
  table.values.assign(static_cast<size_t>(table.vertex_count) * table.floats_per_vertex, 0.0f);
  result.shaded.assign(geometry.vertex_count, 0);
  if (result.error.failed()) return result;
  for (uint32_t v = 0; v < geometry.vertex_count; ++v) {
    const uint32_t slot = shaded.slot_of(v);
    if (slot == kNotShaded) continue;
    result.shaded[v] = 1;
    float* out = table.values.data() + static_cast<size_t>(v) * table.floats_per_vertex;
    for (int c = 0; c < 4; ++c) out[c] = shaded.positions[slot][c];
    const float* varyings = shaded.varyings_of(slot);
    for (uint32_t c = 0; c < layout.components; ++c) out[4 + c] = varyings[c];
  }
  return result;
}

}  // namespace glint
