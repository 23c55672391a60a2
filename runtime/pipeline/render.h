// runtime/pipeline/: the stages of a draw, one file each (vertex stage,
// clipper, triangle, line and point setup, rasterizer, fragment stage,
// output merge), and this header's Renderer, the one driver of them all:
// vertex stage → clipper → setup → rasterizer → fragment stage → output
// merge, into a Framebuffer. Includes interp/, runtime/'s root and threejs/.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"
#include "runtime/framebuffer.h"
#include "runtime/observer.h"
#include "runtime/pipeline/statistics.h"
#include "runtime/scene.h"

namespace glint {

// The programs a mesh is drawn with; both must outlive the render call.
struct MeshPrograms {
  const Program* vertex = nullptr;
  const Program* fragment = nullptr;
};

class PixelProbe;  // runtime/pipeline/pixel_history.h

struct RenderOptions {
  int width = 500, height = 500;
  ExecutionOptions execution;
  int threads = 1;
  PixelProbe* probe = nullptr;  // records the fragments of one pixel (glint trace); may be null
  RenderObserverFactory observers;  // glint check: watches every invocation; may be empty
  // Keep each pixel's float colour, which the tools that compare or fit
  // colours read; false keeps only the 8-bit image (Framebuffer::color8),
  // 9 bytes a pixel to clear and write instead of 21.
  bool float_color = true;
};

struct RenderResult {
  Framebuffer frame;
  RenderStatistics statistics;
  std::vector<std::string> warnings;  // e.g. "uniform 'shininess' is not set by the material; it reads 0"
  ExecutionError error;               // set when a shader stopped (step budget); the frame is then incomplete
};

class WorkerPool;          // runtime/worker_pool.h
class VertexNumberings;    // runtime/pipeline/vertex_stage.h
struct PixelRegion;        // runtime/rasterizer.h
struct Stripes;            // the framebuffer's stripes (render.cpp)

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
  // The observers of the draws from now on (glint grade probes some draws of one renderer).
  void set_observers(RenderObserverFactory observers);

 private:
  struct MeshDraw;
  MeshDraw& mesh_draw(size_t mesh, const MeshPrograms& programs);
  void size_frame();
  // Clears the whole frame unless a draw has cleared it stripe by stripe.
  void clear_frame();
  // Uniforms, link and texture warnings, and samplers, as both draws need them.
  void begin_mesh(MeshDraw& draw, const Mesh& mesh, const Camera& camera, ExecutionOptions& vertex_execution,
                  ExecutionOptions& fragment_execution);
  ExecutionError draw_triangles(const Mesh& mesh, size_t mesh_index, const Camera& camera,
                                const MeshPrograms& programs);
  ExecutionError draw_points_or_lines(const Mesh& mesh, size_t mesh_index, const Camera& camera,
                                      const MeshPrograms& programs);

  RenderOptions options_;
  std::unique_ptr<WorkerPool> pool_;
  // Shared by every pair's vertex stage: the numbering is the geometry's, not the program's.
  std::unique_ptr<VertexNumberings> vertex_numberings_;
  std::unique_ptr<Stripes> stripes_;  // the framebuffer's stripes, top to bottom
  size_t bands_ = 1;                   // threads rasterizing at once, each with its own fragment stage
  std::vector<std::vector<std::unique_ptr<MeshDraw>>> meshes_;  // per mesh, the program pairs drawn lately
  uint64_t draws_begun_ = 0;
  RenderResult result_;
  glm::vec3 background_{0.0f};
  bool clear_pending_ = false;  // this frame is not cleared yet
};

// One Renderer's one draw.
RenderResult render(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                    const RenderOptions& options);

}  // namespace glint
