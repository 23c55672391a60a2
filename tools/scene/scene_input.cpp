#include "tools/scene/scene_input.h"
#include "tools/scene/stress_cases.h"

#include <filesystem>
#include <iostream>
#include <map>

#include "frontend/prelude.h"
#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"
#include "tools/scene/lecture_options.h"
#include "tools/scene/terminal.h"
#include "tools/scene/lowercase.h"

namespace glint {

const char* const kLectureVertexShader = R"(varying vec3 point_color;
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

vec3 LambertianReflection( vec3 C, vec3 L, vec3 N )
{
    float ka = 0.4;
    float kd = 0.6;

    float dd = max( dot( N, L ), 0.0 );
    float Ia = ka;
    float Id = kd * dd;
    return C * ( Ia + Id );
}

void main()
{
    point_position = modelViewMatrix * vec4( position, 1.0 );
    normal_vector = normalMatrix * normal;

    vec3 C = color;
    vec3 L = normalize( light_position - point_position.xyz );
    vec3 N = normalize( normal_vector );
    point_color = LambertianReflection( C, L, N );
    gl_Position = projectionMatrix * point_position;
}
)";

const char* const kLectureFragmentShader = R"(varying vec3 point_color;

void main()
{
    gl_FragColor = vec4( point_color, 1.0 );
}
)";

namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool is_page(const std::string& spec) {
  std::string path = spec.substr(0, spec.find('#'));
  std::string name = ascii_lowercase(path);
  return ends_with(name, ".html") || ends_with(name, ".htm");
}

namespace {

void parse_size(SceneOptions& options) {
  const std::string& text = options.size;
  size_t x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size())
    throw UsageError("--size must be WIDTHxHEIGHT, e.g. 500x500 (got '" + text + "')");
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError("--size must be WIDTHxHEIGHT with positive whole numbers (got '" + text + "')");
    return std::stol(part);
  };
  long width = number(text.substr(0, x));
  long height = number(text.substr(x + 1));
  if (width < 1 || height < 1 || width > kMaxFramebufferSide || height > kMaxFramebufferSide)
    throw UsageError("--size " + text + " is out of range: each side must be 1.." +
                     std::to_string(kMaxFramebufferSide));
  options.width = static_cast<int>(width);
  options.height = static_cast<int>(height);
}

// One shader given on the command line: a .vert/.frag file, or PAGE.html#id.
ShaderSource load_one_shader(const std::string& spec, bool vertex) {
  if (!is_page(spec)) return load_shader_file(spec);
  size_t hash = spec.find('#');
  if (hash == std::string::npos || hash + 1 >= spec.size())
    throw SourceError("'" + spec + "': name the script block, e.g. " + spec.substr(0, hash) + "#phong.vert");
  return load_page_block(spec.substr(0, hash), spec.substr(hash + 1));
}

std::string file_part(const std::string& spec) { return spec.substr(0, spec.find('#')); }

// A shader file given where the scene goes ("glint render my.frag") would
// be read as three.js JSON; say which option takes it instead.
void refuse_shader_as_scene(const std::string& input) {
  const std::string name = ascii_lowercase(input);
  const bool vertex = ends_with(name, ".vert") || ends_with(name, ".vs");
  const bool fragment = ends_with(name, ".frag") || ends_with(name, ".fs");
  if (!vertex && !fragment) return;
  const std::string base = input.substr(0, input.rfind('.'));
  const std::string other = base + (vertex ? ".frag" : ".vert");
  const std::string pair_hint = std::filesystem::exists(other) ? other : (vertex ? "FILE.frag" : "FILE.vert");
  throw UsageError("'" + input + "' is a " + (vertex ? "vertex" : "fragment") +
                   " shader, not a scene: give it as " +
                   (vertex ? "--vertex " + input + " --fragment " + pair_hint
                           : "--vertex " + pair_hint + " --fragment " + input) +
                   " (the scene is then the lecture's)");
}

// The ids of "PAGE.html#FIRST,SECOND", as load_page reads them.
bool page_ids(const std::string& spec, std::string& page, std::string& first, std::string& second) {
  const size_t slash = spec.find_last_of('/');
  const size_t hash = spec.find('#', slash == std::string::npos ? 0 : slash + 1);
  if (hash == std::string::npos) return false;
  const size_t comma = spec.find(',', hash);
  if (comma == std::string::npos) return false;
  page = spec.substr(0, hash);
  first = spec.substr(hash + 1, comma - hash - 1);
  second = spec.substr(comma + 1);
  return true;
}

// load_page takes the two ids in either order, by their script types, as
// a page that names them the other way round still draws; the commands
// glint prints afterwards name them in order.
void correct_swapped_page_ids(SceneOptions& options, const ShaderPair& pair) {
  std::string page, first, second;
  if (!page_ids(options.input, page, first, second)) return;
  if (first == pair.vertex.id || first != pair.fragment.id || second != pair.vertex.id) return;
  const std::string corrected = page + "#" + pair.vertex.id + "," + pair.fragment.id;
  if (!options.quiet)
    print_warning("'" + options.input + "' names the fragment shader first; the vertex shader's id comes first: " +
                  corrected);
  options.input = corrected;
}

