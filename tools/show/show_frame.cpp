#include "tools/show/show_frame.h"

#include <bit>
#include <cmath>
#include <functional>
#include <map>

#include "interp/defined_values.h"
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
      : frame_(frame), probe_(probe), program_(probe.programs.fragment), watch_(watch) {
    if (watch_.undefined_behaviour) checker_ = std::make_unique<DynamicChecker>(program_, DynamicCheckOptions{});
    if (watch_.definedness && probe_.value_register != kNoRegister && probe_.may_read_unassigned)
      defined_ = std::make_unique<DefinedValues>(program_);
  }

  // Every value is read per lane; no lane needs its quad or triangle.
  bool takes_packed_pixels() const override { return true; }
  // The probe's value is read as the batch ends; the maps and whether the
  // value was assigned follow the instructions.
  bool watches_instructions() const override { return watch_.steps || checker_ != nullptr || defined_ != nullptr; }
  void begin_batch(const InvocationBatch& batch) override {
    executor_ = batch.executor;
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      steps_[lane] = 0;
      non_finite_[lane] = NonFinite::None;
      non_finite_op_[lane] = Op::Nop;
    }
    // The map colours by cause, not by example, so lanes need no names.
    if (checker_) checker_->begin_batch(*executor_, batch.real_lanes, [](int) { return LaneName{}; });
    if (defined_) defined_->begin_batch(*executor_);
  }
  void before_instruction(uint32_t pc, LaneMask active) override {
    if (checker_) checker_->before_instruction(pc, active);
    if (defined_) defined_->before_instruction(pc, active);
  }
  void after_instruction(uint32_t pc, LaneMask active) override {
    if (watch_.steps)
      for (LaneMask lanes = active; lanes != 0; lanes &= lanes - 1) ++steps_[std::countr_zero(lanes)];
    if (!checker_) return;
    checker_->after_instruction(pc, active);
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
      if (checker_) {
        const DynamicChecker::LaneHit& hit = checker_->first_hit(lane);
        sample.hit = hit.hit;
        sample.hit_kind = hit.kind;
        sample.hit_line = hit.where.line;
      }
      if (probe_.value_register == kNoRegister) {
        sample.state = ShowState::Value;
        continue;
      }
      const int32_t executions = executor.lanes(probe_.executions_register)[lane].i;
      sample.executions = static_cast<uint32_t>(std::max(executions, 0));
      sample.state = sample.executions > 0 ? ShowState::Value : ShowState::NotReached;
      // Only the probe writes its value, so its definedness is that of the last value it stored.
      if (sample.state == ShowState::Value && defined_) {
        LaneMask defined = ~LaneMask{0};
        for (uint32_t c = 0; c < 4; ++c) defined &= defined_->defined(probe_.value_register + c);
        if (((defined >> lane) & 1u) == 0) sample.state = ShowState::NotAssigned;
      }
      for (uint32_t c = 0; c < 4; ++c) sample.value[c] = executor.lanes(probe_.value_register + c)[lane].f;
    }
    if (checker_) checker_->end_batch(finished);
  }

 private:
  ShowFrame& frame_;
  const ShowProbe& probe_;
  const Program& program_;
  ShowWatch watch_;
  const Executor* executor_ = nullptr;
  std::unique_ptr<DynamicChecker> checker_;
  std::unique_ptr<DefinedValues> defined_;
  uint64_t steps_[kBatchLanes] = {};
  NonFinite non_finite_[kBatchLanes] = {};
  Op non_finite_op_[kBatchLanes] = {};
};

// A fragment-stage value is followed to see whether it was assigned; a
// vertex-stage one arrives as a varying, which every fragment has.
ShowWatch expression_watch(ShowWatch watch, const ShowRequest& request) {
  watch.definedness = request.stage == Stage::Fragment;
  return watch;
}

}  // namespace

struct ShowRenderer::Probes {
  // One probe per material, found through the original fragment program.
  std::map<const Program*, std::unique_ptr<ShowProbe>> by_program;
  std::vector<MeshPrograms> programs;         // the scene's, probed
  std::vector<const ShowProbe*> mesh_probes;  // per mesh; null for a mesh not probed
  std::vector<std::unique_ptr<ShowObserver>> observers;
};

