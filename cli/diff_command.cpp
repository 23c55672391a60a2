// glint diff: draws one scene with the interpreter and with a Mesa driver,
// and compares vertex outputs, coverage and shading.
//
// --json prints one object with these fields (differences in 8-bit levels,
// fractions in 0..1, coordinates in image pixels with the origin top-left):
//   scene, width, height, driver, renderer, tolerance, pass
//   thresholds {min_interior_within, max_coverage_mismatch}
//   coverage {glint, reference, either, both, only_glint, only_reference,
//             mismatch_fraction, mismatch_box: null | {min_x, min_y, max_x, max_y}}
//   shading, interior: {pixels, max_difference, mean_difference, rmse,
//             psnr (null when the images agree exactly), above_1, above_2,
//             within_tolerance, within_fraction,
//             worst: null | {x, y, glint: [r,g,b,a], reference: [r,g,b,a]}}
//   vertices: [{mesh, name, captured, vertices, only_glint: [..], only_reference: [..],
//             outputs: [{name, components, max_absolute, absolute_vertex,
//                        absolute_component, glint, reference, max_ulp,
//                        ulp_vertex, ulp_component}]}]
//     (max_absolute is the string "inf" when one side is NaN and the other
//     not; vertex indices are the geometry's, components within the output)
//   timing {frames, glint: {parse_compile_ms, parse_ms, lowering_ms, frame_ms}, reference: {setup_ms, frame_ms}}
//     (parse_compile_ms is the whole load: scene, text, glslang and lowering)
//     glint's frame_ms is render() (uniforms, every stage) per frame; the
//     reference's setup_ms is GL compile, link, upload, capture, the JIT
//     warm-up draw and the read-back of the first frame, and its frame_ms
//     the draw calls and glFinish alone. Both frame times are medians.
//   heatmap (path or null), warnings [..]
//   first_divergence (only with --first-divergence): see cli/first_divergence.h
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "tools/diff/diff_modes.h"
#include "tools/diff/first_divergence.h"
#include "tools/scene/output_file.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/scene_input.h"
#include "runtime/compare.h"

