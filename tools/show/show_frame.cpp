#include "tools/show/show_frame.h"

#include <bit>
#include <cmath>
#include <functional>
#include <map>

#include "interp/op_writes.h"
#include "tools/invocation/invocation.h"

namespace glint {

namespace {

// Reads the probe's registers of every real lane as its batch ends. The
// draw's bands own disjoint rows, so observers of different bands never
// write the same pixel.
class ShowObserver : public RenderObserver {
 public:
  ShowObserver(ShowFrame& frame, const ShowProbe& probe, ShowWatch watch)
      : frame_(frame), probe_(probe), program_(probe.programs.fragment), watch_(watch) {}

  void begin_batch(const InvocationBatch& batch) override {
    executor_ = batch.executor;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      steps_[lane] = 0;
      non_finite_[lane] = NonFinite::None;
      non_finite_op_[lane] = Op::Nop;
    }
  }
  void after_instruction(uint32_t pc, LaneMask active) override {
    if (watch_.steps)
      for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) ++steps_[std::countr_zero(lanes)];
    if (!watch_.non_finite) return;
    const Instruction& instruction = program_.code[pc];
    if (op_table::kOpFacts[static_cast<size_t>(instruction.op)].writes != OpWrites::One ||
        instruction.dst >= program_.register_count() || program_.register_kinds[instruction.dst] != ScalarKind::Float)
      return;
    const Scalar* values = executor_->lanes(instruction.dst);
    for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) {
      const int lane = std::countr_zero(lanes);
      if (non_finite_[lane] != NonFinite::None || std::isfinite(values[lane].f)) continue;
      non_finite_[lane] = std::isnan(values[lane].f) ? NonFinite::Nan
                          : values[lane].f > 0       ? NonFinite::PositiveInfinity
                                                     : NonFinite::NegativeInfinity;
      non_finite_op_[lane] = instruction.op;
    }
  }
  void end_batch(const InvocationBatch& batch, LaneMask finished) override {
    const Executor& executor = *batch.executor;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if (((batch.real_lanes >> lane) & 1u) == 0) continue;
      const int row = image_row(batch.y[lane], frame_.height);
      if (batch.x[lane] < 0 || batch.x[lane] >= frame_.width || row < 0 || row >= frame_.height) continue;
      const size_t pixel = static_cast<size_t>(row) * frame_.width + batch.x[lane];
      ++frame_.fragments[pixel];
      ShowSample& sample = frame_.samples[pixel];
      if (((finished >> lane) & 1u) == 0) {
        // A discarded fragment leaves what was drawn before it.
        if (sample.state == ShowState::Background) sample.state = ShowState::Discarded;
        continue;
      }
      sample.steps = steps_[lane];
      sample.non_finite = non_finite_[lane];
      sample.non_finite_op = non_finite_op_[lane];
      if (probe_.value_register == kNoRegister) {
        sample.state = ShowState::Value;
        continue;
      }
      const int32_t executions = executor.lanes(probe_.executions_register)[lane].i;
      sample.executions = static_cast<uint32_t>(std::max(executions, 0));
      sample.state = sample.executions > 0 ? ShowState::Value : ShowState::NotReached;
      for (uint32_t c = 0; c < 4; ++c) sample.value[c] = executor.lanes(probe_.value_register + c)[lane].f;
    }
  }

 private:
  ShowFrame& frame_;
  const ShowProbe& probe_;
  const Program& program_;
  ShowWatch watch_;
  const Executor* executor_ = nullptr;
  uint64_t steps_[kBatchLanes] = {};
  NonFinite non_finite_[kBatchLanes] = {};
  Op non_finite_op_[kBatchLanes] = {};
};

using ProbeMaker = std::function<ShowProbe(const CompiledMaterial&)>;

