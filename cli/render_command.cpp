// glint render: draws a scene with the interpreter and writes a PNG.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "tools/check/draw_findings.h"
#include "tools/scene/output_file.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/scene_input.h"
#include "tools/scene/terminal.h"
#include "tools/show/show.h"

namespace glint {

namespace {

constexpr const char* kDrawAnywayFlag = "--draw-anyway";

std::string milliseconds(std::chrono::steady_clock::duration duration) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f ms", std::chrono::duration<double, std::milli>(duration).count());
  return text;
}

struct RenderCommand {
  SceneOptions scene;
  std::string output = "glint.png";
  std::string driver = "interp";
  bool draw_anyway = false;
  ShowOptions show;
  bool json = false;

  int run() {
    auto started = std::chrono::steady_clock::now();
    loaded_ = load_scene_input(scene);
    LoadedScene& loaded = loaded_;
    check_output_path(output, loaded.inputs);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;
    DrawFindings findings(loaded, scene);
    if (!findings.refusals().empty()) {
      if (!draw_anyway) {
        std::cerr << painted(findings.refusals_text(kDrawAnywayFlag), colour_enabled(Stream::Errors)) << "\n";
        return 1;
      }
      findings.count_refusals();
    }

    auto compiled = std::chrono::steady_clock::now();
    if (show.requested()) return run_show_command();
    if (show.line != 0 || !show.range.empty() || show.grid || show.no_legend || show.stage != "fragment" || json)
      throw UsageError("--at, --stage, --range, --no-legend, --grid and --json go with --show or --map");
    if (driver != "interp") return run_reference(loaded, findings, compiled - started);
    RenderOptions options = loaded.render_options(scene);
    options.float_color = false;  // only the PNG's bytes are read
    RenderResult result = render(loaded.scene, *loaded.camera, loaded.programs, options);
    auto drawn = std::chrono::steady_clock::now();
    if (result.error.failed()) {
      std::cerr << painted(format_execution_error(result.error, loaded), colour_enabled(Stream::Errors)) << "\n";
      return 1;
    }
    write_png_replacing(output, result.frame.width, result.frame.height, result.frame.rgba8());
    if (!scene.quiet) {
      findings.find_non_finite_colours(result, options);
      findings.add_draw_warnings(result.warnings);
      std::cerr << painted(findings.summary(), colour_enabled(Stream::Errors));
      std::cerr << "wrote " << output << " (" << result.frame.width << "x" << result.frame.height << ", "
                << result.statistics.fragments_shaded << " fragments; compile " << milliseconds(compiled - started)
                << ", draw " << milliseconds(drawn - compiled) << ")\n";
    }
    return 0;
  }

  // --show and --map: the value of an expression, or a map of the run, over the frame.
  int run_show_command() {
    if (driver != "interp") throw UsageError("--show and --map draw with the interpreter; leave out --driver");
    ShowResult result;
    try {
      result = run_show(loaded_, scene, show);
    } catch (const ShowExpressionError& error) {
      print_error("glint render", error.what());
      return 1;
    }
    write_png_replacing(output, result.image.width, result.image.height, result.image.pixels);
    if (json) std::cout << show_json(result).dump(2) << "\n";
    if (!scene.quiet)
      std::cerr << show_summary(result) << "wrote " << output << " (" << result.image.width << "x"
                << result.image.height << ")\n";
    return 0;
  }

  // The same scene, shaders and uniforms through a Mesa driver.
  int run_reference(const LoadedScene& loaded, DrawFindings& findings,
                    std::chrono::steady_clock::duration compile_time) {
    std::vector<std::string> warnings;
    ReferenceFrame frame;
    try {
      frame = draw_with_driver(loaded, driver, scene.width, scene.height, warnings);
    } catch (const ReferenceError& error) {
      print_error("glint render", driver + ": " + error.what());
      return 1;
    }
    write_png_replacing(output, frame.frame.width, frame.frame.height, frame.frame.rgba8());
    if (!scene.quiet) {
      findings.add_draw_warnings(warnings);
      std::cerr << painted(findings.summary(), colour_enabled(Stream::Errors));
      std::cerr << "wrote " << output << " (" << frame.frame.width << "x" << frame.frame.height << ", "
                << frame.renderer << "; compile " << milliseconds(compile_time) << ", draw " << frame.draw_ms
                << " ms)\n";
    }
    return 0;
  }

  LoadedScene loaded_;
};

constexpr const char* kShowEncoding =
    "the value of a GLSL expression for every covered fragment, as an image: a scalar through the colormap over "
    "the range (by default the frame's min and max, printed), a vec2/vec3/vec4 as R, G, B (and A) with the range "
    "mapped to [0, 1] and clamped (--range -1,1 shows a normal as a normal map), a bool white for true and black "
    "for false; NaN magenta, +Inf red, -Inf blue, a fragment that never reaches the statement grey, one whose value "
    "reads a variable its path never assigned light grey, a discarded fragment orange. Given several times: panels side by side, each under its expression";

void add_show_options(CLI::App& render, ShowOptions& show) {
  render.add_option("--show", show.expressions, std::string("EXPR: ") + kShowEncoding)->group("Show");
  render.add_option("--map", show.maps,
                    "a map of the run, with its legend: ub (where a fragment first met undefined behaviour or "
                    "produced a NaN or Inf, coloured by the cause and its line), cost (instructions per fragment), branch:LINE (which way the if on LINE "
                    "went: green true, blue false, yellow both), hits:LINE (fragments that ran LINE, by how "
                    "often) or overdraw (fragments per pixel)")
      ->group("Show");
  render.add_option("--at", show.line,
                    "with --show: take the value at the end of the statement on this line (the student's line); "
                    "default: the end of main")
      ->group("Show")
      ->check(CLI::Range(1u, 100000000u));
  render.add_option("--stage", show.stage,
                    "with --show: the stage EXPR is evaluated in; vertex: per vertex (--at is then a line of the "
                    "vertex shader), interpolated to the fragments as a varying is")
      ->group("Show")
      ->check(CLI::IsMember({"fragment", "vertex"}))
      ->capture_default_str();
  render.add_option("--range", show.range, "with --show: LO,HI mapped to the ends of the colormap, or to 0 and 1")
      ->group("Show");
  render.add_option("--colormap", show.colormap, "with --show of a scalar: viridis, gray or diverging")
      ->group("Show")
      ->capture_default_str();
  render.add_flag("--no-legend", show.no_legend, "with --show: the image alone, without the legend beside it")
      ->group("Show");
  render.add_flag("--grid", show.grid, "with --show: panels in a square grid, each under its title")
      ->group("Show");
}

}  // namespace

void register_render_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<RenderCommand>();
  CLI::App* render_app = app.add_subcommand("render", "draw a scene with the interpreter and write a PNG");
  add_scene_options(*render_app, command->scene);
  render_app->add_option("-o,--output", command->output, "PNG file to write")->capture_default_str();
  render_app->add_option("--driver", command->driver, "who draws: the interpreter, or Mesa's llvmpipe or softpipe (OSMesa), or llvmpipe through EGL (egl)")
      ->capture_default_str()
      ->check(CLI::IsMember({"interp", "llvmpipe", "softpipe", "egl"}));
  render_app->add_flag(kDrawAnywayFlag, command->draw_anyway,
                       "draw shaders a browser refuses (WebGL 1's loop and indexing rules), as glint runs them");
  add_show_options(*render_app, command->show);
  render_app->add_flag("--json", command->json, "with --show or --map: print each panel's statistics as JSON");
  registry.add(render_app, [command] { return command->run(); });
}

}  // namespace glint
