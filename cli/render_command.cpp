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

  int run() {
    auto started = std::chrono::steady_clock::now();
    LoadedScene loaded = load_scene_input(scene);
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
    if (driver != "interp") return run_reference(loaded, findings, compiled - started);
    const RenderOptions options = loaded.render_options(scene);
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
};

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
  registry.add(render_app, [command] { return command->run(); });
}

}  // namespace glint
