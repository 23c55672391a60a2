// glint debug: records one shader invocation (the fragment a pixel shows,
// or a vertex) and lets the user walk through it with gdb's commands,
// forwards and in reverse. See cli/line_input.h for how it reads
// commands from a terminal and from a pipe.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/line_input.h"
#include "tools/debug/commands.h"
#include "tools/check/draw_findings.h"
#include "tools/debug/session.h"
#include "tools/scene/scene_input.h"
#include "tools/scene/terminal.h"

namespace glint {

namespace {

struct DebugCommand {
  SceneOptions scene;
  std::string pixel;
  int layer = -1;
  int vertex_index = -1;
  std::string mesh;

  int run() {
    take_vertex_number(scene, vertex_index);
    if (pixel.empty() == (vertex_index < 0)) throw UsageError("choose what to debug: --pixel X,Y or --vertex N");
    if (layer >= 0 && pixel.empty()) throw UsageError("--layer goes with --pixel");
    LoadedScene loaded = load_scene_input(scene);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;
    Session::Target target;
    target.fragment = !pixel.empty();
    if (target.fragment) {
      target.pixel = parse_image_pixel(pixel, scene, "--pixel");
      target.layer = layer;
    } else {
      target.vertex = static_cast<uint32_t>(vertex_index);
      target.mesh = choose_mesh(loaded, mesh);
    }

    Session session(loaded, scene, target, std::cout);
    if (!scene.quiet) {
      // What the draw says explains values the session shows (a uniform that reads 0), as in trace.
      for (const std::string& warning : session.draw_warnings()) print_warning(warning);
      DrawFindings findings(loaded, scene);
      findings.count_refusals();
      std::cerr << painted(findings.summary(), colour_enabled(Stream::Errors));
    }
    CommandInterpreter interpreter(session, std::cout);
    LineInput input;
    if (input.interactive()) std::cout << "Type \"help\" for the commands, \"run\" to start.\n";
    while (std::optional<std::string> line = input.read("(glint) ")) {
      if (!interpreter.execute(*line)) return 0;
    }
    // gdb answers Ctrl-D on a terminal by echoing "quit".
    if (input.interactive()) std::cout << "quit\n";
    return 0;
  }
};

}  // namespace

void register_debug_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<DebugCommand>();
  CLI::App* debug_app = app.add_subcommand(
      "debug",
      "step through one shader invocation interactively, with gdb's commands (break, watch, step, next,\n"
      "  until, finish, reverse-step, print EXPR, set var, display, quad, …; 'help' lists them). The invocation\n"
      "  is recorded once, so reverse execution is exact; one the step budget stopped opens where it stopped.\n"
      "  Commands may be piped on standard input.");
  add_scene_options(*debug_app, command->scene);
  add_stress_case_option(*debug_app, command->scene);
  debug_app->add_option("--pixel", command->pixel,
                        "X,Y in image coordinates, origin at the TOP LEFT as in the PNG: debug the fragment shown "
                        "there");
  debug_app->add_option("--layer", command->layer, "with --pixel: the K-th fragment of the pixel in draw order")
      ->check(CLI::Range(0, 1 << 20));
  debug_app->add_option("--vertex-index", command->vertex_index, "debug the vertex shader for this vertex")
      ->check(CLI::Range(0, 1 << 30));
  debug_app->add_option("--mesh", command->mesh, "with a vertex: the mesh, by name or index (default: the first)");
  registry.add(debug_app, [command] { return command->run(); });
}

}  // namespace glint
