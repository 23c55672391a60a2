// glint trace: re-runs a draw, catches one pixel's fragments (or one vertex)
// and prints its shader invocation statement by statement.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include <glm/glm.hpp>

#include "cli/commands.h"
#include "tools/scene/scene_input.h"
#include "tools/trace/trace_format.h"
#include "interp/trace.h"
#include "runtime/pipeline/pixel_history.h"
#include "runtime/threejs/uniforms.h"
#include "runtime/pipeline/vertex_stage.h"

namespace glint {

namespace {

bool is_whole_number(const std::string& text) {
  return !text.empty() && text.size() <= 9 && text.find_first_not_of("0123456789") == std::string::npos;
}

// Shell-safe enough for paths and names: single quotes when anything unusual appears.
std::string quoted(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./#,:=") ==
                           std::string::npos) {
    return text;
  }
  std::string result = "'";
  for (char c : text) result += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return result + "'";
}

std::string mesh_name(const Mesh& mesh) { return mesh.name; }

// The material's sources, for showing the student's lines.
std::vector<const ShaderSource*> sources_of(const LoadedScene& loaded, const Program* program) {
  std::vector<const ShaderSource*> sources;
  for (const auto& material : loaded.materials) {
    if (&material->programs.vertex == program || &material->programs.fragment == program) {
      sources.push_back(&material->sources.vertex);
      sources.push_back(&material->sources.fragment);
    }
  }
  return sources;
}

std::vector<Scalar> lane_registers(const Executor& executor, int lane) {
  std::vector<Scalar> registers(executor.program().register_count());
  for (uint32_t reg = 0; reg < registers.size(); ++reg) registers[reg] = executor.lanes(reg)[lane];
  return registers;
}

NamedValue builtin_value(const Program& program, const char* name, uint32_t first, uint8_t components,
                         const std::vector<Scalar>& registers) {
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = components;
  return variable_value(program, name, type, first, registers);
}

// The vertex stage's inputs and results for one mesh, as the draw computed them.
struct MeshVertices {
  std::vector<UniformAssignment> uniforms;
  VaryingLayout layout;
  ShadedVertices shaded;
};

MeshVertices shade_vertices(const LoadedScene& loaded, size_t mesh_index, const ExecutionOptions& execution) {
  const Mesh& mesh = loaded.scene.meshes[mesh_index];
  const MeshPrograms& programs = loaded.programs[mesh_index];
  MeshVertices result;
  std::vector<std::string> warnings;  // render() reported them already
  const MeshTransforms transforms = mesh_transforms(mesh, *loaded.camera);
  result.uniforms = resolve_uniforms(*programs.vertex, *mesh.material, transforms, warnings);
  result.layout = link_varyings(*programs.vertex, *programs.fragment, warnings);
  ExecutionError error =
      run_vertex_stage(*programs.vertex, *mesh.geometry, result.uniforms, result.layout, execution, result.shaded,
                       warnings);
  if (error.failed()) throw UsageError("the vertex shader stopped: " + error.message);
  return result;
}

// GL ES 2.0 §3.5.1: weights b with sum 1 such that the clip-space point
// sum(b_k P_k) projects onto the pixel centre (perspective-correct), and the
// screen-space weights b_k w_k renormalized. Solved by Cramer's rule in double.
void barycentrics(const glm::vec4 corners[3], double ndc_x, double ndc_y, float screen[3], float perspective[3]) {
  double rows[3][3];
  for (int k = 0; k < 3; ++k) {
    rows[0][k] = corners[k].x - ndc_x * corners[k].w;
    rows[1][k] = corners[k].y - ndc_y * corners[k].w;
    rows[2][k] = 1.0;
  }
  const auto determinant = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double whole = determinant(rows);
  double weights[3] = {0, 0, 0};
  if (std::fabs(whole) > 1e-30) {
    for (int k = 0; k < 3; ++k) {
      double replaced[3][3];
      std::memcpy(replaced, rows, sizeof rows);
      for (int r = 0; r < 3; ++r) replaced[r][k] = r == 2 ? 1.0 : 0.0;
      weights[k] = determinant(replaced) / whole;
    }
  }
  double screen_sum = 0;
  for (int k = 0; k < 3; ++k) screen_sum += weights[k] * corners[k].w;
  for (int k = 0; k < 3; ++k) {
    perspective[k] = static_cast<float>(weights[k]);
    screen[k] = screen_sum != 0 ? static_cast<float>(weights[k] * corners[k].w / screen_sum) : 0.0f;
  }
}

struct TraceCommand {
  SceneOptions scene;
  std::string pixel;
  std::string layer;
  int vertex_index = -1;
  std::string mesh;
  bool json = false;

