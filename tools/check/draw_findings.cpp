#include "tools/check/draw_findings.h"

#include <cmath>
#include <set>
#include <tuple>

#include "frontend/static_checks.h"
#include "tools/check/check.h"
#include "tools/invocation/invocation.h"

namespace glint {

std::vector<CheckFinding> static_findings(const LoadedScene& loaded) {
  std::vector<CheckFinding> findings;
  for (const auto& material : loaded.materials) {
    MaterialOptions options;
    options.raw = material->material ? material->material->raw : false;
    options.vertex_colors = material->material ? material->material->vertex_colors : false;
    for (const StaticFinding& finding : check_static(material->sources, options, material->programs)) {
      findings.push_back(from_static(finding));
      findings.back().source_line = student_source_line(loaded, finding.file, finding.line);
    }
  }
  return findings;
}

bool browser_refuses(const CheckFinding& finding) {
  static const std::set<std::string> kRefused = {"webgl-loop-form", "webgl-while-loop", "webgl-index",
                                                 "frag-color-and-data"};
  return finding.error && kRefused.count(finding.kind) != 0;
}

CheckFinding draw_finding(const std::string& warning) {
  CheckFinding finding;
  finding.kind = "draw";
  finding.error = false;
  finding.has_stage = false;
  finding.message = warning;
  return finding;
}

std::string check_command(const SceneOptions& scene) { return "glint check " + scene_arguments(scene); }

class NonFiniteColourWatch::Observer : public RenderObserver {
 public:
  Observer(uint32_t colour, int height) : colour_(colour), height_(height) {}

  void begin_batch(const InvocationBatch&) override {}
  void after_instruction(uint32_t, LaneMask) override {}
  // Only the colour a fragment ends with is read.
  bool watches_instructions() const override { return false; }
  void end_batch(const InvocationBatch& batch, LaneMask finished) override {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if (((finished >> lane) & 1u) == 0) continue;
      bool finite = true;
      for (uint32_t c = 0; c < 4; ++c) finite = finite && std::isfinite(batch.executor->lanes(colour_ + c)[lane].f);
      if (finite) continue;
      ++count;
      // Reading order: the top row first, then left to right; the first mesh and triangle there.
      const ImagePixel pixel{batch.x[lane], image_row(batch.y[lane], height_)};
      const auto key = std::make_tuple(pixel.y, pixel.x, batch.mesh, batch.triangle[lane]);
      if (first.known && key >= std::make_tuple(first.pixel.y, first.pixel.x, first.mesh, first.triangle)) continue;
      first.known = true;
      first.stage = Stage::Fragment;
      first.mesh = batch.mesh;
      first.pixel = pixel;
      first.triangle = batch.triangle[lane];
    }
  }

  uint64_t count = 0;
  CheckFinding::Invocation first;

 private:
  uint32_t colour_;
  int height_;
};

NonFiniteColourWatch::NonFiniteColourWatch(const std::vector<MeshPrograms>& programs) : programs_(programs) {}
NonFiniteColourWatch::~NonFiniteColourWatch() = default;

void NonFiniteColourWatch::watch(RenderOptions& options) {
  const int height = options.height;
  options.observers = [this, height](size_t mesh, Stage stage, size_t) -> RenderObserver* {
    if (stage != Stage::Fragment || mesh >= programs_.size() || programs_[mesh].fragment == nullptr) return nullptr;
    const BuiltinRegisters& outputs = programs_[mesh].fragment->builtins;
    // The register the fragment stage writes to the framebuffer.
    const uint32_t colour = outputs.frag_color != kNoRegister ? outputs.frag_color : outputs.frag_data;
    if (colour == kNoRegister) return nullptr;
    observers_.push_back(std::make_unique<Observer>(colour, height));
    return observers_.back().get();
  };
}

