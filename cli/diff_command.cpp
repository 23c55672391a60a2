// glint diff: the interpreter against a Mesa driver (tools/diff/frame_diff.h
// describes the comparison and its JSON), or --modes across float models.
#include <chrono>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "tools/check/draw_findings.h"
#include "tools/diff/diff_modes.h"
#include "tools/diff/frame_diff.h"
#include "tools/scene/output_file.h"
#include "tools/scene/terminal.h"

namespace glint {

namespace {

struct DiffCommand {
  SceneOptions scene;
  FrameDiffOptions diff;
  DiffModesOptions modes;
  bool json = false;

  int run() {
    if (modes.enabled || !modes.driver_frame_file.empty()) return run_diff_modes(scene, diff.driver, diff.frames, json, modes);
    if (!modes.plot.empty()) throw UsageError("--plot needs --modes");
    const auto started = std::chrono::steady_clock::now();
    LoadedScene loaded = load_scene_input(scene);
    if (!diff.heatmap.empty()) check_output_path(diff.heatmap, loaded.inputs);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;
    const double load_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    const FrameDiff result = run_frame_diff(loaded, scene, diff, load_ms);
    if (json) {
      std::cout << format_frame_diff_json(result, scene).dump(2) << "\n";
    } else {
      if (!scene.quiet) {
        // What either side says of the draw bears on the comparison, so it is said in full.
        for (const std::string& warning : result.report.warnings) print_warning(warning);
        DrawFindings findings(loaded, scene);
        findings.count_refusals();
        std::cerr << painted(findings.summary(), colour_enabled(Stream::Errors));
      }
      std::cout << format_frame_diff_text(result, scene);
    }
    return result.report.pass ? 0 : 1;
  }
};

}  // namespace

void register_diff_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<DiffCommand>();
  CLI::App* diff_app = app.add_subcommand(
      "diff", "draw a scene with the interpreter and with Mesa, and compare vertex outputs, coverage and colours");
  add_scene_options(*diff_app, command->scene);
  add_diff_modes_options(*diff_app, command->modes);
  diff_app->add_option("--driver", command->diff.driver, "the Mesa driver to compare against")
      ->capture_default_str()
      ->check(CLI::IsMember({"llvmpipe", "softpipe", "egl"}));
  diff_app->add_option("--heatmap", command->diff.heatmap,
                       "write a PNG of the differences (x32, blue to red; magenta: coverage differs)");
  diff_app->add_flag("--json", command->json, "print the comparison as JSON");
  diff_app->add_option("--frames", command->diff.frames, "frames each side draws; times are their median")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  diff_app->add_option("--tolerance", command->diff.tolerance, "8-bit levels a channel may differ and still agree")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  diff_app->add_option("--min-interior-within", command->diff.min_interior_within_percent,
                       "percent of interior pixels that must agree within the tolerance")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  diff_app->add_option("--max-coverage-mismatch", command->diff.max_coverage_mismatch_percent,
                       "percent of covered pixels that may be covered by one side only")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  add_first_divergence_options(*diff_app, command->diff.first_divergence);
  registry.add(diff_app, [command] { return command->run(); });
}

}  // namespace glint