  std::vector<std::unique_ptr<Trace>> traces;  // kept alive for the reports

  int run() {
    // `--vertex N` picks a vertex; `--vertex FILE` (with --fragment) replaces the shaders.
    if (is_whole_number(scene.vertex_override) && !std::filesystem::exists(scene.vertex_override)) {
      if (vertex_index >= 0) throw UsageError("give the vertex once: --vertex N or --vertex-index N");
      vertex_index = std::stoi(scene.vertex_override);
      scene.vertex_override.clear();
    }
    if (pixel.empty() == (vertex_index < 0)) throw UsageError("choose what to trace: --pixel X,Y or --vertex N");
    if (!layer.empty() && pixel.empty()) throw UsageError("--layer goes with --pixel");
    if (!mesh.empty() && vertex_index < 0) throw UsageError("--mesh goes with --vertex N");
    LoadedScene loaded = load_scene_input(scene);
    print_diagnostics(loaded.diagnostics);
    if (!loaded.ok()) return 1;
    return pixel.empty() ? trace_vertex(loaded) : trace_pixel(loaded);
  }

  // The command line that traces `vertex` of `mesh` with the same scene.
  std::string vertex_command(uint32_t vertex, size_t mesh_index) const {
    // Every scene option is spelled out, defaults too, so the line draws the very same frame.
    std::string command = "glint trace";
    if (!scene.input.empty()) command += " " + quoted(scene.input);
    if (!scene.vertex_override.empty()) command += " --vertex " + quoted(scene.vertex_override);
    if (!scene.fragment_override.empty()) command += " --fragment " + quoted(scene.fragment_override);
    command += " --size " + std::to_string(scene.width) + "x" + std::to_string(scene.height);
    command += " --frame " + std::to_string(scene.frame);
    if (!scene.camera.empty()) command += " --camera " + quoted(scene.camera);
    if (scene.step_budget != SceneOptions{}.step_budget) {
      command += " --step-budget " + std::to_string(scene.step_budget);
    }
    if (scene.float_model != FloatModel::Fp32) command += std::string(" --precision ") + float_model_name(scene.float_model);
    return command + " --vertex-index " + std::to_string(vertex) + " --mesh " + std::to_string(mesh_index);
  }

