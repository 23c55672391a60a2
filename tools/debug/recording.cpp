// Recording a fragment's quad or a vertex's batch for the debugger. The draw
// is re-run exactly as `glint trace` re-runs it (pixel history, then the
// probed quad alone), so the values are the draw's own.
#include "tools/debug/recording.h"

#include <algorithm>
#include <map>
#include <memory>

namespace glint {

namespace {

// Forwards one run to a recorder per chosen lane; notes, whenever the
// debugged lane begins a step, where the other lanes' traces stood; and
// gives the debugged lane the edited values as the steps they belong to begin.
class RecordingObserver : public ExecutionObserver {
 public:
  RecordingObserver(Executor& executor, const std::vector<int>& lanes, size_t debugged,
                    std::vector<RegisterEdit>& edits, FloatModel model)
      : executor_(executor), program_(executor.program()), debugged_(debugged), edits_(edits), model_(model) {
    for (int lane : lanes) recorders_.push_back(std::make_unique<TraceRecorder>(executor, lane));
    // glint check's checks, on the debugged lane alone, so that each of its steps knows what it did.
    checker_.begin_batch(executor, LaneMask{1} << debugged_trace().lane, [](int) { return LaneName{}; });
  }
  void before_instruction(uint32_t pc, LaneMask active) override {
    apply_edits(pc, active);
    for (auto& recorder : recorders_) recorder->before_instruction(pc, active);
    checker_.before_instruction(pc, active);
  }
  void after_instruction(uint32_t pc, LaneMask active) override {
    // Only a Statement (or the lane's first instruction) begins a step.
    const bool may_begin = program_.code[pc].op == Op::Statement || debugged_trace().steps.empty();
    std::array<TraceCursor, kQuadLanes> before{};
    if (may_begin) before = cursors();
    const size_t steps = debugged_trace().steps.size();
    for (auto& recorder : recorders_) recorder->after_instruction(pc, active);
    checker_.after_instruction(pc, active);
    if (debugged_trace().steps.size() != steps) {
      step_cursors_.push_back(before);
      if (steps > 0) collect_checks(steps - 1);
    }
  }
  // What the step at `position`, now done, failed: the findings whose count rose since the last step.
  void collect_checks(size_t position) {
    // Each step is a batch of its own to the checker, so a finding's count is the steps that hit it.
    checker_.end_batch(0);
    for (const DynamicFinding& finding : checker_.findings()) {
      uint64_t& seen = counts_[{finding.pc, static_cast<int>(finding.kind)}];
      if (finding.count > seen) checks_.push_back(StepCheck{position, finding.kind, finding.message});
      seen = finding.count;
    }
  }
  // The checks of every step; call once the run has ended.
  std::vector<StepCheck> checks() {
    if (!debugged_trace().steps.empty()) collect_checks(debugged_trace().steps.size() - 1);
    return checks_;
  }
  std::array<TraceCursor, kQuadLanes> cursors() const {
    std::array<TraceCursor, kQuadLanes> result{};
    for (size_t k = 0; k < recorders_.size(); ++k) {
      const Trace& trace = recorders_[k]->trace();
      result[k].steps = static_cast<uint32_t>(trace.steps.size());
      result[k].writes = trace.steps.empty() ? 0 : static_cast<uint32_t>(trace.steps.back().writes.size());
    }
    return result;
  }
  const Trace& trace(size_t k) const { return recorders_[k]->trace(); }
  std::vector<std::array<TraceCursor, kQuadLanes>>& step_cursors() { return step_cursors_; }
  bool all_edits_applied() const { return next_edit_ == edits_.size(); }

 private:
  const Trace& debugged_trace() const { return recorders_[debugged_]->trace(); }

  // An edit belongs to the state before its step runs: it is made right
  // before the instruction that begins that step (its Statement marker, or
  // the lane's first instruction), as the recorder will count steps.
  void apply_edits(uint32_t pc, LaneMask active) {
    const int lane = debugged_trace().lane;
    if (next_edit_ >= edits_.size() || ((active >> lane) & 1u) == 0) return;
    const size_t steps = debugged_trace().steps.size();
    if (steps != 0 && program_.code[pc].op != Op::Statement) return;
    while (next_edit_ < edits_.size() && edits_[next_edit_].position == steps) {
      RegisterEdit& edit = edits_[next_edit_++];
      Scalar& slot = executor_.lanes(edit.reg)[lane];
      edit.before = slot;
      slot = edit.value;
      // An Fp64 run computes from its wide registers (interp/executor.h), which the edit must reach too.
      const WideScalar* wide = executor_.wide_lanes(edit.reg);
      if (model_ == FloatModel::Fp64 && wide != nullptr) {
        WideScalar& wide_slot = const_cast<WideScalar&>(wide[lane]);
        if (program_.register_kinds[edit.reg] == ScalarKind::Float) {
          wide_slot.f = static_cast<double>(edit.value.f);
        } else {
          wide_slot.i = edit.value.i;
        }
      }
    }
  }

