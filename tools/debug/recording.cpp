// Recording a fragment's quad or a vertex's batch for the debugger. The draw
// is re-run exactly as `glint trace` re-runs it (pixel history, then the
// probed quad alone), so the values are the draw's own.
#include "tools/debug/recording.h"

#include <algorithm>
#include <memory>


namespace glint {

namespace {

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

Recording record_fragment(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel, int layer) {
  const PixelFragments probed = probe_pixel(loaded, scene, pixel);
  if (probed.render.error.failed()) throw ShaderFailure(format_execution_error(probed.render.error, loaded));
  const int chosen = probed.choose_layer(layer);
  const ProbedFragment& fragment = probed.fragments[static_cast<size_t>(chosen)];
  const std::string place = "pixel " + pixel_text(pixel);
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
  recording.pixel = pixel;
  recording.layer = chosen;
  recording.lane = fragment.lane;
  recording.quad_x = fragment.quad.x;
  recording.quad_y = fragment.quad.y;
  recording.coverage = fragment.quad.coverage;
  recording.triangle = fragment.triangle;
  recording.image_height = scene.height;
  recording.corner_vertices = triangle_vertices(*mesh.geometry, fragment.triangle);
  recording.unread = unread_fragment_inputs(loaded, scene, fragment);

  FragmentReplay replay(fragment, *recording.program);
  QuadObserver observer(replay.executor(), fragment.lane);
  const ExecutionError error = replay.run(&observer);
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));
  for (int k = 0; k < kQuadLanes; ++k) recording.quad[static_cast<size_t>(k)] = observer.trace(k);
  recording.trace = recording.quad[static_cast<size_t>(fragment.lane)];
  recording.quad_cursors = std::move(observer.step_cursors());
  recording.quad_cursors.push_back(observer.cursors());
  return recording;
}

Recording record_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh_index, uint32_t vertex) {
  const VertexInvocation found = find_vertex(loaded, scene, mesh_index, vertex);
  Recording recording;
  recording.stage = Stage::Vertex;
  recording.program = loaded.programs[mesh_index].vertex;
  recording.sources = sources_of(loaded, recording.program);
  recording.execution = found.options.execution;
  recording.mesh = mesh_index;
  recording.mesh_name = loaded.scene.meshes[mesh_index].name;
  recording.vertex = vertex;
  recording.lane = found.batch.lane;
  recording.description = "vertex " + std::to_string(vertex) + " of mesh " + std::to_string(mesh_index);
  recording.unread = unread_vertex_inputs(loaded, mesh_index, vertex);
  VertexReplay replay(loaded, found.vertices, found.batch);
  TraceRecorder recorder(replay.executor(), recording.lane);
  const ExecutionError error = replay.run(&recorder, found.options.execution);
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));
  recording.trace = recorder.trace();
  return recording;
}

}  // namespace glint