  int trace_pixel(LoadedScene& loaded) {
    const size_t comma = pixel.find(',');
    if (comma == std::string::npos || !is_whole_number(pixel.substr(0, comma)) ||
        !is_whole_number(pixel.substr(comma + 1))) {
      throw UsageError("--pixel must be X,Y in image coordinates, e.g. 250,120 (got '" + pixel + "')");
    }
    PixelSummary summary;
    summary.x = std::stoi(pixel.substr(0, comma));
    summary.y = std::stoi(pixel.substr(comma + 1));
    summary.width = scene.width;
    summary.height = scene.height;
    require_pixel_inside(scene, summary.x, summary.y, "--pixel " + pixel);
    summary.gl_x = summary.x;
    summary.gl_y = scene.height - 1 - summary.y;

    PixelProbe probe(summary.gl_x, summary.gl_y);
    RenderResult result = loaded.render_probing(scene, probe);
    const RenderOptions options = loaded.render_options(scene);
    for (const std::string& warning : result.warnings) std::cerr << "warning: " << warning << "\n";
    if (result.error.failed()) {
      std::cerr << format_execution_error(result.error, loaded) << "\n";
      return 1;
    }
    const size_t pixel_index = static_cast<size_t>(summary.y) * static_cast<size_t>(scene.width) + summary.x;
    for (int c = 0; c < 4; ++c) summary.framebuffer[c] = result.frame.color[pixel_index * 4 + c];
    summary.visible = probe.visible();
    const std::vector<ProbedFragment>& fragments = probe.fragments();
    for (const ProbedFragment& fragment : fragments) {
      HistoryEntry entry;
      entry.mesh = fragment.mesh;
      entry.mesh_name = mesh_name(loaded.scene.meshes[fragment.mesh]);
      entry.triangle = fragment.triangle;
      entry.depth = fragment.depth;
      entry.shaded = fragment.shaded;
      entry.depth_passed = fragment.depth_passed;
      entry.discarded = fragment.discarded;
      entry.written = fragment.written;
      std::copy(fragment.color, fragment.color + 4, entry.color);
      summary.history.push_back(entry);
    }

    std::vector<int> chosen;
    if (layer == "all") {
      for (size_t i = 0; i < fragments.size(); ++i) chosen.push_back(static_cast<int>(i));
    } else if (!layer.empty()) {
      if (!is_whole_number(layer) || std::stoul(layer) >= fragments.size()) {
        throw UsageError("--layer " + layer + ": the pixel has " + std::to_string(fragments.size()) +
                         " fragments (layers 0.." + std::to_string(fragments.size()) + "), or use --layer all");
      }
      chosen.push_back(std::stoi(layer));
    } else if (summary.visible >= 0) {
      chosen.push_back(summary.visible);
    } else if (!fragments.empty()) {
      chosen.push_back(static_cast<int>(fragments.size() - 1));  // none was written: show the last attempt
    }

    std::vector<TraceReport> reports;
    std::vector<MeshVertices> vertices_of_mesh(loaded.scene.meshes.size());
    std::vector<bool> vertices_ready(loaded.scene.meshes.size(), false);
    for (int index : chosen) {
      const ProbedFragment& fragment = fragments[static_cast<size_t>(index)];
      if (!vertices_ready[fragment.mesh]) {
        vertices_of_mesh[fragment.mesh] = shade_vertices(loaded, fragment.mesh, options.execution);
        vertices_ready[fragment.mesh] = true;
      }
      reports.push_back(fragment_report(loaded, fragment, index, vertices_of_mesh[fragment.mesh], options));
    }
    std::cout << (json ? format_trace_json(&summary, reports) : format_trace_text(&summary, reports));
    return 0;
  }

