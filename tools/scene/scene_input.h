// tools/scene/: what every tool starts from. The scene options all drawing
// commands share, turning them into compiled, drawable input, the same
// input handed to a reference driver, and the files a tool may write. May
// include runtime/ (reference/ too), frontend/ and interp/.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

// Bad usage or unreadable input: exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A shader that stopped while running (step budget): exit code 1, as for a
// shader that does not compile.
class ShaderFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SceneOptions {
  std::string input;            // SCENE.json, PAGE.html[#vert,frag], or empty for the lecture scene
  std::string vertex_override;  // --vertex FILE.vert | PAGE.html#id
  std::string fragment_override;
  std::string size = "500x500";
  int frame = 0;
  std::string camera;
  uint64_t step_budget = ExecutionOptions{}.step_budget;
  FloatModel float_model = FloatModel::Fp32;  // --precision fp32|fp64|fp16
  bool quiet = false;           // -q: nothing but errors and the command's own output
  std::string stress_case;      // debug, trace --stress CASE: drawn as glint check's stress case CASE
  // The lecture scene varied (tools/scene/lecture_options.h); "" leaves it as the lecture has it.
  std::string light_position, camera_position, geometry;
  // Texts that stand in for what a shader's file holds, as an editor holds
  // them before a save (glint view): each replaces the text of the source
  // with the same file and script id.
  std::vector<ShaderSource> unsaved_sources;

  int width = 500, height = 500;  // parsed from size
  LectureVariation lecture;       // parsed from the three above
};

// The --precision spelling of a float model: "fp32", "fp64" or "fp16".
const char* float_model_name(FloatModel model);

// Whether `spec` (FILE or FILE#ids) names a page, which the loaders read by its <script> ids.
bool is_page(const std::string& spec);

// One material's shaders, compiled once and shared by every mesh that uses it.
struct CompiledMaterial {
  const Material* material = nullptr;
  ShaderPair sources;
  CompiledPair programs;
  std::string prelude_vertex, prelude_fragment;  // what glslang saw before the student's text
  bool built_in = false;  // the lecture's own shaders, drawn when the user gives none
};

struct LoadedScene {
  Scene scene;
  const Camera* camera = nullptr;
  std::vector<std::unique_ptr<CompiledMaterial>> materials;
  std::vector<MeshPrograms> programs;  // one per scene.meshes entry
  std::vector<Diagnostic> diagnostics;
  std::vector<std::string> inputs;     // files the user gave, never to be overwritten
  bool ok() const;
  RenderOptions render_options(const SceneOptions& options) const;
};

// Loads and compiles. Throws UsageError (exit 2) for bad usage or unreadable
// input; compile errors are left in `diagnostics` (exit 1). Warns on
// standard error, unless `options.quiet`, about what it takes otherwise than
// written: `--frame` for a scene file, a vertex and fragment shader named in
// the wrong order (then `options` is corrected, so that commands printed
// later name them in order).
LoadedScene load_scene_input(SceneOptions& options);

// The lecture's Task 1 hint (Gouraud shading, Lambertian reflection), bugs fixed:
// what glint draws when given no shaders at all.
extern const char* const kLectureVertexShader;
extern const char* const kLectureFragmentShader;

// Line `line` (the student's numbering) of the shader named `file`, as
// written; "" when no shader of the scene has it.
std::string student_source_line(const LoadedScene& loaded, const std::string& file, uint32_t line);

// "file:line:col: error: message" for a shader that stopped while drawing.
std::string format_execution_error(const ExecutionError& error, const LoadedScene& loaded);

// Prints the errors among `diagnostics` to stderr, each with its line and
// caret, in colour on a terminal. Warnings are glint check's to report: the
// drawing commands count them in one line (tools/check/draw_findings.h).
void print_diagnostics(const std::vector<Diagnostic>& diagnostics);

}  // namespace glint
