#include "tools/check/draw_findings.h"

#include <set>

#include "frontend/static_checks.h"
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

void DrawFindings::add_draw_warnings(const std::vector<std::string>& warnings) {
  std::set<std::string> seen;
  for (const CheckFinding& finding : others_)
    if (finding.kind == "draw") seen.insert(finding.message);
  for (const std::string& warning : warnings)
    if (seen.insert(warning).second) others_.push_back(draw_finding(warning));
}

std::string DrawFindings::summary() const {
  std::string text;
  size_t errors = 0, warnings = 0;
  for (const CheckFinding& finding : others_) (finding.error ? errors : warnings)++;
  if (errors + warnings > 0)
    text += findings_count_text(errors, warnings) + ": run " + check_command(scene_) + "\n";
  return text;
}

}  // namespace glint