  TraceReport fragment_report(const LoadedScene& loaded, const ProbedFragment& fragment, int layer_index,
                              const MeshVertices& vertices, const RenderOptions& options) {
    const Mesh& mesh = loaded.scene.meshes[fragment.mesh];
    const Program& program = *loaded.programs[fragment.mesh].fragment;
    TraceReport report;
    report.stage = Stage::Fragment;
    report.program = &program;
    report.sources = sources_of(loaded, &program);
    report.mesh = fragment.mesh;
    report.mesh_name = mesh_name(mesh);
    report.layer = layer_index;
    report.triangle = fragment.triangle;
    report.discarded = fragment.discarded;

    const Geometry& geometry = *mesh.geometry;
    glm::vec4 corners[3];
    for (int k = 0; k < 3; ++k) {
      const size_t at = static_cast<size_t>(fragment.triangle) * 3 + k;
      const uint32_t vertex = geometry.index.empty() ? static_cast<uint32_t>(at) : geometry.index[at];
      report.corners[k].vertex = vertex;
      report.corners[k].command = vertex_command(vertex, fragment.mesh);
      const uint32_t slot = vertices.shaded.slot_of(vertex);
      corners[k] = slot != kNotShaded ? vertices.shaded.positions[slot] : glm::vec4(0.0f);
    }
    const double ndc_x = (fragment.quad.x + (fragment.lane & 1) + 0.5) / scene.width * 2.0 - 1.0;
    const double ndc_y = (fragment.quad.y + (fragment.lane >> 1) + 0.5) / scene.height * 2.0 - 1.0;
    barycentrics(corners, ndc_x, ndc_y, report.screen_barycentric, report.perspective_barycentric);

    if (fragment.start_registers.empty()) {
      report.note = "not shaded: the early depth test hid its whole quad";
      return report;
    }
    if (!fragment.depth_passed) {
      report.note = fragment.early_depth ? "failed the early depth test; its quad ran with it as a helper"
                                         : "failed the depth test after shading";
    } else if (fragment.discarded) {
      report.note = "discarded";
    }
    // The quad runs again with its four lanes, helpers included, so derivatives match the draw.
    Executor executor(program);
    load_probed_quad(fragment, executor);
    auto recorder = std::make_unique<TraceRecorder>(executor, fragment.lane);
    ExecutionError error = executor.run(LaneMask{0xf}, fragment.execution, recorder.get());
    if (error.failed()) throw UsageError("the traced fragment shader stopped: " + error.message);
    traces.push_back(std::make_unique<Trace>(recorder->trace()));
    report.trace = traces.back().get();
    report.discarded = ((executor.discarded() >> fragment.lane) & 1u) != 0;

    const std::vector<Scalar>& start = report.trace->initial;
    for (const Variable& varying : program.varyings) {
      if (varying.first_register == kNoRegister) continue;
      report.inputs.push_back(variable_value(program, varying.name, varying.type, varying.first_register, start));
    }
    const BuiltinRegisters& builtins = program.builtins;
    if (builtins.frag_coord != kNoRegister) {
      report.inputs.push_back(builtin_value(program, "gl_FragCoord", builtins.frag_coord, 4, start));
    }
    if (builtins.front_facing != kNoRegister) {
      Type boolean;
      boolean.base = Type::Base::Bool;
      report.inputs.push_back(variable_value(program, "gl_FrontFacing", boolean, builtins.front_facing, start));
    }
    const std::vector<Scalar> end = lane_registers(executor, fragment.lane);
    const uint32_t color = builtins.frag_color != kNoRegister ? builtins.frag_color : builtins.frag_data;
    if (color != kNoRegister) {
      report.outputs.push_back(builtin_value(program, "gl_FragColor", color, 4, end));
      for (int c = 0; c < 4 && fragment.shaded && !fragment.discarded; ++c) {
        if (std::memcmp(&end[color + c], &fragment.color[c], sizeof(float)) != 0) {
          std::cerr << "warning: the traced colour differs from the draw's; please report this\n";
          break;
        }
      }
    }
    return report;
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
    std::string names;
    for (size_t i = 0; i < meshes.size(); ++i) {
      names += (i ? ", " : "") + std::to_string(i) + (meshes[i].name.empty() ? "" : " '" + meshes[i].name + "'");
    }
    throw UsageError("no mesh '" + mesh + "'; the scene has: " + names);
  }

