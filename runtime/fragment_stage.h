// Fragment stage: interpolates the inputs of rasterized quads, runs the
// fragment Program on batches of 16 quads (64 lanes) and hands the covered,
// surviving fragments to the output merge.
#pragma once

#include <cstdint>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"
#include "runtime/output_merge.h"
#include "runtime/pixel_history.h"
#include "runtime/rasterizer.h"
#include "runtime/render.h"
#include "runtime/setup.h"
#include "runtime/uniforms.h"
#include "runtime/vertex_stage.h"

namespace glint {

constexpr int kQuadsPerBatch = kBatchLanes / 4;

// True when the program contains `discard`.
bool program_discards(const Program& fragment);

class FragmentStage : public QuadSink {
 public:
  FragmentStage(const Program& fragment, const VaryingLayout& layout, const std::vector<UniformAssignment>& uniforms,
                const ExecutionOptions& options, OutputMerge& merge, RenderStatistics& statistics, int width,
                int height);

  // The triangle whose quads follow; it need only live until the next call,
  // since each quad's inputs are interpolated as it arrives.
  // `source_triangle` is the geometry's triangle number, for a PixelProbe.
  void begin_triangle(const SetupTriangle& triangle, uint32_t source_triangle = 0) {
    triangle_ = &triangle;
    source_triangle_ = source_triangle;
  }
  // Fragments at the probe's pixel are recorded (glint trace); may be null.
  void set_probe(PixelProbe* probe) { probe_ = probe; }
  void quad(const Quad& quad) override;
  // Shades the quads still waiting. Returns the first error of the draw.
  const ExecutionError& flush();
  const ExecutionError& error() const { return error_; }

  // Whether depth is tested (and written) before shading. GLSL ES 1.00 has
  // no gl_FragDepth, so only `discard` can make the early result differ
  // from the late one.
  bool early_depth() const { return early_depth_; }

 private:
  struct PendingQuad {
    Quad quad;
    float depth[4];
    int probe_record = -1;  // index in probe_'s fragments, or -1
  };

  const Program& program_;
  const VaryingLayout& layout_;
  ExecutionOptions options_;
  OutputMerge& merge_;
  RenderStatistics& statistics_;
  int width_, height_;
  Executor executor_;
  bool early_depth_ = false;
  uint32_t color_register_ = kNoRegister;  // gl_FragColor, else gl_FragData[0]
  const SetupTriangle* triangle_ = nullptr;
  uint32_t source_triangle_ = 0;
  PixelProbe* probe_ = nullptr;
  PendingQuad pending_[kQuadsPerBatch];
  int pending_count_ = 0;
  ExecutionError error_;
};

}  // namespace glint
