// glint check: static checks (WebGL rules, interface, flow), then the
// scene drawn with the dynamic checker on every invocation; --stress adds
// generated hostile inputs with an fp64 shadow, --precision-report compares
// fp16/fp32/fp64 renders, --explain lists what the run pruned.
#include <algorithm>
#include <iostream>
#include <memory>

#include "tools/check/check_extras.h"
#include "tools/check/check_report.h"
#include "tools/check/check_run.h"
#include "tools/check/check_stress.h"
#include "cli/commands.h"
#include "tools/scene/scene_input.h"
#include "frontend/static_checks.h"

namespace glint {

namespace {

struct CheckCommand {
  SceneOptions scene;
  bool json = false;
  bool strict = false;
  bool stress = false;
  bool precision = false;
  bool explain = false;
  bool static_only = false;
  double threshold = 2.0;
  std::string stress_size = "160x160";
  int threads = 1;

  int run() {
    LoadedScene loaded = load_scene_input(scene);
    std::vector<CheckFinding> findings;
    for (const auto& material : loaded.materials) {
      MaterialOptions options;
      options.raw = material->material ? material->material->raw : false;
      options.vertex_colors = material->material ? material->material->vertex_colors : false;
      for (const StaticFinding& finding : check_static(material->sources, options, material->programs)) {
        findings.push_back(from_static(finding));
      }
    }
    CheckExtras extras;
    if (loaded.ok() && !static_only) {
      RenderOptions options = loaded.render_options(scene);
      options.threads = threads;
      DynamicRunOptions run;
      run.level_threshold = threshold;
      DynamicRunResult result = run_dynamic_checks(loaded.scene, *loaded.camera, loaded.programs, options, run);
      findings.insert(findings.end(), result.findings.begin(), result.findings.end());
      if (explain) {
        Explanation explanation = explain_run(loaded, result.render.statistics);
        extras.explain = explanation.lines;
        extras.explain_json = explanation.json;
      }
      if (stress) run_stress(loaded, options, findings, extras);
      if (precision) extras.precision = precision_report(loaded, options, threshold);
    } else if (!loaded.ok()) {
      extras.notes.push_back("the shaders do not compile, so they were not run");
    }
    merge_duplicates(findings);
    std::stable_sort(findings.begin(), findings.end(), [](const CheckFinding& a, const CheckFinding& b) {
      if (a.scenario != b.scenario) return a.scenario < b.scenario;
      if (a.file != b.file) return a.file < b.file;
      return a.line < b.line;
    });
    if (json) {
      std::cout << format_json(findings, extras).dump(2) << "\n";
    } else {
      std::cout << format_text(findings, extras);
    }
    return exit_code_for(findings, strict);
  }

  void run_stress(const LoadedScene& loaded, const RenderOptions& scene_options, std::vector<CheckFinding>& findings,
                  CheckExtras& extras) {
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
    for (StressCase& stress : make_stress_cases(loaded.scene, *loaded.camera, loaded.programs, extras.notes)) {
      DynamicRunOptions run;
      run.shadow_fp64 = true;
      run.level_threshold = threshold;
      run.scenario = stress.name;
      DynamicRunResult result = run_dynamic_checks(stress.scene, stress.camera, stress.programs, options, run);
      for (CheckFinding& finding : result.findings) {
        finding.example = finding.example.empty() ? stress.description : finding.example + " [" + stress.description + "]";
        findings.push_back(finding);
      }
    }
  }
};

}  // namespace

void register_check_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<CheckCommand>();
  CLI::App* check = app.add_subcommand("check", "validate shaders: WebGL rules, undefined behaviour, numerical stability");
  add_scene_options(*check, command->scene);
  check->add_flag("--json", command->json, "print the findings as JSON");
  check->add_flag("--strict", command->strict, "exit 1 on warnings too");
  check->add_flag("--stress", command->stress,
                  "also run generated hostile inputs (light on the surface, grazing view, extreme shininess and "
                  "matrices, denormals) with an fp64 shadow");
  check->add_option("--stress-size", command->stress_size, "image size of the stress cases")->capture_default_str();
  check->add_flag("--precision-report", command->precision, "draw with fp16 (mediump), fp32 (highp) and fp64 and compare");
  check->add_flag("--explain", command->explain, "list what the run left out (pruned inputs, dropped functions)");
  check->add_flag("--static-only", command->static_only, "only the static checks; do not run the shaders");
  check->add_option("--threshold", command->threshold, "fp32-vs-fp64 departure to report, in 8-bit levels")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 255.0));
  check->add_option("--threads", command->threads, "bands drawn in parallel")->capture_default_str()->check(CLI::Range(1, 64));
  registry.add(check, [command] { return command->run(); });
}

}  // namespace glint
