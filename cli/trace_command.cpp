// glint trace: one shader invocation (the fragment a pixel shows, or one
// vertex) printed statement by statement.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "tools/check/draw_findings.h"
#include "tools/scene/terminal.h"
#include "tools/trace/trace_format.h"
#include "tools/trace/trace_report.h"

namespace glint {

namespace {

struct TraceCommand {
  SceneOptions scene;
  std::string pixel;
  std::string layer;
  int vertex_index = -1;
  std::string mesh;
  bool json = false;

  int run() {
    take_vertex_number(scene, vertex_index);
    if (pixel.empty() == (vertex_index < 0)) throw UsageError("choose what to trace: --pixel X,Y or --vertex N");
    if (!layer.empty() && pixel.empty()) throw UsageError("--layer goes with --pixel");
    if (!mesh.empty() && vertex_index < 0) throw UsageError("--mesh goes with --vertex N");
    LoadedScene loaded = load_scene_input(scene);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;
    const TraceResult result =
        pixel.empty()
            ? trace_vertex(loaded, scene, choose_mesh(loaded, mesh), static_cast<uint32_t>(vertex_index))
            : trace_pixel(loaded, scene, parse_image_pixel(pixel, scene, "--pixel"), layer);
    if (!scene.quiet) {
      // What the draw says explains values in the trace (a uniform that reads 0), so it is said in full.
      for (const std::string& warning : result.warnings) print_warning(warning);
      DrawFindings findings(loaded, scene);
      findings.count_refusals();
      std::cerr << painted(findings.summary(), colour_enabled(Stream::Errors));
    }
    std::cout << (json ? format_trace_json(result.pixel.get(), result.reports)
                       : format_trace_text(result.pixel.get(), result.reports));
    return 0;
  }
};

}  // namespace

void register_trace_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<TraceCommand>();
  CLI::App* trace_app = app.add_subcommand(
      "trace",
      "run one shader invocation statement by statement: the fragment a pixel shows, or one vertex.\n"
      "  --vertex N picks vertex N (a whole number that is not a file); --vertex FILE with --fragment FILE\n"
      "  replaces the shaders, as in 'glint render'. --vertex-index N always picks a vertex.");
  add_scene_options(*trace_app, command->scene);
  add_stress_case_option(*trace_app, command->scene);
  trace_app->add_option("--pixel", command->pixel,
                        "X,Y in image coordinates, origin at the TOP LEFT as in the PNG; traces the fragment the "
                        "image shows there");
  trace_app->add_option("--layer", command->layer,
                        "with --pixel: 'all' traces every fragment that touched the pixel in draw order (depth-failed "
                        "and discarded ones too); K traces the K-th (0-based)");
  trace_app->add_option("--vertex-index", command->vertex_index, "trace the vertex shader for this vertex")
      ->check(CLI::Range(0, 1 << 30));
  trace_app->add_option("--mesh", command->mesh, "with a vertex: the mesh, by name or index (default: the first)");
  trace_app->add_flag("--json", command->json,
                      "machine-readable output (schema glint-trace/2, see tools/trace/trace_format.cpp)");
  registry.add(trace_app, [command] { return command->run(); });
}

}  // namespace glint
