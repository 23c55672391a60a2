#include "tools/scene/reference_input.h"

#include <algorithm>
#include <cctype>
#include <memory>

#include "interp/exponential_lanes.h"
#include "interp/native_code.h"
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

std::string library_versions() {
  const std::string glslang = std::string("interpreter kernels: ") + Executor::kernel_set() +
                              "\nvector pow and exp: " + exponential::vector_code_name() +
                              "\nmachine code: " + native::native_code_status() + "\nglslang " +
                              glslang_version() + "\n";
  const std::vector<std::string> names = reference_driver_names();
  if (std::find(names.begin(), names.end(), "llvmpipe") == names.end())
    return glslang + "Mesa: not asked (glint was built without OSMesa)";
  try {
    const std::string version = make_reference_driver("llvmpipe")->version();
    const size_t mesa = version.find("Mesa ");
    const std::string number = mesa == std::string::npos ? std::string("(unknown)") : version.substr(mesa + 5);
    return glslang + "Mesa " + number + " (OSMesa llvmpipe, GL_VERSION " + version + ")";
  } catch (const std::exception& error) {
    return glslang + "Mesa: unavailable (" + error.what() + ")";
  }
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

}  // namespace glint
