// The precision report (three renders compared) and the explanation of
// what the interpreter pruned.
#include "tools/check/check_extras.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "frontend/prelude.h"
#include "runtime/pipeline/fragment_stage.h"

namespace glint {

namespace {

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Names of the functions defined at file scope in `text` ("type name(...) {").
std::vector<std::string> defined_functions(const std::string& text) {
  std::vector<std::string> names;
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '{') {
      if (depth == 0) {
        size_t close = text.find_last_not_of(" \t\r\n", i == 0 ? 0 : i - 1);
        if (close != std::string::npos && text[close] == ')') {
          size_t open = text.rfind('(', close);
          size_t end = open == std::string::npos ? std::string::npos : text.find_last_not_of(" \t\r\n", open - 1);
          if (end != std::string::npos && is_identifier_char(text[end])) {
            size_t begin = end;
            while (begin > 0 && is_identifier_char(text[begin - 1])) --begin;
            names.push_back(text.substr(begin, end - begin + 1));
          }
        }
      }
      ++depth;
    } else if (text[i] == '}' && depth > 0) {
      --depth;
    } else if (text[i] == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      i = std::min(text.find('\n', i), text.size());
    }
  }
  return names;
}

std::set<std::string> called_functions(const Program& program) {
  std::set<std::string> names;
  for (const InlineCall& call : program.calls) names.insert(call.display_name);
  return names;
}

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

}  // namespace

nlohmann::json precision_report(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                                const RenderOptions& options, double threshold) {
  struct Model {
    const char* name;
    FloatModel model;
  };
  const Model models[] = {{"fp64", FloatModel::Fp64}, {"highp", FloatModel::Fp32}, {"mediump", FloatModel::MediumpAsFp16}};
  nlohmann::json rows = nlohmann::json::array();
  std::vector<float> reference;
  for (const Model& model : models) {
    RenderOptions run = options;
    run.execution.float_model = model.model;
    const auto started = std::chrono::steady_clock::now();
    RenderResult result = render(scene, camera, programs, run);
    const double milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    if (reference.empty()) reference = result.frame.color;
    double worst = 0.0, total = 0.0;
    long long over = 0;
    const size_t pixels = std::min(reference.size(), result.frame.color.size()) / 4;
    for (size_t p = 0; p < pixels; ++p) {
      double pixel_worst = 0.0;
      for (int c = 0; c < 4; ++c) {
        const auto level = [](float v) { return std::isnan(v) ? 0.0 : std::clamp<double>(v, 0.0, 1.0) * 255.0; };
        pixel_worst = std::max(pixel_worst, std::fabs(level(result.frame.color[p * 4 + c]) - level(reference[p * 4 + c])));
      }
      worst = std::max(worst, pixel_worst);
      total += pixel_worst;
      if (pixel_worst > threshold) ++over;
    }
    rows.push_back({{"model", model.name},
                    {"max_levels", worst},
                    {"mean_levels", pixels == 0 ? 0.0 : total / static_cast<double>(pixels)},
                    {"pixels_over", over},
                    {"threshold", threshold},
                    {"milliseconds", milliseconds},
                    {"stopped", result.error.failed()}});
  }
  return rows;
}

Explanation explain_run(const LoadedScene& loaded, const RenderStatistics& statistics) {
  Explanation explanation;
  explanation.json = nlohmann::json::object();
  nlohmann::json materials = nlohmann::json::array();
  for (const auto& material : loaded.materials) {
    if (!material->programs.ok()) continue;
    const Program& vertex = material->programs.vertex;
    const Program& fragment = material->programs.fragment;
    std::vector<std::string> attributes, varyings, builtins, functions;
    for (const Variable& attribute : vertex.attributes) {
      if (attribute.first_register == kNoRegister) attributes.push_back(attribute.name);
    }
    for (const Variable& output : vertex.varyings) {
      const Variable* input = fragment.find_varying(output.name);
      if (input == nullptr || input->first_register == kNoRegister) varyings.push_back(output.name);
    }
    for (const Program* program : {&vertex, &fragment}) {
      for (const Variable& uniform : program->uniforms) {
        if (!uniform.from_prelude || uniform.first_register != kNoRegister) continue;
        const std::string name = uniform.name + " (" + stage_name(program->stage) + ")";
        builtins.push_back(name);
      }
    }
    MaterialOptions options;
    options.raw = material->material ? material->material->raw : false;
    options.vertex_colors = material->material ? material->material->vertex_colors : false;
    for (const auto& [program, source, prelude] :
         {std::tuple{&vertex, &material->sources.vertex, prelude_text(Stage::Vertex, options)},
          std::tuple{&fragment, &material->sources.fragment, prelude_text(Stage::Fragment, options)}}) {
      const std::set<std::string> called = called_functions(*program);
      for (const std::string& name : defined_functions(source->text)) {
        if (name != "main" && called.count(name) == 0) functions.push_back(name + " (" + stage_name(program->stage) + ")");
      }
      for (const std::string& name : defined_functions(prelude)) {
        if (called.count(name) == 0) functions.push_back(name + " (prelude, " + stage_name(program->stage) + ")");
      }
    }
    const bool early = material->material && material->material->depth_test && !program_discards(fragment);
    const std::string label = material->sources.vertex.file + " + " + material->sources.fragment.file;
    explanation.lines.push_back("explain: " + label);
    explanation.lines.push_back("  attributes not read, hence not generated: " + join(attributes));
    explanation.lines.push_back("  varyings not read, hence not interpolated: " + join(varyings));
    explanation.lines.push_back("  built-in uniforms not read, hence not computed: " + join(builtins));
    explanation.lines.push_back("  functions never called, dropped: " + join(functions));
    materials.push_back({{"shaders", label},
                         {"attributes_not_generated", attributes},
                         {"varyings_not_interpolated", varyings},
                         {"builtin_uniforms_not_computed", builtins},
                         {"functions_dropped", functions},
                         {"early_depth_test", early}});
    explanation.lines.push_back(std::string("  early depth test: ") +
                                (early ? "on (no discard)" : "off (the shader discards, or depth testing is off)"));
  }
  explanation.lines.push_back("  work done: " + std::to_string(statistics.vertices_shaded) + " vertices, " +
                              std::to_string(statistics.fragments_shaded) + " fragments shaded, " +
                              std::to_string(statistics.helper_invocations) + " helpers, " +
                              std::to_string(statistics.varying_components_interpolated) +
                              " varying components interpolated, " +
                              std::to_string(statistics.fragments_depth_failed) +
                              " fragments failed the depth test (skipped before shading when the early test is on)");
  explanation.json["materials"] = materials;
  explanation.json["statistics"] = {{"vertices_shaded", statistics.vertices_shaded},
                                    {"fragments_shaded", statistics.fragments_shaded},
                                    {"helper_invocations", statistics.helper_invocations},
                                    {"varying_components_interpolated", statistics.varying_components_interpolated},
                                    {"fragments_depth_failed", statistics.fragments_depth_failed}};
  return explanation;
}

}  // namespace glint
