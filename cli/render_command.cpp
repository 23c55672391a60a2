// glint render: draws a scene with the interpreter and writes a PNG.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "tools/scene/output_file.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/scene_input.h"
#include "tools/scene/terminal.h"

namespace glint {

namespace {

struct RenderCommand {
  SceneOptions scene;
  std::string output = "glint.png";
  bool quiet = false;
  std::string driver = "interp";

  int run() {
    auto started = std::chrono::steady_clock::now();
    LoadedScene loaded = load_scene_input(scene);
    check_output_path(output, loaded.inputs);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;

    auto compiled = std::chrono::steady_clock::now();
    if (driver != "interp") return run_reference(loaded, compiled - started);
    RenderResult result = render(loaded.scene, *loaded.camera, loaded.programs, loaded.render_options(scene));
    auto drawn = std::chrono::steady_clock::now();
    for (const std::string& warning : result.warnings) print_warning(warning);
    if (result.error.failed()) {
      std::cerr << painted(format_execution_error(result.error, loaded), colour_enabled(Stream::Errors)) << "\n";
      return 1;
    }
    write_png_replacing(output, result.frame.width, result.frame.height, result.frame.rgba8());
    if (!quiet) {
      using ms = std::chrono::duration<double, std::milli>;
      std::cerr << "wrote " << output << " (" << result.frame.width << "x" << result.frame.height << ", "
                << result.statistics.fragments_shaded << " fragments; compile "
                << ms(compiled - started).count() << " ms, draw " << ms(drawn - compiled).count() << " ms)\n";
    }
    return 0;
  }

  // The same scene, shaders and uniforms through an OSMesa driver.
  int run_reference(const LoadedScene& loaded, std::chrono::steady_clock::duration compile_time) {
    std::vector<std::string> warnings;
    ReferenceFrame frame;
    try {
      frame = draw_with_driver(loaded, driver, scene.width, scene.height, warnings);
    } catch (const ReferenceError& error) {
      print_error("glint render", driver + ": " + error.what());
      return 1;
    }
    for (const std::string& warning : warnings) print_warning(warning);
    write_png_replacing(output, frame.frame.width, frame.frame.height, frame.frame.rgba8());
    if (!quiet) {
      using ms = std::chrono::duration<double, std::milli>;
      std::cerr << "wrote " << output << " (" << frame.frame.width << "x" << frame.frame.height << ", " << frame.renderer
                << "; compile " << ms(compile_time).count() << " ms, draw " << frame.draw_ms << " ms)\n";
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
  render_app->add_flag("-q,--quiet", command->quiet, "print nothing but warnings and errors");
  registry.add(render_app, [command] { return command->run(); });
}

}  // namespace glint
