// Fragment stage: interpolates the inputs of rasterized quads, runs the
// fragment Program on batches of 16 quads (64 lanes) and hands the covered,
// surviving fragments to the output merge.
#pragma once

#include <cmath>

#include <cstdint>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"
#include "runtime/pipeline/output_merge.h"
#include "runtime/pipeline/pixel_history.h"
#include "runtime/pipeline/rasterizer.h"
#include "runtime/observer.h"
#include "runtime/pipeline/statistics.h"
#include "runtime/pipeline/triangle_setup.h"
#include "runtime/threejs/uniforms.h"
#include "runtime/pipeline/vertex_stage.h"

namespace glint {

constexpr int kQuadsPerBatch = kBatchLanes / 4;

// True when the program contains `discard`.
bool program_discards(const Program& fragment);

// True when a lane's result can depend on its quad neighbours: derivatives,
// and texture lookups, whose implicit level of detail is a derivative.
bool program_reads_neighbours(const Program& fragment);

// Aligned to a cache line, since the stages of concurrent bands sit side by side.
class alignas(64) FragmentStage : public QuadSink {
 public:
  FragmentStage(const Program& fragment, const VaryingLayout& layout, const std::vector<UniformAssignment>& uniforms,
                const ExecutionOptions& options, OutputMerge& merge, RenderStatistics& statistics, int width,
                int height);

  // Starts another draw with the same program, layout, merge and
  // statistics (a later frame): new uniform values and options, and no
  // probe, observer, pending quads or error.
  void begin_draw(const std::vector<UniformAssignment>& uniforms, const ExecutionOptions& options);

  // The triangle whose quads or rows follow. `source_triangle` is the
  // geometry's triangle number, for a PixelProbe. Packed pixels are
  // interpolated when their batch fills, so their triangle's planes are
  // copied unless `outlives_batch` says it stays in place until flush().
  void begin_triangle(const SetupTriangle& triangle, uint32_t source_triangle = 0, bool outlives_batch = false);
  // Fragments at the probe's pixel are recorded (glint trace); may be null.
  void set_probe(PixelProbe* probe) { probe_ = probe; }
  // Every batch is shown to `observer` (glint check); may be null.
  void set_observer(RenderObserver* observer, size_t mesh) {
    observer_ = observer;
    mesh_ = mesh;
  }
  void quad(const Quad& quad) override;
  // Packed pixels need no quads: the rasterizer hands over whole rows.
  bool takes_spans() const override { return packs_pixels(); }
  void span(int row, int first_column, int last_column) override;
  // Shades the quads still waiting. Returns the first error of the draw.
  const ExecutionError& flush();
  const ExecutionError& error() const { return error_; }

  // Whether depth is tested (and written) before shading. GLSL ES 1.00 has
  // no gl_FragDepth, so only `discard` can make the early result differ
  // from the late one.
  bool early_depth() const { return early_depth_; }

  // Whether only covered pixels run, packed 64 to a batch with no helpers:
  // when no lane reads a neighbour, a helper's work is never used. A probe
  // or observer sees the quad layout instead.
  bool packs_pixels() const {
    return packable_ && probe_ == nullptr && (observer_ == nullptr || observer_->takes_packed_pixels());
  }

 private:
  void packed_quad(const Quad& quad);
  void packed_span(int row, int first_column, int last_column);
  // packed_span with the early depth test eight pixels at a time, for CPUs with AVX2 and FMA.
  void packed_span_avx2(int row, int first_column, int last_column);
  // Writes gl_FragCoord, gl_FrontFacing and the varyings of pixel (x, y) into `slot`.
  void load_inputs(int slot, int x, int y);
  // Interpolates the inputs of the packed pixels from run_start_ on, all of
  // run_triangle_, one component at a time across the run, so the loops vectorize.
  void interpolate_run();
  void flush_pixels();
  // 1 when the colour output of `slot` holds NaN or ±Inf, for RenderStatistics.
  uint64_t non_finite_colour(int slot) const {
    bool finite = true;
    for (uint32_t c = 0; c < 4; ++c) finite = finite && std::isfinite(executor_.lanes(color_register_ + c)[slot].f);
    return finite ? 0 : 1;
  }

  struct PendingQuad {
    Quad quad;
    float depth[4];
    int probe_record = -1;  // index in probe_'s fragments, or -1
    uint32_t triangle = 0;  // the primitive's number in the geometry
  };

  const Program& program_;
  const VaryingLayout& layout_;
  ExecutionOptions options_;
  OutputMerge& merge_;
  RenderStatistics& statistics_;
  int width_, height_;
  Executor executor_;
  bool early_depth_ = false;
  bool discards_ = false;
  uint32_t color_register_ = kNoRegister;  // gl_FragColor, else gl_FragData[0]
  const SetupTriangle* triangle_ = nullptr;
  uint32_t source_triangle_ = 0;
  PixelProbe* probe_ = nullptr;
  RenderObserver* observer_ = nullptr;
  size_t mesh_ = 0;
  PendingQuad pending_[kQuadsPerBatch];
  int pending_count_ = 0;
  bool packable_ = false;
  // The packed batch: pixel `slot` of the batch is at lane `slot`.
  // Eight entries of room past the batch, for packed_span_avx2's whole-vector stores.
  alignas(64) int32_t pixel_x_[kBatchLanes + 8] = {};  // GL window coordinates
  alignas(64) int32_t pixel_y_[kBatchLanes + 8] = {};
  alignas(64) float pixel_depth_[kBatchLanes + 8] = {};  // clamped to the depth range
  int pending_pixel_count_ = 0;
  // The packed pixels from run_start_ on belong to run_triangle_ and are
  // not interpolated yet. A triangle that does not outlive the batch is
  // copied, since its setup may be reused before the run is interpolated.
  int run_start_ = 0;
  const SetupTriangle* run_triangle_ = nullptr;
  SetupTriangle run_copy_;
  ExecutionError error_;
};

}  // namespace glint
