// Vertex stage: runs the vertex Program over a Geometry's vertices in
// batches of kBatchLanes, and keeps gl_Position and the varyings the
// fragment Program reads.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "interp/executor.h"
#include "interp/program.h"
#include "interp/kept_list.h"
#include "runtime/observer.h"
#include "runtime/pipeline/viewport.h"
#include "runtime/scene.h"
#include "runtime/threejs/uniforms.h"

namespace glint {

// One varying that crosses from the vertex to the fragment Program.
struct VaryingLink {
  std::string name;
  uint32_t vertex_register = kNoRegister;    // first register in the vertex Program; kNoRegister: never written
  uint32_t fragment_register = kNoRegister;  // first register in the fragment Program
  uint32_t components = 0;                   // float registers carried
  uint32_t offset = 0;                       // where its components start in a vertex's varying block
};

// The varyings carried per vertex: only those the fragment Program reads.
struct VaryingLayout {
  std::vector<VaryingLink> links;
  uint32_t components = 0;  // floats per vertex
};

// Loads the attributes of vertices[first .. first+count) into lanes 0..count-1
// exactly as the vertex stage binds them (defaults, matrix columns), for
// running one batch outside render(): glint trace and glint debug.
void load_vertex_attributes(const Program& vertex, const Geometry& geometry, const std::vector<uint32_t>& vertices,
                            uint32_t first, int count, Executor& executor);

// Matches the fragment Program's read varyings to the vertex Program's by
// name. A varying the vertex Program never writes reads 0, with a warning.
VaryingLayout link_varyings(const Program& vertex, const Program& fragment, std::vector<std::string>& warnings);

// Every varying the vertex Program writes, read by a fragment Program or
// not: what a driver's transform feedback captures. Only vertex_register,
// components and offset are set.
VaryingLayout vertex_output_layout(const Program& vertex);

// Marks a vertex the draw does not use.
constexpr uint32_t kNotShaded = 0xffffffffu;

// The vertex stage's results, indexed by shaded slot.
struct ShadedVertices {
  std::vector<glm::vec4> positions;  // gl_Position (clip space)
  std::vector<float> varyings;       // layout.components floats per slot
  uint32_t components = 0;
  std::vector<uint32_t> slot_of_vertex;  // geometry vertex -> slot, or kNotShaded
  // Per slot, from a stage that projects (VertexStage::project_to), else
  // empty: the planes gl_Position lies outside of, and its window position.
  // A window's varyings point into `varyings`: a copy of these vertices
  // must be projected again, or its windows read the original's.
  std::vector<uint8_t> clip_codes;
  std::vector<WindowVertex> windows;

  const float* varyings_of(uint32_t slot) const { return varyings.data() + static_cast<size_t>(slot) * components; }
  // The slot of geometry vertex `vertex`; kNotShaded for one not shaded or past the geometry.
  uint32_t slot_of(uint32_t vertex) const { return vertex < slot_of_vertex.size() ? slot_of_vertex[vertex] : kNotShaded; }
};

class WorkerPool;  // runtime/worker_pool.h
// Where one attribute register of the Program reads from.
struct AttributeBinding {
  uint32_t reg = kNoRegister;
  const VertexAttribute* source = nullptr;  // nullptr: constant default
  int component = 0;                        // component within the source item
  float constant = 0.0f;                    // value when the source lacks the component
};

// The numberings of non-indexed geometries' distinct vertices, kept for
// the vertex stages that share them. A numbering depends on the geometry
// and on which attribute components are bound, not on the program or its
// registers: a renderer's program pairs share theirs, and glint grade draws
// a dozen pairs on the same six scenes, each with its own copy of the knot.
// The last kKept are kept, each for as long as its geometry and bindings
// stay the same; older ones give way beyond kKeptEntries entries (vertex
// numbers and attribute values, 16 MB), so big geometries keep only the
// newest.
class VertexNumberings {
 public:
  struct Numbering {
    std::vector<uint32_t> vertices;  // slot -> geometry vertex
    std::vector<uint32_t> slots;     // geometry vertex -> slot
    // What binding b gives slot s, at [b * vertices.size() + s]: the
    // distinct vertices' attributes side by side, so that a batch reads
    // them in a line instead of picking them out of the whole geometry.
    std::vector<float> attribute_values;
    // The values binding `binding` gives the slots from `first` on.
    const float* values_of(size_t binding, size_t first) const {
      return attribute_values.data() + binding * vertices.size() + first;
    }
  };
  // One vertex per distinct set of the bound attributes' bits, in vertex
  // order; made when none is kept for this geometry and these bindings.
  const Numbering& of(const Geometry& geometry, const std::vector<AttributeBinding>& bindings);