ShowRenderer::ShowRenderer(const LoadedScene& loaded, RenderOptions options, const ProbeMaker& make_probe,
                           ShowWatch watch, const std::string& what)
    : loaded_(loaded), probes_(std::make_unique<Probes>()) {
  for (const auto& material : loaded.materials) {
    if (!material->programs.ok()) continue;
    probes_->by_program[&material->programs.fragment] = std::make_unique<ShowProbe>(make_probe(*material));
  }
  frame_.width = options.width;
  frame_.height = options.height;
  bool typed = false;
  probes_->programs = loaded.programs;
  probes_->mesh_probes.assign(probes_->programs.size(), nullptr);
  for (size_t mesh = 0; mesh < probes_->programs.size(); ++mesh) {
    auto found = probes_->by_program.find(probes_->programs[mesh].fragment);
    if (found == probes_->by_program.end()) continue;
    const ShowProbe& probe = *found->second;
    if (typed && probe.type.glsl != frame_.type.glsl)
      throw ShowExpressionError("--show '" + what + "' is a " + frame_.type.glsl + " in one material and a " +
                                probe.type.glsl + " in another; show it for one mesh's shader at a time");
    frame_.type = probe.type;
    typed = true;
    if (probe.vertex_may_read_unassigned && frame_.notes.empty())
      frame_.notes.push_back("on some path the vertex shader may compute '" + what +
                             "' from a variable it never assigned; glint does not follow that per vertex, so a "
                             "fragment of such a vertex may show another vertex's leftover");
    probes_->programs[mesh] = MeshPrograms{&probe.programs.vertex, &probe.programs.fragment};
    probes_->mesh_probes[mesh] = &probe;
  }
  if (!typed) throw ShowExpressionError(what + ": no mesh of the scene has a fragment shader to watch");
  options.observers = [this, watch](size_t mesh, Stage stage, size_t) -> RenderObserver* {
    const std::vector<const ShowProbe*>& probes = probes_->mesh_probes;
    if (stage != Stage::Fragment || mesh >= probes.size() || probes[mesh] == nullptr) return nullptr;
    probes_->observers.push_back(std::make_unique<ShowObserver>(frame_, *probes[mesh], watch));
    return probes_->observers.back().get();
  };
  renderer_ = std::make_unique<Renderer>(options);
}

ShowRenderer::ShowRenderer(const LoadedScene& loaded, const RenderOptions& options, const ShowRequest& request,
                           ShowWatch watch)
    : ShowRenderer(
          loaded, options, [&](const CompiledMaterial& material) { return make_show_probe(material, request); },
          expression_watch(watch, request), request.expression) {}

ShowRenderer::~ShowRenderer() = default;

const ShowFrame& ShowRenderer::draw() {
  frame_.samples.assign(static_cast<size_t>(frame_.width) * frame_.height, ShowSample{});
  frame_.fragments.assign(frame_.samples.size(), 0);
  probes_->observers.clear();
  const RenderResult& result = renderer_->draw(loaded_.scene, *loaded_.camera, probes_->programs);
  if (result.error.failed()) throw ShaderFailure(format_execution_error(result.error, loaded_));
  return frame_;
}

ShowStatistics show_statistics(const ShowFrame& frame) {
  ShowStatistics statistics;
  double sum = 0;
  bool first = true;
  for (const ShowSample& sample : frame.samples) {
    if (sample.state == ShowState::NotReached) ++statistics.not_reached;
    if (sample.state == ShowState::NotAssigned) ++statistics.not_assigned;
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
  return ShowRenderer(loaded, loaded.render_options(scene), request, watch).draw();
}

ShowFrame draw_watched_frame(const LoadedScene& loaded, const SceneOptions& scene, ShowWatch watch) {
  return ShowRenderer(
             loaded, loaded.render_options(scene),
             [](const CompiledMaterial& material) {
               ShowProbe probe;
               probe.type = ShowType{ShowKind::Scalar, 1, "steps"};
               probe.programs = material.programs;
               return probe;
             },
             watch, "the map")
      .draw();
}

ShowFrame draw_branch_frame(const LoadedScene& loaded, const SceneOptions& scene, uint32_t line) {
  return ShowRenderer(
             loaded, loaded.render_options(scene),
             [&](const CompiledMaterial& material) { return make_branch_probe(material, line); }, {},
             "--map branch:" + std::to_string(line))
      .draw();
}

}  // namespace glint