// --vertex and --fragment given each other's shader: two files whose names
// say so, or two script ids of one page whose types say so.
bool overrides_swapped(const SceneOptions& options) {
  const std::string vertex = ascii_lowercase(options.vertex_override), fragment = ascii_lowercase(options.fragment_override);
  if (ends_with(vertex, ".frag") && ends_with(fragment, ".vert")) return true;
  if (!is_page(options.vertex_override) || file_part(options.vertex_override) != file_part(options.fragment_override))
    return false;
  const size_t vertex_hash = options.vertex_override.find('#'), fragment_hash = options.fragment_override.find('#');
  if (vertex_hash == std::string::npos || fragment_hash == std::string::npos) return false;
  const std::string vertex_id = options.vertex_override.substr(vertex_hash + 1);
  const std::string fragment_id = options.fragment_override.substr(fragment_hash + 1);
  try {
    return load_page(file_part(options.vertex_override) + "#" + vertex_id + "," + fragment_id).vertex.id != vertex_id;
  } catch (const SourceError&) {
    return false;  // loading each one says what is wrong
  }
}

void correct_swapped_overrides(SceneOptions& options) {
  if (!overrides_swapped(options)) return;
  std::swap(options.vertex_override, options.fragment_override);
  if (!options.quiet)
    print_warning("--vertex and --fragment name each other's shader; glint takes them as --vertex " +
                  options.vertex_override + " --fragment " + options.fragment_override);
}

// three.js draws with the camera's own aspect; the lecture's page made its
// camera for its 500x500 canvas, and a page drawn at another size sets
// camera.aspect = width / height and calls updateProjectionMatrix(), as
// three.js's examples do on resize. A scene file's camera keeps the aspect
// it was saved with.
void fit_camera_to_canvas(Camera& camera, int width, int height) {
  CameraParameters parameters = camera_parameters(camera);
  parameters.aspect = static_cast<double>(width) / static_cast<double>(height);
  set_camera_projection(camera, parameters);
}

}  // namespace

const char* float_model_name(FloatModel model) {
  switch (model) {
    case FloatModel::Fp32: return "fp32";
    case FloatModel::Fp64: return "fp64";
    case FloatModel::MediumpAsFp16: return "fp16";
  }
  return "fp32";
}

bool LoadedScene::ok() const {
  for (const Diagnostic& diagnostic : diagnostics)
    if (diagnostic.severity == Diagnostic::Severity::Error) return false;
  return true;
}

RenderOptions LoadedScene::render_options(const SceneOptions& options) const {
  RenderOptions render;
  render.width = options.width;
  render.height = options.height;
  render.execution.step_budget = options.step_budget;
  render.execution.float_model = options.float_model;
  return render;
}