ShowFrame draw_probed(const LoadedScene& loaded, const SceneOptions& scene, const ProbeMaker& make_probe,
                      ShowWatch watch, const std::string& what) {
  // One probe per material, found through the original fragment program.
  std::map<const Program*, std::unique_ptr<ShowProbe>> probes;
  for (const auto& material : loaded.materials) {
    if (!material->programs.ok()) continue;
    probes[&material->programs.fragment] = std::make_unique<ShowProbe>(make_probe(*material));
  }
  ShowFrame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  frame.samples.assign(static_cast<size_t>(frame.width) * frame.height, ShowSample{});
  frame.fragments.assign(frame.samples.size(), 0);
  bool typed = false;
  std::vector<MeshPrograms> programs = loaded.programs;
  std::vector<const ShowProbe*> mesh_probes(programs.size(), nullptr);
  for (size_t mesh = 0; mesh < programs.size(); ++mesh) {
    auto found = probes.find(programs[mesh].fragment);
    if (found == probes.end()) continue;
    const ShowProbe& probe = *found->second;
    if (typed && probe.type.glsl != frame.type.glsl)
      throw ShowExpressionError("--show '" + what + "' is a " + frame.type.glsl + " in one material and a " +
                                probe.type.glsl + " in another; show it for one mesh's shader at a time");
    frame.type = probe.type;
    typed = true;
    programs[mesh] = MeshPrograms{&probe.programs.vertex, &probe.programs.fragment};
    mesh_probes[mesh] = &probe;
  }
  if (!typed) throw ShowExpressionError(what + ": no mesh of the scene has a fragment shader to watch");

  RenderOptions options = loaded.render_options(scene);
  std::vector<std::unique_ptr<ShowObserver>> observers;
  options.observers = [&](size_t mesh, Stage stage, size_t) -> RenderObserver* {
    if (stage != Stage::Fragment || mesh >= mesh_probes.size() || mesh_probes[mesh] == nullptr) return nullptr;
    observers.push_back(std::make_unique<ShowObserver>(frame, *mesh_probes[mesh], watch));
    return observers.back().get();
  };
  RenderResult result = render(loaded.scene, *loaded.camera, programs, options);
  if (result.error.failed()) throw ShaderFailure(format_execution_error(result.error, loaded));
  return frame;
}

}  // namespace

ShowStatistics show_statistics(const ShowFrame& frame) {
  ShowStatistics statistics;
  double sum = 0;
  bool first = true;
  for (const ShowSample& sample : frame.samples) {
    if (sample.state == ShowState::NotReached) ++statistics.not_reached;
    if (sample.state == ShowState::Discarded) ++statistics.discarded;
    if (sample.state != ShowState::Value) continue;
    ++statistics.fragments;
    for (int c = 0; c < frame.type.components; ++c) {
      const float value = sample.value[c];
      if (std::isnan(value)) {
        ++statistics.nan;
      } else if (std::isinf(value)) {
        ++(value > 0 ? statistics.positive_infinity : statistics.negative_infinity);
      } else {
        statistics.min = first ? value : std::min<double>(statistics.min, value);
        statistics.max = first ? value : std::max<double>(statistics.max, value);
        first = false;
        sum += value;
        ++statistics.finite;
      }
    }
  }
  statistics.mean = statistics.finite > 0 ? sum / static_cast<double>(statistics.finite) : 0.0;
  return statistics;
}

ShowFrame draw_show_frame(const LoadedScene& loaded, const SceneOptions& scene, const ShowRequest& request,
                          ShowWatch watch) {
  return draw_probed(
      loaded, scene, [&](const CompiledMaterial& material) { return make_show_probe(material, request); }, watch,
      request.expression);
}

ShowFrame draw_watched_frame(const LoadedScene& loaded, const SceneOptions& scene, ShowWatch watch) {
  return draw_probed(
      loaded, scene,
      [](const CompiledMaterial& material) {
        ShowProbe probe;
        probe.type = ShowType{ShowKind::Scalar, 1, "steps"};
        probe.programs = material.programs;
        return probe;
      },
      watch, "the map");
}

ShowFrame draw_branch_frame(const LoadedScene& loaded, const SceneOptions& scene, uint32_t line) {
  return draw_probed(
      loaded, scene, [&](const CompiledMaterial& material) { return make_branch_probe(material, line); }, {},
      "--map branch:" + std::to_string(line));
}

}  // namespace glint