std::optional<CheckFinding> NonFiniteColourWatch::finding() const {
  CheckFinding finding;
  finding.kind = check_kind_name(CheckKind::NanOrInf);
  finding.error = true;
  finding.stage = Stage::Fragment;
  for (const auto& observer : observers_) {
    if (observer->count == 0) continue;
    finding.count += observer->count;
    const CheckFinding::Invocation& first = observer->first;
    const CheckFinding::Invocation& best = finding.invocation;
    if (!best.known || std::make_tuple(first.pixel.y, first.pixel.x, first.mesh, first.triangle) <
                           std::make_tuple(best.pixel.y, best.pixel.x, best.mesh, best.triangle))
      finding.invocation = first;
  }
  if (finding.count == 0) return std::nullopt;
  finding.message = std::to_string(finding.count) + (finding.count == 1 ? " fragment" : " fragments") +
                    " wrote NaN or Inf to gl_FragColor";
  return finding;
}

namespace {

// Findings in the lecture's built-in shaders are not the student's.
bool in_built_in_shader(const CheckFinding& finding, const LoadedScene& loaded) {
  for (const auto& material : loaded.materials)
    if (material->built_in &&
        (finding.file == material->sources.vertex.file || finding.file == material->sources.fragment.file))
      return true;
  return false;
}

}  // namespace

DrawFindings::DrawFindings(const LoadedScene& loaded, const SceneOptions& scene) : loaded_(loaded), scene_(scene) {
  for (CheckFinding& finding : static_findings(loaded)) {
    if (in_built_in_shader(finding, loaded)) continue;
    (browser_refuses(finding) ? refusals_ : others_).push_back(std::move(finding));
  }
}

std::string DrawFindings::refusals_text(const std::string& draw_anyway_flag) const {
  std::string text;
  for (const CheckFinding& finding : refusals_) text += format_finding(finding) + "\n";
  text += "error: a browser refuses to compile " +
          std::string(refusals_.size() == 1 ? "this shader" : "these shaders") + ", so the page draws nothing; " +
          draw_anyway_flag + " draws it as glint runs it";
  return text;
}

void DrawFindings::count_refusals() {
  others_.insert(others_.end(), refusals_.begin(), refusals_.end());
  refusals_.clear();
}

void DrawFindings::find_non_finite_colours(const RenderResult& drawn, const RenderOptions& options) {
  if (drawn.statistics.fragments_non_finite_colour == 0) return;
  colours_ = std::make_unique<NonFiniteColourWatch>(loaded_.programs);
  RenderOptions watched = options;
  colours_->watch(watched);
  render(loaded_.scene, *loaded_.camera, loaded_.programs, watched);
}

void DrawFindings::add_draw_warnings(const std::vector<std::string>& warnings) {
  std::set<std::string> seen;
  for (const CheckFinding& finding : others_)
    if (finding.kind == "draw") seen.insert(finding.message);
  for (const std::string& warning : warnings)
    if (seen.insert(warning).second) others_.push_back(draw_finding(warning));
}

std::string DrawFindings::summary() const {
  std::string text;
  if (std::optional<CheckFinding> colours = colours_ ? colours_->finding() : std::nullopt) {
    std::vector<CheckFinding> first{*colours};
    attach_debug_commands(first, loaded_, scene_);
    const CheckFinding& finding = first.front();
    text += "warning: " + finding.message + " (stored as the driver stores them: NaN as 0)";
    if (finding.invocation.known) text += "; the first is pixel " + pixel_text(finding.invocation.pixel);
    text += "\n";
    if (!finding.command.empty()) text += "  open it: " + finding.command + "\n";
    text += "  find the operation that made it: " + check_command(scene_) + "\n";
  }
  size_t errors = 0, warnings = 0;
  for (const CheckFinding& finding : others_) (finding.error ? errors : warnings)++;
  if (errors + warnings > 0)
    text += findings_count_text(errors, warnings) + ": run " + check_command(scene_) + "\n";
  return text;
}

}  // namespace glint
