#include "tools/trace/trace_report.h"

#include <cmath>
#include <cstring>

#include <glm/glm.hpp>

#include "tools/invocation/unread_inputs.h"
#include "tools/trace/assignments.h"

namespace glint {

namespace {

NamedValue builtin_value(const Program& program, const char* name, uint32_t first, uint8_t components,
                         const std::vector<Scalar>& registers) {
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = components;
  return variable_value(program, name, type, first, registers);
}

Assignments assignments_at_end(const Program& program, const Trace& trace) {
  Assignments assignments(program);
  for (const TraceStep& step : trace.steps) assignments.apply(step);
  return assignments;
}

HistoryEntry history_entry(const LoadedScene& loaded, const ProbedFragment& fragment) {
  HistoryEntry entry;
  entry.mesh = fragment.mesh;
  entry.mesh_name = loaded.scene.meshes[fragment.mesh].name;
  entry.primitive = loaded.scene.meshes[fragment.mesh].primitive;
  entry.triangle = fragment.triangle;
  entry.depth = fragment.depth;
  entry.shaded = fragment.shaded;
  entry.depth_passed = fragment.depth_passed;
  entry.discarded = fragment.discarded;
  entry.written = fragment.written;
  std::copy(fragment.color, fragment.color + 4, entry.color);
  return entry;
}

// The layers a --layer value names.
std::vector<int> chosen_layers(const PixelFragments& pixel, const std::string& layer) {
  std::vector<int> chosen;
  if (layer == "all") {
    for (size_t i = 0; i < pixel.fragments.size(); ++i) chosen.push_back(static_cast<int>(i));
  } else if (!layer.empty()) {
    if (layer.size() > 9 || layer.find_first_not_of("0123456789") != std::string::npos) {
      throw UsageError("--layer must be a whole number or 'all' (got '" + layer + "')");
    }
    chosen.push_back(pixel.choose_layer(std::stoi(layer)));
  } else if (pixel.default_layer() >= 0) {
    chosen.push_back(pixel.default_layer());
  }
  return chosen;
}

TraceReport fragment_report(const LoadedScene& loaded, const SceneOptions& scene, const ProbedFragment& fragment,
                            int layer, const MeshVertices& vertices, TraceResult& result) {
  const Mesh& mesh = loaded.scene.meshes[fragment.mesh];
  const Program& program = *loaded.programs[fragment.mesh].fragment;
  TraceReport report;
  report.stage = Stage::Fragment;
  report.program = &program;
  report.sources = sources_of(loaded, &program);
  report.mesh = fragment.mesh;
  report.mesh_name = mesh.name;
  report.layer = layer;
  report.primitive = mesh.primitive;
  report.triangle = fragment.triangle;
  report.discarded = fragment.discarded;

  const std::vector<uint32_t> corner_vertices = primitive_vertices(*mesh.geometry, mesh.primitive, fragment.triangle);
  glm::vec4 corners[3];
  for (size_t k = 0; k < corner_vertices.size(); ++k) {
    report.corners.push_back({corner_vertices[k], trace_vertex_command(scene, corner_vertices[k], fragment.mesh)});
    const uint32_t slot = vertices.shaded.slot_of(corner_vertices[k]);
    corners[k] = slot != kNotShaded ? vertices.shaded.positions[slot] : glm::vec4(0.0f);
  }
  if (corner_vertices.size() == 3) {
    const double ndc_x = (quad_lane_x(fragment.quad, fragment.lane) + 0.5) / scene.width * 2.0 - 1.0;
    const double ndc_y = (quad_lane_y(fragment.quad, fragment.lane) + 0.5) / scene.height * 2.0 - 1.0;
    barycentrics(corners, ndc_x, ndc_y, report.screen_barycentric, report.perspective_barycentric);
  }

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
  FragmentReplay replay(fragment, program);
  const Executor& executor = replay.executor();
  auto recorder = std::make_unique<TraceRecorder>(executor, fragment.lane);
  const ExecutionError error = replay.run(recorder.get());
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));
  result.traces.push_back(std::make_unique<Trace>(recorder->trace()));
  report.trace = result.traces.back().get();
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
  if (builtins.point_coord != kNoRegister && mesh.primitive == PrimitiveKind::Points) {
    report.inputs.push_back(builtin_value(program, "gl_PointCoord", builtins.point_coord, 2, start));
  }
  const std::vector<Scalar> end = lane_registers(executor, fragment.lane);
  const uint32_t color = builtins.frag_color != kNoRegister ? builtins.frag_color : builtins.frag_data;
  if (report.discarded) {
    // A discarded fragment writes no colour: whatever its registers hold is not an output.
    for (const TraceStep& step : report.trace->steps) {
      if (step.discarded) report.discarded_at = step.where;
    }
    report.note = "discarded at line " + std::to_string(report.discarded_at.line);
  } else if (color != kNoRegister) {
    report.outputs.push_back(builtin_value(program, "gl_FragColor", color, 4, end));
    assignments_at_end(program, *report.trace).mark(report.outputs.back(), color);
    for (int c = 0; c < 4 && fragment.shaded && !fragment.discarded; ++c) {
      if (std::memcmp(&end[color + c], &fragment.color[c], sizeof(float)) != 0) {
        result.warnings.push_back("the traced colour differs from the draw's; please report this");
        break;
      }
    }
  }
  return report;
}

}  // namespace

