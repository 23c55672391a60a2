// Recording a fragment's quad or a vertex's batch for the debugger. The draw
// is re-run exactly as `glint trace` re-runs it (pixel history, then the
// probed quad alone), so the values are the draw's own.
#include "tools/debug/recording.h"

#include <algorithm>
#include <memory>

#include "runtime/pipeline/pixel_history.h"
#include "runtime/threejs/uniforms.h"
#include "runtime/pipeline/vertex_stage.h"

namespace glint {

namespace {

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

// Forwards one run to a recorder per quad lane and notes, whenever the
// debugged lane begins a step, where the other lanes' traces stood.
class QuadObserver : public ExecutionObserver {
 public:
  QuadObserver(const Executor& executor, int lane) : lane_(lane) {
    for (int k = 0; k < kQuadLanes; ++k) recorders_.push_back(std::make_unique<TraceRecorder>(executor, k));
  }
  void before_instruction(uint32_t pc, LaneMask active) override {
    for (auto& recorder : recorders_) recorder->before_instruction(pc, active);
  }
  void after_instruction(uint32_t pc, LaneMask active) override {
    const std::array<TraceCursor, kQuadLanes> before = cursors();
    const size_t steps = recorders_[static_cast<size_t>(lane_)]->trace().steps.size();
    for (auto& recorder : recorders_) recorder->after_instruction(pc, active);
    if (recorders_[static_cast<size_t>(lane_)]->trace().steps.size() != steps) cursors_.push_back(before);
  }
  std::array<TraceCursor, kQuadLanes> cursors() const {
    std::array<TraceCursor, kQuadLanes> result;
    for (int k = 0; k < kQuadLanes; ++k) {
      const Trace& trace = recorders_[static_cast<size_t>(k)]->trace();
      result[static_cast<size_t>(k)].steps = static_cast<uint32_t>(trace.steps.size());
      result[static_cast<size_t>(k)].writes =
          trace.steps.empty() ? 0 : static_cast<uint32_t>(trace.steps.back().writes.size());
    }
    return result;
  }
  const Trace& trace(int lane) const { return recorders_[static_cast<size_t>(lane)]->trace(); }
  std::vector<std::array<TraceCursor, kQuadLanes>>& step_cursors() { return cursors_; }

 private:
  int lane_;
  std::vector<std::unique_ptr<TraceRecorder>> recorders_;
  std::vector<std::array<TraceCursor, kQuadLanes>> cursors_;
};

}  // namespace

std::vector<Scalar> registers_at(const Trace& trace, const TraceCursor& cursor) {
  std::vector<Scalar> registers = trace.initial;
  const size_t full = cursor.steps == 0 ? 0 : cursor.steps - 1;
  for (size_t i = 0; i < full && i < trace.steps.size(); ++i) apply_step(trace.steps[i], registers);
  if (cursor.steps > 0 && cursor.steps - 1 < trace.steps.size()) {
    const TraceStep& step = trace.steps[cursor.steps - 1];
    for (size_t w = 0; w < cursor.writes && w < step.writes.size(); ++w) {
      if (step.writes[w].reg < registers.size()) registers[step.writes[w].reg] = step.writes[w].after;
    }
  }
  return registers;
}

Recording record_fragment(const LoadedScene& loaded, const SceneOptions& scene, int x, int y, int layer) {
  require_pixel_inside(scene, x, y, "pixel " + std::to_string(x) + "," + std::to_string(y));
  PixelProbe probe(x, scene.height - 1 - y);
  RenderResult result = loaded.render_probing(scene, probe);
  if (result.error.failed()) throw ShaderFailure(format_execution_error(result.error, loaded));
  const std::vector<ProbedFragment>& fragments = probe.fragments();
  const std::string place = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
  if (fragments.empty()) throw UsageError("no fragment covers " + place + ": it shows the background");
  int chosen = probe.visible() >= 0 ? probe.visible() : static_cast<int>(fragments.size()) - 1;
  if (layer >= 0) {
    if (layer >= static_cast<int>(fragments.size())) {
      throw UsageError(place + " has " + std::to_string(fragments.size()) + " fragments; layer " +
                       std::to_string(layer) + " does not exist");
    }
    chosen = layer;
  }
  const ProbedFragment& fragment = fragments[static_cast<size_t>(chosen)];
  if (fragment.start_registers.empty()) {
    throw UsageError("the fragment at " + place + " was never shaded: the early depth test hid its whole quad");
  }
  const Mesh& mesh = loaded.scene.meshes[fragment.mesh];
  Recording recording;
  recording.stage = Stage::Fragment;
  recording.program = loaded.programs[fragment.mesh].fragment;
  recording.sources = sources_of(loaded, recording.program);
  recording.execution = fragment.execution;
  recording.mesh = fragment.mesh;
  recording.mesh_name = mesh.name;
  recording.description = "fragment at " + place;
  recording.lane = fragment.lane;
  recording.quad_x = fragment.quad.x;
  recording.quad_y = fragment.quad.y;
  recording.coverage = fragment.quad.coverage;
  recording.triangle = fragment.triangle;
  recording.image_height = scene.height;
  const Geometry& geometry = *mesh.geometry;
  for (int k = 0; k < 3; ++k) {
    const size_t at = static_cast<size_t>(fragment.triangle) * 3 + static_cast<size_t>(k);
    recording.corner_vertices[static_cast<size_t>(k)] =
        geometry.index.empty() ? static_cast<uint32_t>(at) : geometry.index[at];
  }

  // The quad runs again with its four lanes, helpers included, so derivatives match the draw.
  Executor executor(*recording.program);
  load_probed_quad(fragment, executor);
  QuadObserver observer(executor, fragment.lane);
  ExecutionError error = executor.run(LaneMask{0xf}, fragment.execution, &observer);
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));
  for (int k = 0; k < kQuadLanes; ++k) recording.quad[static_cast<size_t>(k)] = observer.trace(k);
  recording.trace = recording.quad[static_cast<size_t>(fragment.lane)];
  recording.quad_cursors = std::move(observer.step_cursors());
  recording.quad_cursors.push_back(observer.cursors());
  return recording;
}