  Executor& executor_;
  const Program& program_;
  size_t debugged_;
  std::vector<RegisterEdit>& edits_;
  size_t next_edit_ = 0;
  FloatModel model_;
  std::vector<std::unique_ptr<TraceRecorder>> recorders_;
  std::vector<std::array<TraceCursor, kQuadLanes>> step_cursors_;
  DynamicChecker checker_{program_, DynamicCheckOptions{}};
  std::map<std::pair<uint32_t, int>, uint64_t> counts_;
  std::vector<StepCheck> checks_;
};

// The recorder saw the edited registers change without a write, so the
// first write after an edit must undo to the edited value, not the old one.
void settle_edits(Trace& trace, const std::vector<RegisterEdit>& edits) {
  std::map<uint32_t, Scalar> pending;
  size_t next = 0;
  for (size_t position = 0; position < trace.steps.size(); ++position) {
    for (; next < edits.size() && edits[next].position == position; ++next) pending[edits[next].reg] = edits[next].value;
    for (TraceWrite& write : trace.steps[position].writes) {
      const auto found = pending.find(write.reg);
      if (found == pending.end()) continue;
      write.before = found->second;
      pending.erase(found);
    }
  }
}

// Runs the recording's invocation under recorders and fills in its traces,
// its budget stop and its edits. False, with the recording untouched, when
// an edit's position was not reached.
bool run_recording(Recording& recording, std::vector<RegisterEdit> edits) {
  ExecutionOptions execution = recording.execution;
  const uint64_t draw_budget = execution.step_budget;
  execution.step_budget = std::min(draw_budget, kRecordingLimit);
  std::stable_sort(edits.begin(), edits.end(),
                   [](const RegisterEdit& a, const RegisterEdit& b) { return a.position < b.position; });

  const bool fragment = recording.stage == Stage::Fragment;
  std::unique_ptr<FragmentReplay> fragment_replay;
  std::unique_ptr<VertexReplay> vertex_replay;
  std::vector<int> lanes;
  size_t debugged = 0;
  Executor* executor;
  if (fragment) {
    fragment_replay = std::make_unique<FragmentReplay>(*recording.fragment, *recording.program);
    executor = &fragment_replay->executor();
    for (int k = 0; k < kQuadLanes; ++k) lanes.push_back(k);
    debugged = static_cast<size_t>(recording.lane);
  } else {
    const VertexInvocation& found = *recording.vertex_invocation;
    vertex_replay = std::make_unique<VertexReplay>(*recording.loaded, found.vertices, found.batch);
    executor = &vertex_replay->executor();
    lanes.push_back(recording.lane);
  }
  RecordingObserver observer(*executor, lanes, debugged, edits, execution.float_model);
  const ExecutionError error = fragment ? fragment_replay->run(&observer, &execution)
                                        : vertex_replay->run(&observer, execution);
  if (!observer.all_edits_applied()) return false;

  Trace trace = observer.trace(debugged);
  recording.stop = BudgetStop{};
  if (error.failed()) {
    // The statement it stopped in ran only in part; the stop is before it, where every value is whole.
    recording.stop.stopped = true;
    recording.stop.budget = execution.step_budget;
    recording.stop.draw_budget = draw_budget;
    recording.stop.where = error.where;
    if (!trace.steps.empty()) {
      recording.stop.step = std::move(trace.steps.back());
      recording.stop.step.writes.clear();
      trace.steps.pop_back();
    }
  }
  settle_edits(trace, edits);
  recording.checks = observer.checks();
  recording.trace = std::move(trace);
  recording.edits = std::move(edits);
  if (fragment) {
    // The debugged lane's registers are the session's own; only its neighbours' traces are kept here.
    for (int k = 0; k < kQuadLanes; ++k) {
      recording.quad[static_cast<size_t>(k)] = k == recording.lane ? Trace{} : observer.trace(static_cast<size_t>(k));
    }
    recording.quad_cursors = std::move(observer.step_cursors());
    if (!recording.stop.stopped) recording.quad_cursors.push_back(observer.cursors());
    recording.quad_cursors.resize(recording.trace.steps.size() + 1, observer.cursors());
  }
  return true;
}

MaterialOptions material_of(const LoadedScene& loaded, const Program* program) {
  MaterialOptions options;
  for (const auto& material : loaded.materials) {
    if (&material->programs.vertex != program && &material->programs.fragment != program) continue;
    options.raw = material->material->raw;
    options.vertex_colors = material->material->vertex_colors;
  }
  return options;
}

// The mesh whose vertex shader is the one that stopped, for the command that opens one of its vertices.
size_t mesh_of_error(const LoadedScene& loaded, const ExecutionError& error) {
  for (size_t i = 0; i < loaded.programs.size(); ++i) {
    const Program* vertex = loaded.programs[i].vertex;
    if (vertex != nullptr && std::find(vertex->files.begin(), vertex->files.end(), error.file) != vertex->files.end()) {
      return i;
    }
  }
  return 0;
}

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
  PixelFragments probed = probe_pixel(loaded, scene, pixel);
  std::string draw_error;
  if (probed.render.error.failed()) {
    const ExecutionError& error = probed.render.error;
    if (error.stage != Stage::Fragment) {
      throw ShaderFailure(format_execution_error(error, loaded) + "\n  " +
                          debug_vertex_command(scene, 0, mesh_of_error(loaded, error)) +
                          " opens one of its vertices where the budget stopped it");
    }
    // The draw stopped at the first batch that ran out, most likely before this pixel.
    draw_error = error.message;
    probed = probe_pixel_unshaded(loaded, scene, pixel);
    if (probed.render.error.failed()) throw ShaderFailure(format_execution_error(probed.render.error, loaded));
  }
  const int chosen = probed.choose_layer(layer);
  auto fragment = std::make_shared<const ProbedFragment>(probed.fragments[static_cast<size_t>(chosen)]);
  const std::string place = "pixel " + pixel_text(pixel);
  if (fragment->start_registers.empty()) {
    throw UsageError("the fragment at " + place + " was never shaded: the early depth test hid its whole quad");
  }
  const Mesh& mesh = loaded.scene.meshes[fragment->mesh];
  Recording recording;
  recording.stage = Stage::Fragment;
  recording.loaded = &loaded;
  recording.program = loaded.programs[fragment->mesh].fragment;
  recording.sources = sources_of(loaded, recording.program);
  recording.material = material_of(loaded, recording.program);
  recording.execution = fragment->execution;
  recording.mesh = fragment->mesh;
  recording.mesh_name = mesh.name;
  recording.description = "fragment at " + place;
  recording.pixel = pixel;
  recording.layer = chosen;
  recording.lane = fragment->lane;
  recording.quad_x = fragment->quad.x;
  recording.quad_y = fragment->quad.y;
  recording.coverage = fragment->quad.coverage;
  recording.primitive = mesh.primitive;
  recording.triangle = fragment->triangle;
  recording.image_height = scene.height;
  recording.corner_vertices = primitive_vertices(*mesh.geometry, mesh.primitive, fragment->triangle);
  recording.unread = unread_fragment_inputs(loaded, scene, *fragment);
  recording.draw_stopped = !draw_error.empty();
  recording.draw_error = draw_error;
  recording.draw_warnings = probed.render.warnings;
  recording.fragment = std::move(fragment);
  run_recording(recording, {});
  return recording;
}

Recording record_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh_index, uint32_t vertex) {
  auto found = std::make_shared<const VertexInvocation>(find_vertex(loaded, scene, mesh_index, vertex, true));
  Recording recording;
  recording.stage = Stage::Vertex;
  recording.loaded = &loaded;
  recording.program = loaded.programs[mesh_index].vertex;
  recording.sources = sources_of(loaded, recording.program);
  recording.material = material_of(loaded, recording.program);
  recording.execution = found->options.execution;
  recording.mesh = mesh_index;
  recording.mesh_name = loaded.scene.meshes[mesh_index].name;
  recording.vertex = vertex;
  recording.lane = found->batch.lane;
  recording.description = "vertex " + std::to_string(vertex) + " of mesh " + std::to_string(mesh_index);
  recording.unread = unread_vertex_inputs(loaded, mesh_index, vertex);
  recording.vertex_invocation = std::move(found);
  run_recording(recording, {});
  return recording;
}

bool replay_with_edits(Recording& recording, std::vector<RegisterEdit> edits) {
  return run_recording(recording, std::move(edits));
}

ImagePixel quad_lane_pixel(const Recording& recording, int lane) {
  ImagePixel pixel;
  pixel.x = recording.quad_x + (lane & 1);
  pixel.y = image_row(recording.quad_y + (lane >> 1), recording.image_height);
  return pixel;
}

bool quad_lane_covered(const Recording& recording, int lane) { return ((recording.coverage >> lane) & 1) != 0; }

const TraceStep* quad_lane_step(const Recording& recording, int lane, size_t position) {
  if (lane == recording.lane) return position < recording.trace.steps.size() ? &recording.trace.steps[position] : nullptr;
  if (position >= recording.quad_cursors.size()) return nullptr;
  const TraceCursor& cursor = recording.quad_cursors[position][static_cast<size_t>(lane)];
  const std::vector<TraceStep>& steps = recording.quad[static_cast<size_t>(lane)].steps;
  if (cursor.steps == 0 || cursor.steps > steps.size()) return nullptr;
  return &steps[cursor.steps - 1];
}

}  // namespace glint
