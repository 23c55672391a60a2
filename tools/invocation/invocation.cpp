#include "tools/invocation/invocation.h"

#include <algorithm>
#include <filesystem>
#include <memory>

#include "runtime/threejs/uniforms.h"

namespace glint {

namespace {

bool is_whole_number(const std::string& text) {
  return !text.empty() && text.size() <= 9 && text.find_first_not_of("0123456789") == std::string::npos;
}

// Shell-safe enough for paths and names: single quotes when anything unusual appears.
std::string quoted(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./#,:=") ==
                           std::string::npos) {
    return text;
  }
  std::string result = "'";
  for (char c : text) result += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return result + "'";
}

std::string layers_text(size_t count) {
  if (count == 0) return "no fragments";
  if (count == 1) return "1 fragment (layer 0)";
  return std::to_string(count) + " fragments (layers 0.." + std::to_string(count - 1) + ")";
}

}  // namespace

ImagePixel parse_image_pixel(const std::string& text, const SceneOptions& scene, const std::string& option) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || !is_whole_number(text.substr(0, comma)) ||
      !is_whole_number(text.substr(comma + 1))) {
    throw UsageError(option + " must be X,Y in image coordinates (origin top left), e.g. 250,120 (got '" + text +
                     "')");
  }
  ImagePixel pixel{std::stoi(text.substr(0, comma)), std::stoi(text.substr(comma + 1))};
  if (pixel.x >= scene.width || pixel.y >= scene.height) {
    throw UsageError(option + " " + text + " is outside the " + std::to_string(scene.width) + "x" +
                     std::to_string(scene.height) + " image (x 0.." + std::to_string(scene.width - 1) + ", y 0.." +
                     std::to_string(scene.height - 1) + ")");
  }
  return pixel;
}

std::string pixel_text(ImagePixel pixel) {
  return "(" + std::to_string(pixel.x) + ", " + std::to_string(pixel.y) + ")";
}

size_t choose_mesh(const LoadedScene& loaded, const std::string& name_or_index) {
  const std::vector<Mesh>& meshes = loaded.scene.meshes;
  if (name_or_index.empty()) {
    for (size_t i = 0; i < meshes.size(); ++i) {
      if (loaded.programs[i].vertex != nullptr && meshes[i].geometry) return i;
    }
    throw UsageError("the scene has no drawable mesh");
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    if (meshes[i].name == name_or_index) return i;
  }
  if (is_whole_number(name_or_index) && std::stoul(name_or_index) < meshes.size()) return std::stoul(name_or_index);
  std::string names;
  for (size_t i = 0; i < meshes.size(); ++i) {
    names += (i ? ", " : "") + std::to_string(i) + (meshes[i].name.empty() ? "" : " '" + meshes[i].name + "'");
  }
  throw UsageError("no mesh '" + name_or_index + "'; the scene has: " + names);
}

int PixelFragments::default_layer() const {
  if (visible >= 0) return visible;
  return fragments.empty() ? -1 : static_cast<int>(fragments.size()) - 1;
}

int PixelFragments::choose_layer(int layer) const {
  if (layer < 0) {
    if (fragments.empty()) throw UsageError("no fragment covers pixel " + pixel_text(pixel) + ": it shows the background");
    return default_layer();
  }
  if (static_cast<size_t>(layer) >= fragments.size()) {
    throw UsageError("pixel " + pixel_text(pixel) + " has " + layers_text(fragments.size()) + "; layer " +
                     std::to_string(layer) + " does not exist");
  }
  return layer;
}

namespace {

PixelFragments probe_with_programs(const LoadedScene& loaded, const std::vector<MeshPrograms>& programs,
                                   RenderOptions options, ImagePixel pixel) {
  PixelProbe probe(pixel.x, window_row(pixel.y, options.height));
  options.probe = &probe;
  PixelFragments result;
  result.pixel = pixel;
  result.render = render(loaded.scene, *loaded.camera, programs, options);
  result.visible = probe.visible();
  result.fragments = probe.fragments();
  return result;
}

// One thread: the probe sees its pixel's fragments in draw order either way,
// and a one-off frame starts faster without a pool.
RenderOptions probe_options(const LoadedScene& loaded, const SceneOptions& scene) {
  RenderOptions options = loaded.render_options(scene);
  options.threads = 1;
  return options;
}

}  // namespace

PixelFragments probe_pixel(const LoadedScene& loaded, RenderOptions options, ImagePixel pixel) {
  return probe_with_programs(loaded, loaded.programs, std::move(options), pixel);
}