Recording record_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh_index, uint32_t vertex) {
  if (mesh_index >= loaded.scene.meshes.size()) throw UsageError("no mesh " + std::to_string(mesh_index));
  const Mesh& mesh = loaded.scene.meshes[mesh_index];
  const MeshPrograms& programs = loaded.programs[mesh_index];
  if (programs.vertex == nullptr || !mesh.geometry || !mesh.material) {
    throw UsageError("mesh " + std::to_string(mesh_index) + " is not drawn (no shaders or geometry)");
  }
  const Geometry& geometry = *mesh.geometry;
  if (vertex >= geometry.vertex_count) {
    throw UsageError("vertex " + std::to_string(vertex) + " is outside the mesh's " +
                     std::to_string(geometry.vertex_count) + " vertices");
  }
  const RenderOptions options = loaded.render_options(scene);
  std::vector<std::string> warnings;  // render() reports them; the debugger does not repeat them
  const MeshTransforms transforms = mesh_transforms(mesh, *loaded.camera);
  const std::vector<UniformAssignment> uniforms =
      resolve_uniforms(*programs.vertex, *mesh.material, transforms, warnings);
  const VaryingLayout layout = link_varyings(*programs.vertex, *programs.fragment, warnings);
  ShadedVertices shaded;
  ExecutionError error =
      run_vertex_stage(*programs.vertex, geometry, uniforms, layout, options.execution, shaded, warnings);
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));
  const uint32_t slot = shaded.slot_of_vertex[vertex];
  if (slot == kNotShaded) throw UsageError("vertex " + std::to_string(vertex) + " is used by no triangle");

  // Its whole batch runs again, as in the draw.
  std::vector<uint32_t> vertex_of_slot(shaded.positions.size(), 0);
  for (uint32_t v = 0; v < shaded.slot_of_vertex.size(); ++v) {
    if (shaded.slot_of_vertex[v] != kNotShaded) vertex_of_slot[shaded.slot_of_vertex[v]] = v;
  }
  const uint32_t first = slot / kBatchLanes * kBatchLanes;
  const int count = static_cast<int>(std::min<size_t>(kBatchLanes, vertex_of_slot.size() - first));
  Recording recording;
  recording.stage = Stage::Vertex;
  recording.program = programs.vertex;
  recording.sources = sources_of(loaded, recording.program);
  recording.execution = options.execution;
  recording.mesh = mesh_index;
  recording.mesh_name = mesh.name;
  recording.vertex = vertex;
  recording.lane = static_cast<int>(slot - first);
  recording.description = "vertex " + std::to_string(vertex) + " of mesh " + std::to_string(mesh_index);
  Executor executor(*recording.program);
  for (const UniformAssignment& uniform : uniforms) {
    if (uniform.reg != kNoRegister) executor.broadcast(uniform.reg, uniform.value);
  }
  load_vertex_attributes(*recording.program, geometry, vertex_of_slot, first, count, executor);
  TraceRecorder recorder(executor, recording.lane);
  const LaneMask present = first_lanes(count);
  error = executor.run(present, options.execution, &recorder);
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));
  recording.trace = recorder.trace();
  return recording;
}

}  // namespace glint
