#include "tools/check/check.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <map>
#include <tuple>

#include "runtime/pipeline/worker_pool.h"
#include "tools/check/check_extras.h"
#include "tools/check/check_run.h"
#include "tools/scene/stress_cases.h"
#include "tools/check/draw_findings.h"
#include "tools/scene/error_plot.h"
#include "tools/scene/output_file.h"

namespace glint {

namespace {

RenderOptions stress_options(const RenderOptions& scene_options, const std::string& stress_size) {
  RenderOptions options = scene_options;
  const size_t x = stress_size.find_first_of("xX");
  try {
    options.width = std::stoi(stress_size.substr(0, x));
    options.height = std::stoi(stress_size.substr(x + 1));
  } catch (const std::exception&) {
    throw UsageError("--stress-size must be WIDTHxHEIGHT, e.g. 160x160 (got '" + stress_size + "')");
  }
  if (x == std::string::npos || options.width < 1 || options.height < 1 || options.width > 4096 ||
      options.height > 4096) {
    throw UsageError("--stress-size must be WIDTHxHEIGHT with sides 1..4096 (got '" + stress_size + "')");
  }
  return options;
}

void run_stress(const LoadedScene& loaded, const RenderOptions& scene_options, const CheckOptions& check,
                std::vector<CheckFinding>& findings, CheckExtras& extras) {
  const RenderOptions options = stress_options(scene_options, check.stress_size);
  std::vector<StressCase> cases = make_stress_cases(loaded.scene, *loaded.camera, loaded.programs, extras.notes);
  // The cases are independent scenes: they are drawn side by side, one per
  // core, and gathered in their own order, so the report is the same. The
  // precision report times each mode, so its cases are drawn one at a time.
  struct CaseResult {
    std::vector<CheckFinding> findings;
    nlohmann::json precision = nlohmann::json::array();
  };
  std::vector<CaseResult> results(cases.size());
  std::atomic<size_t> next{0};
  auto draw_cases = [&](size_t) {
    for (size_t index = next++; index < cases.size(); index = next++) {
      const StressCase& stress = cases[index];
      DynamicRunOptions run;
      run.shadow_fp64 = true;
      run.level_threshold = check.threshold;
      run.ulps_threshold = check.ulps;
      run.measure_statements = check.precision;
      run.scenario = stress.name;
      DynamicRunResult result = run_dynamic_checks(stress.scene, stress.camera, stress.programs, options, run);
      for (CheckFinding& finding : result.findings) {
        finding.example =
            finding.example.empty() ? stress.description : finding.example + " [" + stress.description + "]";
        results[index].findings.push_back(std::move(finding));
      }
      if (!check.precision) continue;
      for (nlohmann::json& row :
           precision_report(stress.scene, stress.camera, stress.programs, options, check.threshold)) {
        row["case"] = stress.name;
        results[index].precision.push_back(row);
      }
    }
  };
  const size_t workers =
      check.precision ? 1 : std::min<size_t>(cases.size(), std::max(1u, std::thread::hardware_concurrency()));
  WorkerPool pool(static_cast<int>(std::max<size_t>(workers, 1)));
  pool.run(std::max<size_t>(workers, 1), draw_cases);
  for (CaseResult& result : results) {
    for (CheckFinding& finding : result.findings) findings.push_back(std::move(finding));
    for (nlohmann::json& row : result.precision) extras.precision.push_back(row);
  }
}

// A stress finding's invocation opens in its case's scene, drawn at the
// stress size: glint debug ... --stress CASE --pixel X,Y.
void attach_stress_commands(std::vector<CheckFinding>& findings, const SceneOptions& scene, const RenderOptions& size) {
  std::map<std::string, std::vector<CheckFinding*>> by_case;
  for (CheckFinding& finding : findings)
    if (finding.invocation.known && !finding.scenario.empty()) by_case[finding.scenario].push_back(&finding);
  for (const auto& [name, in_case] : by_case) {
    SceneOptions options = scene;
    options.stress_case = name;
    options.width = size.width;
    options.height = size.height;
    options.size = std::to_string(size.width) + "x" + std::to_string(size.height);
    options.quiet = true;
    const LoadedScene loaded = load_scene_input(options);
    std::vector<CheckFinding> opened;
    for (const CheckFinding* finding : in_case) {
      opened.push_back(*finding);
      opened.back().scenario.clear();
    }
    attach_debug_commands(opened, loaded, options);
    for (size_t i = 0; i < in_case.size(); ++i) in_case[i]->command = opened[i].command;
  }
}

// Moves the precision report's per-line measures out of the findings,
// keeping for each line and kind the case that measured most (for a
// departure, the most invocations), ordered by kind, file and line.
std::vector<CheckFinding> take_statements(std::vector<CheckFinding>& findings) {
  std::map<std::tuple<std::string, std::string, uint32_t, int>, CheckFinding> rows;
  std::vector<CheckFinding> kept;
  for (CheckFinding& finding : findings) {
    if (!is_statement_measure(finding)) {
      kept.push_back(std::move(finding));
      continue;
    }
    const auto key = std::make_tuple(finding.kind, finding.file, finding.line, static_cast<int>(finding.stage));
    auto [it, inserted] = rows.try_emplace(key, finding);
    const bool departure = finding.kind == check_kind_name(CheckKind::UlpDeparture);
    if (!inserted && (departure ? finding.count > it->second.count : finding.measure > it->second.measure))
      it->second = finding;
  }
  findings = std::move(kept);
  std::vector<CheckFinding> statements;
  for (auto& [key, row] : rows) statements.push_back(std::move(row));
  return statements;
}

// The precision report as a chart: each case's fp16 (mediump) and fp32
// (highp) error against fp64, over the run time of that mode.
void write_precision_plot(const nlohmann::json& rows, const std::string& path) {
  std::vector<PlotPoint> points;
  for (const nlohmann::json& row : rows) {
    const std::string model = row.value("model", "");
    if (model == "fp64") continue;
    const std::string name = row.value("case", "scene");
    points.push_back({name + (model == "mediump" ? " fp16" : " fp32"), row.value("milliseconds", 0.0),
                      row.value("max_levels", 0.0)});
  }
  int width = 0, height = 0;
  const std::vector<uint8_t> image = draw_error_plot(points, "glint check --precision-report", "run time (ms)",
                                                     "max error vs fp64 (8-bit levels, log)", width, height);
  write_png_replacing(path, width, height, image);
}

}  // namespace

CheckResult run_check(const LoadedScene& loaded, const SceneOptions& scene, const CheckOptions& check) {
  // Refused before anything is drawn: the plot never replaces an input.
  if (!check.precision_plot.empty()) check_output_path(check.precision_plot, loaded.inputs);
  CheckResult result;
  std::vector<CheckFinding>& findings = result.findings;
  findings = static_findings(loaded);
  if (loaded.ok() && !check.static_only) {
    RenderOptions options = loaded.render_options(scene);
    options.threads = check.threads;
    DynamicRunOptions run;
    run.level_threshold = check.threshold;
    DynamicRunResult dynamic = run_dynamic_checks(loaded.scene, *loaded.camera, loaded.programs, options, run);
    findings.insert(findings.end(), dynamic.findings.begin(), dynamic.findings.end());
    for (const std::string& warning : dynamic.render.warnings) findings.push_back(draw_finding(warning));
    if (check.explain) {
      Explanation explanation = explain_run(loaded, dynamic.render.statistics);
      result.extras.explain = explanation.lines;
      result.extras.explain_json = explanation.json;
    }
    if (check.precision) {
      result.extras.precision = precision_report(loaded.scene, *loaded.camera, loaded.programs, options, check.threshold);
      // The scene as given drawn again with the fp64 shadow, for the table of statements.
      DynamicRunOptions shadow = run;
      shadow.shadow_fp64 = true;
      shadow.ulps_threshold = check.ulps;
      shadow.measure_statements = true;
      for (CheckFinding& finding : run_dynamic_checks(loaded.scene, *loaded.camera, loaded.programs, options, shadow).findings)
        if (is_statement_measure(finding)) findings.push_back(std::move(finding));
    }
    if (check.stress) run_stress(loaded, options, check, findings, result.extras);
  } else if (!loaded.ok()) {
    result.extras.notes.push_back("the shaders do not compile, so they were not run");
  }
  if (check.precision && !check.precision_plot.empty() && result.extras.precision.is_array())
    write_precision_plot(result.extras.precision, check.precision_plot);
  std::vector<CheckFinding> statements = take_statements(findings);
  if (check.precision) {
    for (CheckFinding& row : statements) {
      row.source_line = student_source_line(loaded, row.file, row.line);
      name_expression(row);
    }
    attach_debug_commands(statements, loaded, scene);
    if (check.stress && loaded.ok() && !check.static_only)
      attach_stress_commands(statements, scene, stress_options(loaded.render_options(scene), check.stress_size));
    result.extras.statements = std::move(statements);
    result.extras.ulps_threshold = check.ulps;
  }
  merge_duplicates(findings);
  std::stable_sort(findings.begin(), findings.end(), [](const CheckFinding& a, const CheckFinding& b) {
    if (a.scenario != b.scenario) return a.scenario < b.scenario;
    // What the draw says of the scene, which has no file, after the shaders' lines.
    if (a.file.empty() != b.file.empty()) return b.file.empty();
    if (a.file != b.file) return a.file < b.file;
    return a.line < b.line;
  });
  for (CheckFinding& finding : findings) {
    if (finding.source_line.empty()) finding.source_line = student_source_line(loaded, finding.file, finding.line);
    name_expression(finding);
  }
  attach_debug_commands(findings, loaded, scene);
  if (check.stress && loaded.ok() && !check.static_only)
    attach_stress_commands(findings, scene, stress_options(loaded.render_options(scene), check.stress_size));
  return result;
}

void attach_debug_commands(std::vector<CheckFinding>& findings, const LoadedScene& loaded, const SceneOptions& scene) {
  std::map<std::pair<int, int>, PixelFragments> probed;
  for (CheckFinding& finding : findings) {
    // A stress case draws another scene: its invocations cannot be opened in this one.
    if (!finding.invocation.known || !finding.scenario.empty()) continue;
    const CheckFinding::Invocation& invocation = finding.invocation;
    if (invocation.stage == Stage::Vertex) {
      finding.command = debug_vertex_command(scene, invocation.vertex, invocation.mesh);
      continue;
    }
    const std::pair<int, int> key{invocation.pixel.x, invocation.pixel.y};
    auto found = probed.find(key);
    if (found == probed.end()) found = probed.emplace(key, probe_pixel(loaded, scene, invocation.pixel)).first;
    const PixelFragments& pixel = found->second;
    const int layer = layer_of_triangle(pixel, invocation.mesh, invocation.triangle);
    if (layer < 0) continue;
    finding.command = debug_pixel_command(scene, invocation.pixel, layer == pixel.default_layer() ? -1 : layer);
  }
}

}  // namespace glint