namespace glint {

namespace {

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::duration duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

struct MeshVertexComparison {
  size_t mesh = 0;
  std::string name;
  bool captured = false;  // the driver gave its transform-feedback outputs
  VertexComparison comparison;
};

struct Timing {
  int frames = 0;
  double glint_parse_compile_ms = 0, glint_frame_ms = 0;
  double glint_parse_ms = 0, glint_lowering_ms = 0;  // parts of parse_compile: glslang, and the lowering to IR
  double reference_setup_ms = 0, reference_frame_ms = 0;
};

struct DiffReport {
  std::string scene, driver, renderer, heatmap;
  FrameComparison frame;
  DiffThresholds thresholds;
  bool pass = false;
  std::vector<MeshVertexComparison> vertices;
  Timing timing;
  std::vector<std::string> warnings;
};

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f%%", fraction * 100.0);
  return text;
}

std::string number(double value, const char* format = "%.3g") {
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string color_text(const PixelColor& color) {
  std::ostringstream text;
  text << "(" << int{color.rgba[0]} << "," << int{color.rgba[1]} << "," << int{color.rgba[2]} << ","
       << int{color.rgba[3]} << ")";
  return text.str();
}

nlohmann::json color_json(const PixelColor& color) {
  return nlohmann::json::array({color.rgba[0], color.rgba[1], color.rgba[2], color.rgba[3]});
}

nlohmann::json statistics_json(const ShadingStatistics& statistics) {
  nlohmann::json json = {{"pixels", statistics.pixels},
                         {"max_difference", statistics.max_difference},
                         {"mean_difference", statistics.mean_difference},
                         {"rmse", statistics.rmse},
                         {"psnr", std::isfinite(statistics.psnr) ? nlohmann::json(statistics.psnr) : nlohmann::json()},
                         {"above_1", statistics.above_1},
                         {"above_2", statistics.above_2},
                         {"within_tolerance", statistics.within_tolerance},
                         {"within_fraction", statistics.within_fraction},
                         {"worst", nullptr}};
  if (statistics.worst_x >= 0)
    json["worst"] = {{"x", statistics.worst_x},
                     {"y", statistics.worst_y},
                     {"glint", color_json(statistics.worst_glint)},
                     {"reference", color_json(statistics.worst_reference)}};
  return json;
}

nlohmann::json report_json(const DiffReport& report) {
  const CoverageComparison& coverage = report.frame.coverage;
  nlohmann::json box = nullptr;
  if (!coverage.mismatch_box.empty())
    box = {{"min_x", coverage.mismatch_box.min_x},
           {"min_y", coverage.mismatch_box.min_y},
           {"max_x", coverage.mismatch_box.max_x},
           {"max_y", coverage.mismatch_box.max_y}};
  nlohmann::json vertices = nlohmann::json::array();
  for (const MeshVertexComparison& mesh : report.vertices) {
    nlohmann::json outputs = nlohmann::json::array();
    for (const VertexOutputDifference& output : mesh.comparison.outputs)
      outputs.push_back({{"name", output.name},
                         {"components", output.components},
                         {"max_absolute", std::isfinite(output.max_absolute) ? nlohmann::json(output.max_absolute)
                                                                              : nlohmann::json("inf")},
                         {"absolute_vertex", output.absolute_vertex},
                         {"absolute_component", output.absolute_component},
                         {"glint", std::isfinite(output.glint_value) ? nlohmann::json(output.glint_value)
                                                                     : nlohmann::json(number(output.glint_value))},
                         {"reference", std::isfinite(output.reference_value)
                                           ? nlohmann::json(output.reference_value)
                                           : nlohmann::json(number(output.reference_value))},
                         {"max_ulp", output.max_ulp},
                         {"ulp_vertex", output.ulp_vertex},
                         {"ulp_component", output.ulp_component}});
    vertices.push_back({{"mesh", mesh.mesh},
                        {"name", mesh.name},
                        {"captured", mesh.captured},
                        {"vertices", mesh.comparison.vertices},
                        {"only_glint", mesh.comparison.only_glint},
                        {"only_reference", mesh.comparison.only_reference},
                        {"outputs", outputs}});
  }
  return {{"scene", report.scene},
          {"width", report.frame.width},
          {"height", report.frame.height},
          {"driver", report.driver},
          {"renderer", report.renderer},
          {"tolerance", report.frame.shading.tolerance},
          {"pass", report.pass},
          {"thresholds",
           {{"min_interior_within", report.thresholds.min_interior_within},
            {"max_coverage_mismatch", report.thresholds.max_coverage_mismatch}}},
          {"coverage",
           {{"glint", coverage.covered_glint},
            {"reference", coverage.covered_reference},
            {"either", coverage.covered_either},
            {"both", coverage.covered_both},
            {"only_glint", coverage.only_glint},
            {"only_reference", coverage.only_reference},
            {"mismatch_fraction", coverage.mismatch_fraction},
            {"mismatch_box", box}}},
          {"shading", statistics_json(report.frame.shading.both)},
          {"interior", statistics_json(report.frame.shading.interior)},
          {"vertices", vertices},
          {"timing",
           {{"frames", report.timing.frames},
            {"glint",
             {{"parse_compile_ms", report.timing.glint_parse_compile_ms},
              {"parse_ms", report.timing.glint_parse_ms},
              {"lowering_ms", report.timing.glint_lowering_ms},
              {"frame_ms", report.timing.glint_frame_ms}}},
            {"reference",
             {{"setup_ms", report.timing.reference_setup_ms}, {"frame_ms", report.timing.reference_frame_ms}}}}},
          {"heatmap", report.heatmap.empty() ? nlohmann::json() : nlohmann::json(report.heatmap)},
          {"warnings", report.warnings}};
}

void print_statistics(std::ostream& out, const char* label, const ShadingStatistics& statistics, int tolerance) {
  out << label << " " << statistics.pixels << " pixels: " << percent(statistics.within_fraction) << " within "
      << tolerance << "/255, max " << statistics.max_difference << "/255, mean "
      << number(statistics.mean_difference) << ", RMSE " << number(statistics.rmse) << ", PSNR "
      << (std::isfinite(statistics.psnr) ? number(statistics.psnr, "%.1f") + " dB" : std::string("inf")) << "; "
      << statistics.above_1 << " above 1/255, " << statistics.above_2 << " above 2/255\n";
  if (statistics.worst_x >= 0 && statistics.max_difference > 0)
    out << "    worst pixel (" << statistics.worst_x << ", " << statistics.worst_y << "): glint "
        << color_text(statistics.worst_glint) << ", driver " << color_text(statistics.worst_reference) << "\n";
}

void print_report(std::ostream& out, const DiffReport& report) {
  const FrameComparison& frame = report.frame;
  out << "glint diff " << report.scene << " (" << frame.width << "x" << frame.height << "): interpreter vs "
      << report.renderer << "\n";
  for (const MeshVertexComparison& mesh : report.vertices) {
    out << "vertex outputs of mesh " << mesh.mesh << (mesh.name.empty() ? "" : " '" + mesh.name + "'");
    if (!mesh.captured) {
      out << ": not captured by the driver\n";
      continue;
    }
    out << " (" << mesh.comparison.vertices << " vertices):\n";
    for (const VertexOutputDifference& output : mesh.comparison.outputs)
      out << "  " << output.name << ": max " << number(output.max_absolute) << " at vertex " << output.absolute_vertex
          << "." << output.absolute_component << " (glint " << number(output.glint_value, "%.9g") << ", driver "
          << number(output.reference_value, "%.9g") << "), max " << output.max_ulp << " ulp at vertex "
          << output.ulp_vertex << "." << output.ulp_component << "\n";
    for (const std::string& name : mesh.comparison.only_glint) out << "  " << name << ": only glint has it\n";
    for (const std::string& name : mesh.comparison.only_reference) out << "  " << name << ": only the driver has it\n";
  }
  const CoverageComparison& coverage = frame.coverage;
  out << "coverage: glint " << coverage.covered_glint << ", driver " << coverage.covered_reference << " pixels; "
      << coverage.only_glint << " only glint, " << coverage.only_reference << " only driver = "
      << percent(coverage.mismatch_fraction) << " of covered pixels";
  if (!coverage.mismatch_box.empty())
    out << ", within (" << coverage.mismatch_box.min_x << ", " << coverage.mismatch_box.min_y << ")-("
        << coverage.mismatch_box.max_x << ", " << coverage.mismatch_box.max_y << ")";
  out << "\n";
  print_statistics(out, "shading on", frame.shading.both, frame.shading.tolerance);
  print_statistics(out, "  interior", frame.shading.interior, frame.shading.tolerance);
  const Timing& timing = report.timing;
  out << "timing (median of " << timing.frames << " frames): glint load+compile "
      << number(timing.glint_parse_compile_ms, "%.1f") << " ms (parse " << number(timing.glint_parse_ms, "%.1f")
      << " ms, lowering " << number(timing.glint_lowering_ms, "%.1f") << " ms), frame "
      << number(timing.glint_frame_ms, "%.1f")
      << " ms; " << report.driver << " setup " << number(timing.reference_setup_ms, "%.1f") << " ms, frame "
      << number(timing.reference_frame_ms, "%.1f") << " ms\n";
  if (!report.heatmap.empty()) out << "heat map: " << report.heatmap << "\n";
  out << (report.pass ? "PASS" : "FAIL") << ": interior within " << frame.shading.tolerance << "/255 "
      << percent(frame.shading.interior.within_fraction) << " (needs >= "
      << percent(report.thresholds.min_interior_within) << "), coverage mismatch "
      << percent(coverage.mismatch_fraction) << " (needs <= " << percent(report.thresholds.max_coverage_mismatch)
      << ")\n";
}

struct DiffCommand {
  SceneOptions scene;
  std::string driver = "llvmpipe";
  std::string heatmap;
  bool json = false;
  int frames = 5;
  int tolerance = 2;
  double min_interior_within_percent = 99.95;
  double max_coverage_mismatch_percent = 0.05;
  FirstDivergenceOptions first_divergence;
  DiffModesOptions modes;

  int run() {
    if (modes.enabled || !modes.driver_frame_file.empty()) return run_diff_modes(scene, driver, frames, json, modes);
    if (!modes.plot.empty()) throw UsageError("--plot needs --modes");
    const Clock::time_point started = Clock::now();
    LoadedScene loaded = load_scene_input(scene);
    if (!heatmap.empty()) check_output_path(heatmap, loaded.inputs);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;

    DiffReport report;
    report.scene = scene.input.empty() ? "lecture scene" : scene.input;
    report.driver = driver;
    report.thresholds.min_interior_within = min_interior_within_percent / 100.0;
    report.thresholds.max_coverage_mismatch = max_coverage_mismatch_percent / 100.0;
    report.timing.frames = frames;
    report.timing.glint_parse_compile_ms = milliseconds(Clock::now() - started);
    for (const std::unique_ptr<CompiledMaterial>& material : loaded.materials) {
      report.timing.glint_parse_ms += material->programs.parse_ms;
      report.timing.glint_lowering_ms += material->programs.lowering_ms;
    }

    // glint's frames.
    RenderResult glint;
    std::vector<double> glint_times;
    for (int frame = 0; frame < frames; ++frame) {
      const Clock::time_point before = Clock::now();
      RenderResult result = render(loaded.scene, *loaded.camera, loaded.programs, loaded.render_options(scene));
      glint_times.push_back(milliseconds(Clock::now() - before));
      if (result.error.failed()) {
        std::cerr << format_execution_error(result.error, loaded) << "\n";
        return 1;
      }
      if (frame == 0) glint = std::move(result);
    }
    report.timing.glint_frame_ms = median(glint_times);
    report.warnings = glint.warnings;

    // The driver's frames: the first also captures vertex outputs.
    std::unique_ptr<ReferenceDriver> reference = make_reference_driver(driver);
    ReferenceInput input = make_reference_input(loaded, scene.width, scene.height, false, report.warnings);
    input.scene.warm_up = true;
    ReferenceFrame drawn;
    std::vector<double> reference_times;
    try {
      for (int frame = 0; frame < frames; ++frame) {
        input.scene.capture_vertex_outputs = frame == 0;
        const Clock::time_point before = Clock::now();
        ReferenceFrame result = reference->draw(input.scene);
        const double wall = milliseconds(Clock::now() - before);
        reference_times.push_back(result.draw_ms);
        if (frame == 0) {
          report.timing.reference_setup_ms = wall - result.draw_ms;
          drawn = std::move(result);
        }
      }
    } catch (const ReferenceError& error) {
      std::cerr << "glint diff: " << driver << ": " << error.what() << "\n";
      return 1;
    }
    report.timing.reference_frame_ms = median(reference_times);
    report.renderer = drawn.renderer;
    for (const std::string& warning : drawn.warnings) report.warnings.push_back(warning);

    for (size_t i = 0; i < input.mesh_indices.size(); ++i) {
      MeshVertexComparison mesh;
      mesh.mesh = input.mesh_indices[i];
      mesh.name = loaded.scene.meshes[mesh.mesh].name;
      const VertexOutputTable& theirs = drawn.vertex_outputs[i];
      mesh.captured = !theirs.values.empty();
      if (mesh.captured) {
        std::vector<std::string> ignored;  // the render above already warned about these
        GlintVertexOutputs ours =
            glint_vertex_outputs(loaded, mesh.mesh, loaded.render_options(scene).execution, ignored);
        if (ours.error.failed()) {
          std::cerr << format_execution_error(ours.error, loaded) << "\n";
          return 1;
        }
        mesh.comparison = compare_vertex_outputs(ours.table, theirs, ours.shaded);
      }
      report.vertices.push_back(std::move(mesh));
    }

    report.frame = compare_frames(glint.frame, drawn.frame, tolerance);
    report.pass = within_thresholds(report.frame, report.thresholds);
    if (!heatmap.empty()) {
      write_png_replacing(heatmap, scene.width, scene.height, heat_map(glint.frame, drawn.frame));
      report.heatmap = heatmap;
    }

    std::optional<FirstDivergenceResult> divergence;
    if (first_divergence.enabled)
      divergence = find_first_divergence(loaded, scene, driver, report.frame, first_divergence);
    if (json) {
      nlohmann::json output = report_json(report);
      if (divergence) output["first_divergence"] = first_divergence_json(*divergence);
      std::cout << output.dump(2) << "\n";
    } else {
      for (const std::string& warning : report.warnings) std::cerr << "warning: " << warning << "\n";
      print_report(std::cout, report);
      if (divergence) print_first_divergence(std::cout, *divergence);
    }
    return report.pass ? 0 : 1;
  }
};

}  // namespace

void register_diff_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<DiffCommand>();
  CLI::App* diff_app = app.add_subcommand(
      "diff", "draw a scene with the interpreter and with Mesa, and compare vertex outputs, coverage and colours");
  add_scene_options(*diff_app, command->scene);
  add_diff_modes_options(*diff_app, command->modes);
  diff_app->add_option("--driver", command->driver, "the Mesa driver to compare against")
      ->capture_default_str()
      ->check(CLI::IsMember({"llvmpipe", "softpipe", "egl"}));
  diff_app->add_option("--heatmap", command->heatmap,
                       "write a PNG of the differences (x32, blue to red; magenta: coverage differs)");
  diff_app->add_flag("--json", command->json, "print the comparison as JSON");
  diff_app->add_option("--frames", command->frames, "frames each side draws; times are their median")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  diff_app->add_option("--tolerance", command->tolerance, "8-bit levels a channel may differ and still agree")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  diff_app->add_option("--min-interior-within", command->min_interior_within_percent,
                       "percent of interior pixels that must agree within the tolerance")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  diff_app->add_option("--max-coverage-mismatch", command->max_coverage_mismatch_percent,
                       "percent of covered pixels that may be covered by one side only")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  add_first_divergence_options(*diff_app, command->first_divergence);
  registry.add(diff_app, [command] { return command->run(); });
}

}  // namespace glint