LoadedScene load_scene_input(SceneOptions& options) {
  parse_size(options);
  parse_lecture_variation(options);
  if (options.vertex_override.empty() != options.fragment_override.empty())
    throw UsageError("--vertex and --fragment go together: give both, or neither");

  LoadedScene loaded;
  ShaderPair page_pair;
  bool have_pair = false;
  try {
    if (!options.input.empty()) loaded.inputs.push_back(file_part(options.input));
    if (!options.input.empty() && !is_page(options.input)) {
      refuse_shader_as_scene(options.input);
      loaded.scene = load_scene_file(options.input);
      if (options.frame != 0 && !options.quiet)
        print_warning("--frame " + std::to_string(options.frame) + " is ignored: it turns the lecture's knot, and " +
                      options.input + " is a scene file, drawn as saved");
      if (options.lecture != LectureVariation{} && !options.quiet)
        print_warning("--light-position, --camera-position and --geometry are ignored: they vary the lecture "
                      "scene, and " + options.input + " is a scene file, drawn as saved");
    } else {
      if (!options.input.empty()) {
        page_pair = load_page(options.input);
        correct_swapped_page_ids(options, page_pair);
        have_pair = true;
      }
      loaded.scene = lecture_scene(options.frame, kLectureVertexShader, kLectureFragmentShader);
      if (options.lecture != LectureVariation{}) vary_lecture_scene(loaded.scene, options.lecture, "--geometry");
      fit_camera_to_canvas(loaded.scene.cameras.front(), options.width, options.height);
    }
    if (!options.vertex_override.empty()) {
      correct_swapped_overrides(options);
      loaded.inputs.push_back(file_part(options.vertex_override));
      loaded.inputs.push_back(file_part(options.fragment_override));
      page_pair.vertex = load_one_shader(options.vertex_override, true);
      page_pair.fragment = load_one_shader(options.fragment_override, false);
      have_pair = true;
    }
    loaded.camera = options.camera.empty() ? nullptr : &choose_camera(loaded.scene, options.camera);
  } catch (const SourceError& error) {
    throw UsageError(error.what());
  } catch (const SceneError& error) {
    throw UsageError(error.what());
  }
  if (!loaded.camera) {
    if (loaded.scene.cameras.empty()) throw UsageError(loaded.scene.source + ": the scene has no camera");
    loaded.camera = &loaded.scene.cameras.front();
  }

  // Each material is compiled once, however many meshes share it.
  std::map<const Material*, CompiledMaterial*> by_material;
  for (const Mesh& mesh : loaded.scene.meshes) {
    const Material* material = mesh.material.get();
    MeshPrograms programs;
    if (material && mesh.visible) {
      auto found = by_material.find(material);
      CompiledMaterial* compiled = found == by_material.end() ? nullptr : found->second;
      if (!compiled) {
        auto entry = std::make_unique<CompiledMaterial>();
        entry->material = material;
        if (have_pair) {
          entry->sources = page_pair;
        } else if (options.input.empty()) {
          // The embedded lecture scene: name its shaders after the lecture's hint.
          entry->sources.vertex.file = "lecture:gouraud.vert";
          entry->sources.vertex.text = material->vertex_shader;
          entry->sources.fragment.file = "lecture:gouraud.frag";
          entry->sources.fragment.text = material->fragment_shader;
          entry->built_in = true;
        } else if (!material->vertex_shader.empty() || !material->fragment_shader.empty()) {
          std::string where = loaded.scene.source + ": material " +
                              (material->name.empty() ? material->uuid : material->name);
          entry->sources.vertex.file = where + " vertexShader";
          entry->sources.vertex.text = material->vertex_shader;
          entry->sources.fragment.file = where + " fragmentShader";
          entry->sources.fragment.text = material->fragment_shader;
        } else {
          throw UsageError(loaded.scene.source + ": mesh '" + (mesh.name.empty() ? mesh.uuid : mesh.name) +
                           "' uses a " + material->type +
                           ", which has no GLSL of its own; give --vertex and --fragment");
        }
        for (ShaderSource* source : {&entry->sources.vertex, &entry->sources.fragment}) {
          for (const ShaderSource& unsaved : options.unsaved_sources) {
            if (unsaved.file == source->file && unsaved.id == source->id) source->text = unsaved.text;
          }
        }
        MaterialOptions material_options;
        material_options.raw = material->raw;
        material_options.vertex_colors = material->vertex_colors;
        entry->prelude_vertex = prelude_text(Stage::Vertex, material_options);
        entry->prelude_fragment = prelude_text(Stage::Fragment, material_options);
        entry->programs = compile_pair(entry->sources, material_options);
        for (const Diagnostic& diagnostic : entry->programs.diagnostics) loaded.diagnostics.push_back(diagnostic);
        compiled = entry.get();
        by_material[material] = compiled;
        loaded.materials.push_back(std::move(entry));
      }
      if (compiled->programs.ok()) {
        programs.vertex = &compiled->programs.vertex;
        programs.fragment = &compiled->programs.fragment;
      }
    }
    loaded.programs.push_back(programs);
  }
  if (!options.stress_case.empty() && loaded.ok()) apply_stress_case(loaded, options.stress_case);
  return loaded;
}

std::string student_source_line(const LoadedScene& loaded, const std::string& file, uint32_t line) {
  for (const auto& material : loaded.materials)
    for (const ShaderSource* source : {&material->sources.vertex, &material->sources.fragment}) {
      if (source->file != file || line < source->first_line) continue;
      size_t skipped = line - source->first_line, start = 0;
      while (skipped > 0 && start != std::string::npos) {
        start = source->text.find('\n', start);
        if (start != std::string::npos) ++start;
        --skipped;
      }
      if (start != std::string::npos) return source->text.substr(start, source->text.find('\n', start) - start);
    }
  return "";
}

std::string format_execution_error(const ExecutionError& error, const LoadedScene& loaded) {
  Diagnostic diagnostic;
  diagnostic.file = error.file;
  diagnostic.line = error.where.line;
  diagnostic.column = error.where.column;
  diagnostic.message = std::string(stage_name(error.stage)) + " shader stopped: " + error.message;
  diagnostic.hint = "make sure every loop ends; raise --step-budget if this much work is intended";
  diagnostic.source_line = student_source_line(loaded, error.file, error.where.line);
  return format_diagnostic(diagnostic);
}

void print_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  const bool colour = colour_enabled(Stream::Errors);
  for (const Diagnostic& diagnostic : diagnostics)
    if (diagnostic.severity == Diagnostic::Severity::Error)
      std::cerr << painted(format_diagnostic(diagnostic), colour) << "\n";
}

}  // namespace glint
