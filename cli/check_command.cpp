// glint check: static checks (WebGL rules, interface, flow), then the
// scene drawn with the dynamic checker on every invocation; --stress adds
// generated hostile inputs with an fp64 shadow, --precision-report compares
// fp16/fp32/fp64 renders, --explain lists what the run pruned.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "tools/check/check.h"
#include "tools/scene/terminal.h"

namespace glint {

namespace {

struct CheckCommand {
  SceneOptions scene;
  CheckOptions check;
  bool json = false;
  bool strict = false;

  int run() {
    // A plot of the precision report asks for the report.
    if (!check.precision_plot.empty()) check.precision = true;
    const LoadedScene loaded = load_scene_input(scene);
    const CheckResult result = run_check(loaded, scene, check);
    if (json) {
      std::cout << format_json(result.findings, result.extras).dump(2) << "\n";
    } else {
      TextOptions text;
      text.colour = colour_enabled(Stream::Output);
      text.quiet = scene.quiet;
      text.strict = strict;
      std::cout << format_text(result.findings, result.extras, text);
    }
    return exit_code_for(result.findings, strict);
  }
};

}  // namespace

void register_check_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<CheckCommand>();
  CLI::App* check = app.add_subcommand("check", "validate shaders: WebGL rules, undefined behaviour, numerical stability");
  add_scene_options(*check, command->scene);
  check->add_flag("--json", command->json, "print the findings as JSON");
  check->add_flag("--strict", command->strict, "exit 1 on warnings too");
  check->add_flag("--stress", command->check.stress,
                  "also run generated hostile inputs (light on the surface, grazing view, extreme shininess and "
                  "matrices, denormals) with an fp64 shadow");
  check->add_option("--stress-size", command->check.stress_size, "image size of the stress cases")->capture_default_str();
  check->add_flag("--precision-report", command->check.precision, "draw with fp16 (mediump), fp32 (highp) and fp64 and compare");
  check->add_flag("--explain", command->check.explain, "list what the run left out (pruned inputs, dropped functions)");
  check->add_flag("--static-only", command->check.static_only, "only the static checks; do not run the shaders");
  check->add_option("--precision-plot", command->check.precision_plot,
                    "draw the precision report's fp16 and fp32 error against run time, a point for the "
                    "scene and for each stress case, to this PNG");
  check->add_option("--ulps", command->check.ulps,
                    "with --precision-report: the fp32-vs-fp64 departure, in ulps, at which a line is named the "
                    "first where fp32 leaves fp64")
      ->capture_default_str()
      ->check(CLI::Range(0u, 1u << 24));
  check->add_option("--threshold", command->check.threshold, "fp32-vs-fp64 departure to report, in 8-bit levels")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 255.0));
  check->add_option("--threads", command->check.threads, "bands drawn in parallel")->capture_default_str()->check(CLI::Range(1, 64));
  registry.add(check, [command] { return command->run(); });
}

}  // namespace glint