PixelFragments probe_pixel(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel) {
  return probe_with_programs(loaded, loaded.programs, probe_options(loaded, scene), pixel);
}

PixelFragments probe_pixel_unshaded(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel) {
  std::vector<MeshPrograms> programs = loaded.programs;
  std::vector<std::unique_ptr<Program>> stand_ins;
  for (MeshPrograms& mesh : programs) {
    if (mesh.fragment == nullptr) continue;
    auto stand_in = std::make_unique<Program>(*mesh.fragment);
    const bool discards = std::any_of(stand_in->code.begin(), stand_in->code.end(),
                                      [](const Instruction& instruction) { return instruction.op == Op::Discard; });
    stand_in->code.clear();
    if (discards) {
      // A discard after main's return is never run, yet tells the stage the shader may discard.
      Instruction leave;
      leave.op = Op::Return;
      Instruction discard;
      discard.op = Op::Discard;
      stand_in->code = {leave, discard};
    }
    mesh.fragment = stand_in.get();
    stand_ins.push_back(std::move(stand_in));
  }
  return probe_with_programs(loaded, programs, probe_options(loaded, scene), pixel);
}

int layer_of_triangle(const PixelFragments& pixel, size_t mesh, uint32_t triangle) {
  for (size_t i = 0; i < pixel.fragments.size(); ++i) {
    if (pixel.fragments[i].mesh == mesh && pixel.fragments[i].triangle == triangle) return static_cast<int>(i);
  }
  return -1;
}

FragmentReplay::FragmentReplay(const ProbedFragment& fragment, const Program& program)
    : fragment_(fragment), executor_(program) {
  load_probed_quad(fragment, executor_);
}

ExecutionError FragmentReplay::run(ExecutionObserver* observer, const ExecutionOptions* execution) {
  return executor_.run(LaneMask{0xf}, execution != nullptr ? *execution : fragment_.execution, observer);
}

MeshVertices shade_mesh_vertices(const LoadedScene& loaded, size_t mesh_index, const RenderOptions& options,
                                 const VaryingLayout* layout) {
  if (mesh_index >= loaded.scene.meshes.size()) throw UsageError("no mesh " + std::to_string(mesh_index));
  const Mesh& mesh = loaded.scene.meshes[mesh_index];
  const MeshPrograms& programs = loaded.programs[mesh_index];
  if (programs.vertex == nullptr || programs.fragment == nullptr || !mesh.geometry || !mesh.material) {
    throw UsageError("mesh " + std::to_string(mesh_index) + " is not drawn (no shaders or geometry)");
  }
  MeshVertices result;
  result.mesh = mesh_index;
  std::vector<std::string> warnings;  // render() reported them already
  result.uniforms = resolve_uniforms(*programs.vertex, *mesh.material, mesh_transforms(mesh, *loaded.camera), warnings);
  // The same uniforms the draw sets, PointsMaterial's scale among them.
  set_points_scale(*programs.vertex, *mesh.material, options.height, result.uniforms);
  result.layout = layout != nullptr ? *layout : link_varyings(*programs.vertex, *programs.fragment, warnings);
  result.error = run_vertex_stage(*programs.vertex, *mesh.geometry, result.uniforms, result.layout,
                                  options.execution, result.shaded, warnings);
  return result;
}

VertexBatch vertex_batch(const LoadedScene& loaded, const MeshVertices& vertices, uint32_t vertex) {
  const Geometry& geometry = *loaded.scene.meshes[vertices.mesh].geometry;
  if (vertex >= geometry.vertex_count) {
    throw UsageError("vertex " + std::to_string(vertex) + " is outside the mesh's " +
                     std::to_string(geometry.vertex_count) + " vertices (0.." +
                     std::to_string(geometry.vertex_count == 0 ? 0 : geometry.vertex_count - 1) + ")");
  }
  const ShadedVertices& shaded = vertices.shaded;
  const uint32_t slot = shaded.slot_of(vertex);
  if (slot == kNotShaded) throw UsageError("vertex " + std::to_string(vertex) + " is used by no primitive");
  VertexBatch batch;
  batch.vertex_of_slot.assign(shaded.positions.size(), 0);
  for (uint32_t v = 0; v < shaded.slot_of_vertex.size(); ++v) {
    if (shaded.slot_of_vertex[v] != kNotShaded) batch.vertex_of_slot[shaded.slot_of_vertex[v]] = v;
  }
  batch.first = slot / kBatchLanes * kBatchLanes;
  batch.count = static_cast<int>(std::min<size_t>(kBatchLanes, batch.vertex_of_slot.size() - batch.first));
  batch.lane = static_cast<int>(slot - batch.first);
  return batch;
}