TraceResult trace_pixel(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel,
                        const std::string& layer) {
  PixelFragments probed = probe_pixel(loaded, scene, pixel);
  TraceResult result;
  result.warnings = probed.render.warnings;
  if (probed.render.error.failed()) throw ShaderFailure(format_execution_error(probed.render.error, loaded));
  auto summary = std::make_unique<PixelSummary>();
  summary->x = pixel.x;
  summary->y = pixel.y;
  summary->gl_x = pixel.x;
  summary->gl_y = window_row(pixel.y, scene.height);
  summary->width = scene.width;
  summary->height = scene.height;
  const size_t pixel_index = static_cast<size_t>(pixel.y) * static_cast<size_t>(scene.width) + pixel.x;
  for (int c = 0; c < 4; ++c) summary->framebuffer[c] = probed.render.frame.color[pixel_index * 4 + c];
  summary->visible = probed.visible;
  for (const ProbedFragment& fragment : probed.fragments) summary->history.push_back(history_entry(loaded, fragment));

  std::vector<std::unique_ptr<MeshVertices>> vertices_of_mesh(loaded.scene.meshes.size());
  const RenderOptions options = loaded.render_options(scene);
  for (int index : chosen_layers(probed, layer)) {
    const ProbedFragment& fragment = probed.fragments[static_cast<size_t>(index)];
    if (!vertices_of_mesh[fragment.mesh]) {
      vertices_of_mesh[fragment.mesh] =
          std::make_unique<MeshVertices>(shade_mesh_vertices(loaded, fragment.mesh, options));
    }
    result.reports.push_back(fragment_report(loaded, scene, fragment, index, *vertices_of_mesh[fragment.mesh], result));
  }
  result.pixel = std::move(summary);
  return result;
}

TraceResult trace_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh_index, uint32_t vertex) {
  const VertexInvocation found = find_vertex(loaded, scene, mesh_index, vertex);
  const Program& program = *loaded.programs[mesh_index].vertex;
  VertexReplay replay(loaded, found.vertices, found.batch);
  const Executor& executor = replay.executor();
  auto recorder = std::make_unique<TraceRecorder>(executor, found.batch.lane);
  const ExecutionError error = replay.run(recorder.get(), found.options.execution);
  if (error.failed()) throw ShaderFailure(format_execution_error(error, loaded));

  TraceResult result;
  result.traces.push_back(std::make_unique<Trace>(recorder->trace()));
  TraceReport report;
  report.stage = Stage::Vertex;
  report.program = &program;
  report.trace = result.traces.back().get();
  report.sources = sources_of(loaded, &program);
  report.mesh = mesh_index;
  report.mesh_name = loaded.scene.meshes[mesh_index].name;
  report.vertex = vertex;
  for (const Variable& attribute : program.attributes) {
    if (attribute.first_register == kNoRegister) continue;
    report.inputs.push_back(
        variable_value(program, attribute.name, attribute.type, attribute.first_register, report.trace->initial));
  }
  const std::vector<Scalar> end = lane_registers(executor, found.batch.lane);
  const Assignments assignments = assignments_at_end(program, *report.trace);
  if (program.builtins.position != kNoRegister) {
    report.outputs.push_back(builtin_value(program, "gl_Position", program.builtins.position, 4, end));
    assignments.mark(report.outputs.back(), program.builtins.position);
  }
  for (const Variable& varying : program.varyings) {
    if (varying.first_register == kNoRegister) continue;
    report.outputs.push_back(variable_value(program, varying.name, varying.type, varying.first_register, end));
    assignments.mark(report.outputs.back(), varying.first_register);
  }
  result.reports.push_back(std::move(report));
  return result;
}

}  // namespace glint
