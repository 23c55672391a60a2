// Draws a Scene with the interpreter: vertex stage → clipper → setup →
// rasterizer → fragment stage → output merge, into a Framebuffer.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"
#include "runtime/scene.h"

namespace glint {

// What a frame holds after drawing. Row 0 is the image's TOP row (as in a
// PNG); gl_FragCoord's y = 0 is the bottom row, as in GL.
struct Framebuffer {
  int width = 0, height = 0;
  std::vector<float> color;     // RGBA per pixel, the fragment's value clamped to [0,1], before 8-bit quantization
  std::vector<float> depth;     // window-space depth in [0,1], 1 = cleared
  std::vector<uint8_t> covered; // 1 where any fragment was written
  std::vector<uint8_t> rgba8() const;  // the image as 8-bit RGBA, top row first
};

// The programs a mesh is drawn with; both must outlive the render call.
struct MeshPrograms {
  const Program* vertex = nullptr;
  const Program* fragment = nullptr;
};

class PixelProbe;  // runtime/pixel_history.h

// One batch of shader invocations, for a RenderObserver (glint check).
struct InvocationBatch {
  const Executor* executor = nullptr;
  Stage stage = Stage::Vertex;
  size_t mesh = 0;
  LaneMask real_lanes = 0;          // lanes that are invocations (not helpers, not padding)
  uint32_t vertex[kBatchLanes] = {};  // vertex stage: the geometry vertex of each lane
  int x[kBatchLanes] = {}, y[kBatchLanes] = {};  // fragment stage: the pixel (y = 0 the bottom row)
};

// Watches every shader run of a render; the executor's hooks plus the
// batch's identity, so a finding can name its pixel or vertex.
class RenderObserver : public ExecutionObserver {
 public:
  virtual void begin_batch(const InvocationBatch& batch) = 0;
  // `finished`: the real lanes whose outputs are used (not discarded).
  virtual void end_batch(const InvocationBatch& batch, LaneMask finished) = 0;
};

// The observer of one mesh's stage in one band (band 0 for the vertex
// stage), owned by the caller; null means unobserved. Called before drawing.
using RenderObserverFactory = std::function<RenderObserver*(size_t mesh, Stage stage, size_t band)>;

struct RenderOptions {
  int width = 500, height = 500;
  ExecutionOptions execution;
  int threads = 1;
  PixelProbe* probe = nullptr;  // records the fragments of one pixel (glint trace); may be null
  RenderObserverFactory observers;  // glint check: watches every invocation; may be empty
};

// Counters of the work a frame did, so tests can see what was pruned.
struct RenderStatistics {
  uint64_t vertices_shaded = 0;
  uint64_t triangles_in = 0, triangles_culled = 0, triangles_clipped = 0;
  uint64_t fragments_shaded = 0;     // non-helper fragment invocations
  uint64_t helper_invocations = 0;
  uint64_t fragments_discarded = 0;
  uint64_t fragments_depth_failed = 0;
  uint64_t varying_components_interpolated = 0;
};

struct RenderResult {
  Framebuffer frame;
  RenderStatistics statistics;
  std::vector<std::string> warnings;  // e.g. "uniform 'shininess' is not set by the material; it reads 0"
  ExecutionError error;               // set when a shader stopped (step budget); the frame is then incomplete
};

// Largest width or height accepted; bigger sizes are refused before allocating.
constexpr int kMaxFramebufferSide = 16384;

class WorkerPool;          // runtime/worker_pool.h
struct PixelRegion;        // runtime/rasterizer.h

// Draws frame after frame into one framebuffer with the same threads, shader
// executors and vertex buffers, so that a frame after the first allocates
// no buffer (glint bench times this).
class Renderer {
 public:
  // Throws std::invalid_argument for a size outside 1..kMaxFramebufferSide.
  explicit Renderer(const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws every visible mesh of `scene` through `camera`; `programs[i]` are
  // the programs of `scene.meshes[i]`. The result stays valid until the next draw.
  const RenderResult& draw(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs);
  // The last draw's result, moved out; the next draw allocates again.
  RenderResult take_result();

 private:
  struct MeshDraw;
  MeshDraw& mesh_draw(size_t mesh, const MeshPrograms& programs);
  void size_frame();
  // Clears the whole frame unless a draw has cleared it stripe by stripe.
  void clear_frame();
  ExecutionError draw_triangles(const Mesh& mesh, size_t mesh_index, const Camera& camera,
                                const MeshPrograms& programs);

  RenderOptions options_;
  std::unique_ptr<WorkerPool> pool_;
  std::vector<PixelRegion> stripes_;  // the framebuffer's stripes, top to bottom
  size_t bands_ = 1;                  // threads rasterizing at once, each with its own fragment stage
  std::vector<std::unique_ptr<MeshDraw>> meshes_;
  RenderResult result_;
  glm::vec3 background_{0.0f};
  bool clear_pending_ = false;  // this frame is not cleared yet
};

// One Renderer's one draw.
RenderResult render(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                    const RenderOptions& options);

// Writes 8-bit RGBA to a PNG file; throws std::runtime_error with a one-line reason.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);
// Reads a PNG file as 8-bit RGBA; throws std::runtime_error with a one-line reason.
std::vector<uint8_t> read_png(const std::string& path, int& width, int& height);

}  // namespace glint