VertexInvocation find_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh, uint32_t vertex,
                             bool even_if_stopped) {
  VertexInvocation found;
  found.options = loaded.render_options(scene);
  found.vertices = shade_mesh_vertices(loaded, mesh, found.options);
  if (found.vertices.error.failed() && !even_if_stopped) {
    throw ShaderFailure(format_execution_error(found.vertices.error, loaded));
  }
  found.batch = vertex_batch(loaded, found.vertices, vertex);
  return found;
}

VertexReplay::VertexReplay(const LoadedScene& loaded, const MeshVertices& vertices, const VertexBatch& batch)
    : count_(batch.count), executor_(*loaded.programs[vertices.mesh].vertex) {
  for (const UniformAssignment& uniform : vertices.uniforms) {
    if (uniform.reg != kNoRegister) executor_.broadcast(uniform.reg, uniform.value);
  }
  load_vertex_attributes(executor_.program(), *loaded.scene.meshes[vertices.mesh].geometry, batch.vertex_of_slot,
                         batch.first, batch.count, executor_);
}

ExecutionError VertexReplay::run(ExecutionObserver* observer, const ExecutionOptions& execution) {
  return executor_.run(first_lanes(count_), execution, observer);
}

std::vector<const ShaderSource*> sources_of(const LoadedScene& loaded, const Program* program) {
  std::vector<const ShaderSource*> sources;
  for (const auto& material : loaded.materials) {
    if (&material->programs.vertex == program || &material->programs.fragment == program) {
      sources.push_back(&material->sources.vertex);
      sources.push_back(&material->sources.fragment);
    }
  }
  return sources;
}

std::vector<Scalar> lane_registers(const Executor& executor, int lane) {
  std::vector<Scalar> registers(executor.program().register_count());
  for (uint32_t reg = 0; reg < registers.size(); ++reg) registers[reg] = executor.lanes(reg)[lane];
  return registers;
}

std::string scene_arguments(const SceneOptions& scene) {
  std::string arguments;
  if (!scene.input.empty()) arguments += quoted(scene.input) + " ";
  if (!scene.vertex_override.empty()) arguments += "--vertex " + quoted(scene.vertex_override) + " ";
  if (!scene.fragment_override.empty()) arguments += "--fragment " + quoted(scene.fragment_override) + " ";
  arguments += "--size " + std::to_string(scene.width) + "x" + std::to_string(scene.height);
  arguments += " --frame " + std::to_string(scene.frame);
  if (!scene.camera.empty()) arguments += " --camera " + quoted(scene.camera);
  if (!scene.light_position.empty()) arguments += " --light-position " + scene.light_position;
  if (!scene.camera_position.empty()) arguments += " --camera-position " + scene.camera_position;
  if (!scene.geometry.empty()) arguments += " --geometry " + scene.geometry;
  if (scene.step_budget != SceneOptions{}.step_budget) arguments += " --step-budget " + std::to_string(scene.step_budget);
  if (scene.float_model != FloatModel::Fp32) arguments += std::string(" --precision ") + float_model_name(scene.float_model);
  if (!scene.stress_case.empty()) arguments += " --stress " + quoted(scene.stress_case);
  return arguments;
}

std::string debug_pixel_command(const SceneOptions& scene, ImagePixel pixel, int layer) {
  std::string command = "glint debug " + scene_arguments(scene) + " --pixel " + std::to_string(pixel.x) + "," +
                        std::to_string(pixel.y);
  if (layer >= 0) command += " --layer " + std::to_string(layer);
  return command;
}

std::string debug_vertex_command(const SceneOptions& scene, uint32_t vertex, size_t mesh) {
  return "glint debug " + scene_arguments(scene) + " --vertex-index " + std::to_string(vertex) + " --mesh " +
         std::to_string(mesh);
}

std::string trace_vertex_command(const SceneOptions& scene, uint32_t vertex, size_t mesh) {
  return "glint trace " + scene_arguments(scene) + " --vertex-index " + std::to_string(vertex) + " --mesh " +
         std::to_string(mesh);
}

void take_vertex_number(SceneOptions& scene, int& vertex_index) {
  if (!is_whole_number(scene.vertex_override) || std::filesystem::exists(scene.vertex_override)) return;
  if (vertex_index >= 0) throw UsageError("give the vertex once: --vertex N or --vertex-index N");
  vertex_index = std::stoi(scene.vertex_override);
  scene.vertex_override.clear();
}

}  // namespace glint
