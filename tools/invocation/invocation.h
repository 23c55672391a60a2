// tools/invocation/: the one place that turns what a user names (a pixel in
// image coordinates, a vertex of a mesh) into the shader invocation the draw
// ran there, and runs that invocation again under an observer, so that every
// tool (trace, debug, diff, check, grade, bench, and the web page and DAP
// server) shows the very values the draw computed. It also spells the
// commands that open an invocation again. May include tools/scene/, runtime/,
// frontend/ and interp/; nothing below tools/ knows about it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "runtime/pipeline/pixel_history.h"
#include "runtime/pipeline/primitive_assembly.h"
#include "runtime/pipeline/render.h"
#include "runtime/pipeline/vertex_stage.h"
#include "tools/scene/scene_input.h"

namespace glint {

// A pixel as users read and type it: image coordinates, origin at the top
// left, y growing downwards, as in the PNG.
struct ImagePixel {
  int x = 0, y = 0;
};

// GL ES 2.0 §2.12: window coordinates put row 0 at the bottom of the image.
// These are the only conversions between the two, in either direction.
inline int window_row(int image_row, int height) { return height - 1 - image_row; }
inline int image_row(int window_row, int height) { return height - 1 - window_row; }

// Parses "X,Y" (whole numbers) for the option spelled `option` (e.g.
// "--pixel"). Throws UsageError unless it names a pixel of the scene's image.
ImagePixel parse_image_pixel(const std::string& text, const SceneOptions& scene, const std::string& option);

// "(x, y)", as every message names a pixel.
std::string pixel_text(ImagePixel pixel);

// A mesh by name or index; "" picks the first one with a vertex shader and
// geometry. Throws UsageError listing the meshes when none matches.
size_t choose_mesh(const LoadedScene& loaded, const std::string& name_or_index);

// Every fragment that touched one pixel while the whole frame was drawn, in
// draw order, and the frame itself.
struct PixelFragments {
  ImagePixel pixel;
  RenderResult render;                    // the probed draw: frame, warnings, error
  std::vector<ProbedFragment> fragments;  // in draw order (depth-failed and discarded ones too)
  int visible = -1;                       // the fragment the image shows; -1: the background
  // The fragment a tool opens when the user names no layer: the one shown,
  // or the last attempt when none was written; -1 when no fragment covers it.
  int default_layer() const;
  // `layer`, or default_layer() when it is negative. Throws UsageError when
  // the pixel has no such fragment, naming the layers it has.
  int choose_layer(int layer) const;
};

// Draws the frame with a pixel probe at `pixel`.
PixelFragments probe_pixel(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel);
// The same with the caller's render options (threads, float model), as bench times it.
PixelFragments probe_pixel(const LoadedScene& loaded, RenderOptions options, ImagePixel pixel);
// The fragments at `pixel` as the rasterizer hands them to the fragment
// shader, for a draw that stopped at the step budget before reaching them:
// every fragment shader is replaced by one of the same registers that runs
// nothing (and may discard when the shader may, so early depth tests are
// the same), so each fragment's start state is the one the draw would have
// given it. Which fragment the image would show is not known from this.
PixelFragments probe_pixel_unshaded(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel);

// The layer of the fragment of `triangle` of `mesh` at `pixel` (a triangle
// covers a pixel once), or -1 when it did not reach the pixel.
int layer_of_triangle(const PixelFragments& pixel, size_t mesh, uint32_t triangle);

// One fragment's 2×2 quad, loaded with the very state the draw started it
// from, ready to run again with all four lanes, helpers included, so that
// derivatives pair the same neighbours. An observer that reads the start
// state when made (a TraceRecorder) is made on executor() before run().
class FragmentReplay {
 public:
  FragmentReplay(const ProbedFragment& fragment, const Program& program);
  Executor& executor() { return executor_; }
  // Runs the quad with the draw's options, or `execution` (another float
  // model) when not null. Returns the executor's error (step budget).
  ExecutionError run(ExecutionObserver* observer, const ExecutionOptions* execution = nullptr);

 private:
  const ProbedFragment& fragment_;
  Executor executor_;
};

// The vertex stage's inputs and results for one mesh, as the draw computed them.
struct MeshVertices {
  size_t mesh = 0;
  std::vector<UniformAssignment> uniforms;
  VaryingLayout layout;
  ShadedVertices shaded;
  ExecutionError error;  // set when a batch stopped early (step budget)
};

// Shades every vertex of `mesh` the draw uses, with the draw's options,
// carrying the varyings `layout` names (link_varyings when null, so only
// those the fragment shader reads). Throws UsageError for a mesh that is
// not drawn.
MeshVertices shade_mesh_vertices(const LoadedScene& loaded, size_t mesh, const RenderOptions& options,
                                 const VaryingLayout* layout = nullptr);

// The batch one vertex was shaded in, as the vertex stage formed it.
struct VertexBatch {
  std::vector<uint32_t> vertex_of_slot;  // shaded slot -> geometry vertex
  uint32_t first = 0;                    // first slot of the batch
  int count = 0;                         // lanes in the batch
  int lane = 0;                          // the vertex's lane
};

// Throws UsageError when the vertex is outside the mesh or no primitive uses it.
VertexBatch vertex_batch(const LoadedScene& loaded, const MeshVertices& vertices, uint32_t vertex);

// One vertex as the draw shaded it: its mesh's vertex results, its batch,
// and the options the draw ran with.
struct VertexInvocation {
  RenderOptions options;
  MeshVertices vertices;
  VertexBatch batch;
};

// Throws ShaderFailure when the vertex stage stops (step budget), unless
// `even_if_stopped` (the debugger replays such a vertex; vertices.error
// says why the stage stopped), and UsageError when the mesh is not drawn or
// the vertex is not used.
VertexInvocation find_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh, uint32_t vertex,
                             bool even_if_stopped = false);

// The batch of one vertex, loaded with the draw's uniforms and attributes,
// ready to run again as FragmentReplay is.
class VertexReplay {
 public:
  VertexReplay(const LoadedScene& loaded, const MeshVertices& vertices, const VertexBatch& batch);
  Executor& executor() { return executor_; }
  ExecutionError run(ExecutionObserver* observer, const ExecutionOptions& execution);

 private:
  int count_;
  Executor executor_;
};

// The material's two shaders for `program`, for listing the student's lines.
std::vector<const ShaderSource*> sources_of(const LoadedScene& loaded, const Program* program);

// One lane's registers as an executor left them.
std::vector<Scalar> lane_registers(const Executor& executor, int lane);

// Every scene option, defaults too, spelled for a command line, so that a
// printed command draws the very same frame: "SCENE --size 500x500 --frame 0".
std::string scene_arguments(const SceneOptions& scene);

// The command that opens the fragment at `pixel` (its `layer`-th when
// layer >= 0) in the debugger, or the vertex in trace.
std::string debug_pixel_command(const SceneOptions& scene, ImagePixel pixel, int layer = -1);
std::string debug_vertex_command(const SceneOptions& scene, uint32_t vertex, size_t mesh);
std::string trace_vertex_command(const SceneOptions& scene, uint32_t vertex, size_t mesh);

// `--vertex N` picks a vertex where `--vertex FILE` replaces the shaders:
// when scene.vertex_override is a whole number and no such file exists, it
// is moved into `vertex_index`. Throws UsageError when both name a vertex.
void take_vertex_number(SceneOptions& scene, int& vertex_index);

}  // namespace glint