  int trace_vertex(LoadedScene& loaded) {
    const size_t mesh_index = choose_mesh(loaded);
    const Mesh& mesh = loaded.scene.meshes[mesh_index];
    if (loaded.programs[mesh_index].vertex == nullptr || !mesh.geometry || !mesh.material) {
      throw UsageError("mesh " + std::to_string(mesh_index) + " is not drawn (no shaders or geometry)");
    }
    const Program& program = *loaded.programs[mesh_index].vertex;
    const Geometry& geometry = *mesh.geometry;
    const uint32_t vertex = static_cast<uint32_t>(vertex_index);
    if (vertex >= geometry.vertex_count) {
      throw UsageError("vertex " + std::to_string(vertex) + " is outside the mesh's " +
                       std::to_string(geometry.vertex_count) + " vertices");
    }
    const RenderOptions options = loaded.render_options(scene);
    const MeshVertices vertices = shade_vertices(loaded, mesh_index, options.execution);
    const uint32_t slot = vertices.shaded.slot_of_vertex[vertex];
    if (slot == kNotShaded) throw UsageError("vertex " + std::to_string(vertex) + " is used by no triangle");

    // Its whole batch runs again, as in the draw.
    std::vector<uint32_t> vertex_of_slot(vertices.shaded.positions.size(), 0);
    for (uint32_t v = 0; v < vertices.shaded.slot_of_vertex.size(); ++v) {
      if (vertices.shaded.slot_of_vertex[v] != kNotShaded) vertex_of_slot[vertices.shaded.slot_of_vertex[v]] = v;
    }
    const uint32_t first = slot / kBatchLanes * kBatchLanes;
    const int count = static_cast<int>(std::min<size_t>(kBatchLanes, vertex_of_slot.size() - first));
    const int lane = static_cast<int>(slot - first);
    Executor executor(program);
    for (const UniformAssignment& uniform : vertices.uniforms) {
      if (uniform.reg != kNoRegister) executor.broadcast(uniform.reg, uniform.value);
    }
    load_vertex_attributes(program, geometry, vertex_of_slot, first, count, executor);
    auto recorder = std::make_unique<TraceRecorder>(executor, lane);
    const LaneMask present = first_lanes(count);
    ExecutionError error = executor.run(present, options.execution, recorder.get());
    if (error.failed()) {
      std::cerr << format_execution_error(error, loaded) << "\n";
      return 1;
    }
    traces.push_back(std::make_unique<Trace>(recorder->trace()));

    TraceReport report;
    report.stage = Stage::Vertex;
    report.program = &program;
    report.trace = traces.back().get();
    report.sources = sources_of(loaded, &program);
    report.mesh = mesh_index;
    report.mesh_name = mesh_name(mesh);
    report.vertex = vertex;
    for (const Variable& attribute : program.attributes) {
      if (attribute.first_register == kNoRegister) continue;
      report.inputs.push_back(
          variable_value(program, attribute.name, attribute.type, attribute.first_register, report.trace->initial));
    }
    const std::vector<Scalar> end = lane_registers(executor, lane);
    if (program.builtins.position != kNoRegister) {
      report.outputs.push_back(builtin_value(program, "gl_Position", program.builtins.position, 4, end));
    }
    for (const Variable& varying : program.varyings) {
      if (varying.first_register == kNoRegister) continue;
      report.outputs.push_back(variable_value(program, varying.name, varying.type, varying.first_register, end));
    }
    std::vector<TraceReport> reports;
    reports.push_back(std::move(report));
    std::cout << (json ? format_trace_json(nullptr, reports) : format_trace_text(nullptr, reports));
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
  trace_app->add_option("--pixel", command->pixel,
                        "X,Y in image coordinates, origin at the TOP LEFT as in the PNG; traces the fragment the "
                        "image shows there");
  trace_app->add_option("--layer", command->layer,
                        "with --pixel: 'all' traces every fragment that touched the pixel in draw order (depth-failed "
                        "and discarded ones too); K traces the K-th (0-based)");
  trace_app->add_option("--vertex-index", command->vertex_index, "trace the vertex shader for this vertex")
      ->check(CLI::Range(0, 1 << 30));
  trace_app->add_option("--mesh", command->mesh, "with a vertex: the mesh, by name or index (default: the first)");
  trace_app->add_flag("--json", command->json, "machine-readable output (schema glint-trace/1, see cli/trace_format.cpp)");
  registry.add(trace_app, [command] { return command->run(); });
}

}  // namespace glint