 private:
  static constexpr size_t kKept = 32;
  static constexpr size_t kKeptEntries = size_t{1} << 22;
  // What a numbering holds for: the geometry (by its serial too: another
  // may be built where it was, even on its storage), its attribute storage
  // and the bindings' sources, components and defaults.
  struct Key {
    const Geometry* geometry = nullptr;
    uint64_t serial = 0;
    uint32_t vertex_count = 0;
    std::vector<AttributeBinding> bindings;
    std::vector<const float*> storage;
    bool operator==(const Key& other) const;
  };
  static Numbering number(const Geometry& geometry, const std::vector<AttributeBinding>& bindings);
  KeptList<Key, Numbering> kept_{kKept};
};

// Shades every vertex the geometry's triangles use, each once. Attributes
// bind by name; one the geometry lacks reads (0,0,0,1), with a warning.
// run() returns the executor's error when a batch stops early (step budget).
// Batches are shaded on the pool's workers (one when observed); the results
// are the same for any count. The executors, vertex list and attribute
// bindings are kept between runs, so a frame after the first allocates only
// when the geometry grows.
class VertexStage {
 public:
  // `pool` may be null (one thread); `numberings` may be null (the stage
  // keeps its own). Both must outlive the stage.
  VertexStage(const Program& vertex, WorkerPool* pool, VertexNumberings* numberings = nullptr);
  ~VertexStage();

  // Runs after each batch the viewport transform llvmpipe's vertex shader
  // code ends with, into ShadedVertices::clip_codes and windows.
  void project_to(const Viewport& viewport) { viewport_ = viewport; }

  ExecutionError run(const Geometry& geometry, const std::vector<UniformAssignment>& uniforms,
                     const VaryingLayout& layout, const ExecutionOptions& options, ShadedVertices& shaded,
                     std::vector<std::string>& warnings, RenderObserver* observer = nullptr, size_t mesh = 0);

 private:
  void shade(size_t worker, size_t workers, const std::vector<UniformAssignment>& uniforms,
             const VaryingLayout& layout, const ExecutionOptions& options, ShadedVertices& shaded,
             RenderObserver* observer, size_t mesh);

  // Both fill vertices_ (slot -> geometry vertex) and `slot_of_vertex`.
  // Non-indexed geometry: one vertex per distinct set of attribute values.
  void number_distinct_vertices(const Geometry& geometry, std::vector<uint32_t>& slot_of_vertex);
  // Indexed geometry, or any geometry under an observer: every vertex used.
  void number_used_vertices(const Geometry& geometry, std::vector<uint32_t>& slot_of_vertex,
                            std::vector<std::string>& warnings);

  const Program& program_;
  WorkerPool* pool_;
  std::optional<Viewport> viewport_;
  std::vector<std::unique_ptr<Executor>> executors_;  // one per worker, made on first use
  std::vector<uint32_t> vertices_;                     // slot -> geometry vertex
  std::vector<AttributeBinding> bindings_;
  // The numbering of this run's distinct vertices, whose attribute values
  // the batches read; null when vertices_ is every used vertex.
  const VertexNumberings::Numbering* distinct_ = nullptr;
  std::vector<ExecutionError> errors_;
  std::vector<size_t> failed_batch_;
  VertexNumberings own_numberings_;
  VertexNumberings* numberings_;  // the renderer's, or own_numberings_
};

// One run of a VertexStage with its own threads, for callers that shade once.
ExecutionError run_vertex_stage(const Program& vertex, const Geometry& geometry,
                                const std::vector<UniformAssignment>& uniforms, const VaryingLayout& layout,
                                const ExecutionOptions& options, ShadedVertices& shaded,
                                std::vector<std::string>& warnings, RenderObserver* observer = nullptr,
                                size_t mesh = 0, int threads = 1);

}  // namespace glint
