#include "tools/diff/frame_diff.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "runtime/image.h"
#include "tools/invocation/invocation.h"
#include "tools/scene/output_file.h"
#include "tools/scene/reference_input.h"

namespace glint {

namespace {

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::duration duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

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

nlohmann::json statistics_json(const ShadingStatistics& statistics, const SceneOptions& scene) {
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
                     {"reference", color_json(statistics.worst_reference)},
                     {"command", debug_pixel_command(scene, ImagePixel{statistics.worst_x, statistics.worst_y})}};
  return json;
}

nlohmann::json report_json(const DiffReport& report, const SceneOptions& scene) {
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
          {"shading", statistics_json(report.frame.shading.both, scene)},
          {"interior", statistics_json(report.frame.shading.interior, scene)},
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

void print_statistics(std::ostream& out, const char* label, const ShadingStatistics& statistics, int tolerance,
                      const SceneOptions& scene) {
  out << label << " " << statistics.pixels << " pixels: " << percent(statistics.within_fraction) << " within "
      << tolerance << "/255, max " << statistics.max_difference << "/255, mean "
      << number(statistics.mean_difference) << ", RMSE " << number(statistics.rmse) << ", PSNR "
      << (std::isfinite(statistics.psnr) ? number(statistics.psnr, "%.1f") + " dB" : std::string("inf")) << "; "
      << statistics.above_1 << " above 1/255, " << statistics.above_2 << " above 2/255\n";
  if (statistics.worst_x >= 0 && statistics.max_difference > 0) {
    out << "    worst pixel (" << statistics.worst_x << ", " << statistics.worst_y << "): glint "
        << color_text(statistics.worst_glint) << ", driver " << color_text(statistics.worst_reference) << "\n";
    out << "    open it: " << debug_pixel_command(scene, ImagePixel{statistics.worst_x, statistics.worst_y}) << "\n";
  }
}

void print_report(std::ostream& out, const DiffReport& report, const SceneOptions& scene) {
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
  print_statistics(out, "shading on", frame.shading.both, frame.shading.tolerance, scene);
  print_statistics(out, "  interior", frame.shading.interior, frame.shading.tolerance, scene);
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

}  // namespace

FrameDiff run_frame_diff(const LoadedScene& loaded, const SceneOptions& scene, const FrameDiffOptions& options,
                         double load_ms) {
  DiffReport report;
  report.scene = scene.input.empty() ? "lecture scene" : scene.input;
  report.driver = options.driver;
  report.thresholds.min_interior_within = options.min_interior_within_percent / 100.0;
  report.thresholds.max_coverage_mismatch = options.max_coverage_mismatch_percent / 100.0;
  report.timing.frames = options.frames;
  report.timing.glint_parse_compile_ms = load_ms;
  for (const std::unique_ptr<CompiledMaterial>& material : loaded.materials) {
    report.timing.glint_parse_ms += material->programs.parse_ms;
    report.timing.glint_lowering_ms += material->programs.lowering_ms;
  }

  // glint's frames.
  RenderResult glint;
  std::vector<double> glint_times;
  for (int frame = 0; frame < options.frames; ++frame) {
    const Clock::time_point before = Clock::now();
    RenderResult result = render(loaded.scene, *loaded.camera, loaded.programs, loaded.render_options(scene));
    glint_times.push_back(milliseconds(Clock::now() - before));
    if (result.error.failed()) throw ShaderFailure(format_execution_error(result.error, loaded));
    if (frame == 0) glint = std::move(result);
  }
  report.timing.glint_frame_ms = median(glint_times);
  report.warnings = glint.warnings;

  // The driver's frames: the first also captures vertex outputs.
  std::unique_ptr<ReferenceDriver> reference = make_reference_driver(options.driver);
  ReferenceInput input = make_reference_input(loaded, scene.width, scene.height, false, report.warnings);
  input.scene.warm_up = true;
  ReferenceFrame drawn;
  std::vector<double> reference_times;
  try {
    for (int frame = 0; frame < options.frames; ++frame) {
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
    throw ShaderFailure(options.driver + ": " + error.what());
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
      const GlintVertexOutputs ours = glint_vertex_outputs(loaded, scene, mesh.mesh);
      if (ours.error.failed()) throw ShaderFailure(format_execution_error(ours.error, loaded));
      mesh.comparison = compare_vertex_outputs(ours.table, theirs, ours.shaded);
    }
    report.vertices.push_back(std::move(mesh));
  }

  report.frame = compare_frames(glint.frame, drawn.frame, options.tolerance);
  report.pass = within_thresholds(report.frame, report.thresholds);
  if (!options.heatmap.empty()) {
    write_png_replacing(options.heatmap, scene.width, scene.height, heat_map(glint.frame, drawn.frame));
    report.heatmap = options.heatmap;
  }

  FrameDiff diff;
  if (options.first_divergence.enabled) {
    diff.divergence = find_first_divergence(loaded, scene, options.driver, report.frame, options.first_divergence);
  }
  diff.report = std::move(report);
  return diff;
}

std::string format_frame_diff_text(const FrameDiff& diff, const SceneOptions& scene) {
  std::ostringstream out;
  print_report(out, diff.report, scene);
  if (diff.divergence) print_first_divergence(out, *diff.divergence);
  return out.str();
}

nlohmann::json format_frame_diff_json(const FrameDiff& diff, const SceneOptions& scene) {
  nlohmann::json output = report_json(diff.report, scene);
  if (diff.divergence) output["first_divergence"] = first_divergence_json(*diff.divergence);
  return output;
}

GlintVertexOutputs glint_vertex_outputs(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh_index) {
  GlintVertexOutputs result;
  const Program& vertex = *loaded.programs.at(mesh_index).vertex;
  const Geometry& geometry = *loaded.scene.meshes.at(mesh_index).geometry;
  // Every varying the vertex shader writes, as transform feedback captures them.
  const VaryingLayout captured = vertex_output_layout(vertex);
  const MeshVertices vertices = shade_mesh_vertices(loaded, mesh_index, loaded.render_options(scene), &captured);
  const VaryingLayout& layout = vertices.layout;
  const ShadedVertices& shaded = vertices.shaded;
  result.error = vertices.error;

  VertexOutputTable& table = result.table;
  table.names.push_back("gl_Position");
  table.offsets.push_back(0);
  table.sizes.push_back(4);
  table.floats_per_vertex = 4;
  for (const VaryingLink& link : layout.links) {
    const Variable* variable = vertex.find_varying(link.name);
    // Transform feedback names array elements one by one.
    const uint32_t elements = variable != nullptr && variable->type.is_array() ? variable->type.array_size : 1;
    const uint32_t element_size = link.components / elements;
    for (uint32_t element = 0; element < elements; ++element) {
      table.names.push_back(variable != nullptr && variable->type.is_array()
                                ? link.name + "[" + std::to_string(element) + "]"
                                : link.name);
      table.offsets.push_back(4 + link.offset + element * element_size);
      table.sizes.push_back(element_size);
    }
    table.floats_per_vertex += link.components;
  }
  table.vertex_count = geometry.vertex_count;
  table.values.assign(static_cast<size_t>(table.vertex_count) * table.floats_per_vertex, 0.0f);
  result.shaded.assign(geometry.vertex_count, 0);
  if (result.error.failed()) return result;
  for (uint32_t v = 0; v < geometry.vertex_count; ++v) {
    const uint32_t slot = shaded.slot_of(v);
    if (slot == kNotShaded) continue;
    result.shaded[v] = 1;
    float* out = table.values.data() + static_cast<size_t>(v) * table.floats_per_vertex;
    for (int c = 0; c < 4; ++c) out[c] = shaded.positions[slot][c];
    const float* varyings = shaded.varyings_of(slot);
    for (uint32_t c = 0; c < layout.components; ++c) out[4 + c] = varyings[c];
  }
  return result;
}

}  // namespace glint
