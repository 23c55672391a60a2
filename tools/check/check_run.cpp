// The RenderObserver that feeds a DynamicChecker and names each lane.
#include "tools/check/check_run.h"

#include <map>
#include <memory>
#include <mutex>

namespace glint {

namespace {

// The invocations findings name as examples, shared by every observer of a
// run (bands run at once); a lane's tag is its index here.
class ExampleInvocations {
 public:
  uint64_t add(const CheckFinding::Invocation& invocation) {
    std::lock_guard<std::mutex> lock(mutex_);
    invocations_.push_back(invocation);
    return invocations_.size() - 1;
  }
  CheckFinding::Invocation at(uint64_t tag) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return tag < invocations_.size() ? invocations_[tag] : CheckFinding::Invocation{};
  }

 private:
  mutable std::mutex mutex_;
  std::vector<CheckFinding::Invocation> invocations_;
};

class CheckObserver : public RenderObserver {
 public:
  CheckObserver(const Program& program, const DynamicCheckOptions& options, int height,
                ExampleInvocations& examples)
      : checker_(program, options), height_(height), examples_(examples) {}

  void begin_batch(const InvocationBatch& batch) override {
    batch_ = batch;
    checker_.begin_batch(*batch.executor, batch.real_lanes, [this](int lane) { return name(lane); });
  }
  void end_batch(const InvocationBatch&, LaneMask finished) override { checker_.end_batch(finished); }
  void before_instruction(uint32_t pc, LaneMask active) override { checker_.before_instruction(pc, active); }
  void after_instruction(uint32_t pc, LaneMask active) override { checker_.after_instruction(pc, active); }

  DynamicChecker& checker() { return checker_; }

 private:
  // Pixels as users read them: image coordinates, origin top left.
  LaneName name(int lane) const {
    CheckFinding::Invocation invocation;
    invocation.known = true;
    invocation.stage = batch_.stage;
    invocation.mesh = batch_.mesh;
    if (batch_.stage == Stage::Vertex) {
      invocation.vertex = batch_.vertex[lane];
      return LaneName{"vertex " + std::to_string(invocation.vertex), examples_.add(invocation)};
    }
    invocation.pixel = ImagePixel{batch_.x[lane], image_row(batch_.y[lane], height_)};
    invocation.triangle = batch_.triangle[lane];
    return LaneName{"pixel " + pixel_text(invocation.pixel), examples_.add(invocation)};
  }

  DynamicChecker checker_;
  InvocationBatch batch_;
  int height_;
  ExampleInvocations& examples_;
};

DynamicCheckOptions checker_options(const Program& program, const DynamicRunOptions& run) {
  DynamicCheckOptions options;
  options.shadow_fp64 = run.shadow_fp64;
  options.level_threshold = run.level_threshold;
  options.ulps_threshold = run.ulps_threshold;
  options.measure_statements = run.measure_statements;
  if (program.stage == Stage::Fragment) {
    const uint32_t color = program.builtins.frag_color != kNoRegister ? program.builtins.frag_color
                                                                      : program.builtins.frag_data;
    if (color != kNoRegister) {
      for (uint32_t c = 0; c < 4; ++c) options.output_registers.push_back(color + c);
    }
  } else {
    if (program.builtins.position != kNoRegister) {
      for (uint32_t c = 0; c < 4; ++c) options.output_registers.push_back(program.builtins.position + c);
    }
    for (const Variable& varying : program.varyings) {
      if (varying.first_register == kNoRegister) continue;
      for (uint32_t c = 0; c < varying.type.register_count(); ++c) {
        options.output_registers.push_back(varying.first_register + c);
      }
    }
  }
  return options;
}

}  // namespace

DynamicRunResult run_dynamic_checks(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                                    RenderOptions options, const DynamicRunOptions& run) {
  std::vector<std::unique_ptr<CheckObserver>> observers;
  std::vector<const Program*> watched;
  ExampleInvocations examples;
  options.observers = [&](size_t mesh, Stage stage, size_t) -> RenderObserver* {
    if (mesh >= programs.size()) return nullptr;
    const Program* program = stage == Stage::Vertex ? programs[mesh].vertex : programs[mesh].fragment;
    if (program == nullptr) return nullptr;
    observers.push_back(
        std::make_unique<CheckObserver>(*program, checker_options(*program, run), options.height, examples));
    watched.push_back(program);
    return observers.back().get();
  };
  DynamicRunResult result;
  result.render = render(scene, camera, programs, options);

  // One checker per Program: the first of its observers takes the others' findings.
  std::map<const Program*, DynamicChecker*> merged;
  for (size_t i = 0; i < observers.size(); ++i) {
    auto [it, inserted] = merged.try_emplace(watched[i], &observers[i]->checker());
    if (!inserted) it->second->merge(observers[i]->checker());
  }
  for (const auto& [program, checker] : merged) {
    for (const DynamicFinding& finding : checker->findings()) {
      result.findings.push_back(from_dynamic(finding, *program, run.scenario));
      if (!finding.example.empty()) result.findings.back().invocation = examples.at(finding.example_tag);
    }
  }
  const ExecutionError& error = result.render.error;
  if (error.failed()) {
    CheckFinding finding;
    finding.kind = check_kind_name(CheckKind::StepBudget);
    finding.error = true;
    finding.file = error.file;
    finding.line = error.where.line;
    finding.column = error.where.column;
    finding.stage = error.stage;
    finding.count = 1;
    finding.message = std::string(stage_name(error.stage)) + " shader stopped: " + error.message;
    finding.hint = "make sure every loop ends; raise --step-budget if this much work is intended";
    finding.scenario = run.scenario;
    result.findings.push_back(finding);
  }
  return result;
}

}  // namespace glint
