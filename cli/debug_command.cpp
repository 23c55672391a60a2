// glint debug: records one shader invocation (the fragment a pixel shows,
// or a vertex) and lets the user walk through it with gdb's commands,
// forwards and in reverse. See cli/line_input.h for how it reads
// commands from a terminal and from a pipe.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "tools/debug/commands.h"
#include "cli/line_input.h"
#include "tools/debug/session.h"
#include "tools/scene/scene_input.h"

namespace glint {

namespace {

bool is_whole_number(const std::string& text) {
  return !text.empty() && text.size() <= 9 && text.find_first_not_of("0123456789") == std::string::npos;
}

struct DebugCommand {
  SceneOptions scene;
  std::string pixel;
  int layer = -1;
  int vertex_index = -1;
  std::string mesh;

  int run() {
    // `--vertex N` picks a vertex; `--vertex FILE` (with --fragment) replaces the shaders, as for trace.
    if (is_whole_number(scene.vertex_override) && !std::filesystem::exists(scene.vertex_override)) {
      if (vertex_index >= 0) throw UsageError("give the vertex once: --vertex N or --vertex-index N");
      vertex_index = std::stoi(scene.vertex_override);
      scene.vertex_override.clear();
    }
    if (pixel.empty() == (vertex_index < 0)) throw UsageError("choose what to debug: --pixel X,Y or --vertex N");
    if (layer >= 0 && pixel.empty()) throw UsageError("--layer goes with --pixel");
    Session::Target target;
    target.fragment = !pixel.empty();
    if (target.fragment) {
      const size_t comma = pixel.find(',');
      if (comma == std::string::npos || !is_whole_number(pixel.substr(0, comma)) ||
          !is_whole_number(pixel.substr(comma + 1))) {
        throw UsageError("--pixel must be X,Y in image coordinates, e.g. 250,120 (got '" + pixel + "')");
      }
      target.x = std::stoi(pixel.substr(0, comma));
      target.y = std::stoi(pixel.substr(comma + 1));
      target.layer = layer;
    } else {
      target.vertex = static_cast<uint32_t>(vertex_index);
    }
    LoadedScene loaded = load_scene_input(scene);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;
    if (!target.fragment) target.mesh = choose_mesh(loaded);

    Session session(loaded, scene, target, std::cout);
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

  size_t choose_mesh(const LoadedScene& loaded) const {
    const std::vector<Mesh>& meshes = loaded.scene.meshes;
    if (mesh.empty()) {
      for (size_t i = 0; i < meshes.size(); ++i) {
        if (loaded.programs[i].vertex != nullptr && meshes[i].geometry) return i;
      }
      throw UsageError("the scene has no drawable mesh");
    }
    for (size_t i = 0; i < meshes.size(); ++i) {
      if (meshes[i].name == mesh) return i;
    }
    if (is_whole_number(mesh) && std::stoul(mesh) < meshes.size()) return std::stoul(mesh);
    throw UsageError("no mesh '" + mesh + "' in the scene");
  }
};

}  // namespace

void register_debug_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<DebugCommand>();
  CLI::App* debug_app = app.add_subcommand(
      "debug",
      "step through one shader invocation interactively, with gdb's commands (break, step, next, finish,\n"
      "  reverse-step, print EXPR, display, quad, …; 'help' lists them). The invocation is recorded once,\n"
      "  so reverse execution is exact. Commands may be piped on standard input.");
  add_scene_options(*debug_app, command->scene);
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
