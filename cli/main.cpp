// glint: runs GLSL ES 1.00 shaders on the CPU as a GPU driver would.
// Exit codes: 0 ok, 1 the shader or comparison failed, 2 bad usage or unreadable input.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"glint: run GLSL ES 1.00 shaders (three.js r92 ShaderMaterial) on the CPU, exactly as a driver would"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "glint 0.1");
  glint::CommandRegistry registry;
  glint::register_render_command(app, registry);
  glint::register_trace_command(app, registry);
  glint::register_diff_command(app, registry);
  glint::register_conform_command(app, registry);
  glint::register_debug_command(app, registry);
  glint::register_check_command(app, registry);
  glint::register_grade_command(app, registry);
  glint::register_bench_command(app, registry);
  glint::register_view_command(app, registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    std::cerr << "glint: " << error.what() << "\n";
    std::cerr << "Run 'glint --help' for the subcommands, or 'glint SUBCOMMAND --help'.\n";
    return 2;
  }
  return registry.run();
}
