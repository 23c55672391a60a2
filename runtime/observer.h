// The hook by which a tool watches every shader invocation of a draw
// (glint check's dynamic checks): the executor's observer plus the batch's
// identity, so a finding can name its pixel or vertex. Includes interp/ only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

#include "interp/executor.h"
#include "interp/program.h"

namespace glint {

// One batch of shader invocations, for a RenderObserver (glint check).
struct InvocationBatch {
  const Executor* executor = nullptr;
  Stage stage = Stage::Vertex;
  size_t mesh = 0;
  LaneMask real_lanes = 0;          // lanes that are invocations (not helpers, not padding)
  uint32_t vertex[kBatchLanes] = {};  // vertex stage: the geometry vertex of each lane
  int x[kBatchLanes] = {}, y[kBatchLanes] = {};  // fragment stage: the pixel (y = 0 the bottom row)
  uint32_t triangle[kBatchLanes] = {};  // fragment stage: the primitive's number in the geometry, as submitted
};

// Watches every shader run of a render; the executor's hooks plus the
// batch's identity, so a finding can name its pixel or vertex.
class RenderObserver : public ExecutionObserver {
 public:
  virtual void begin_batch(const InvocationBatch& batch) = 0;
  // `finished`: the real lanes whose outputs are used (not discarded).
  virtual void end_batch(const InvocationBatch& batch, LaneMask finished) = 0;
  // True for an observer that needs neither helper lanes nor each lane's
  // triangle: it may then see the batches of pixels packed from many quads
  // that a shader without derivatives is drawn in (`triangle` is then 0).
  virtual bool takes_packed_pixels() const { return false; }
};

// The observer of one mesh's stage in one band (band 0 for the vertex
// stage), owned by the caller; null means unobserved. Called before drawing.
using RenderObserverFactory = std::function<RenderObserver*(size_t mesh, Stage stage, size_t band)>;

}  // namespace glint
