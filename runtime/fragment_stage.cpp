// Fragment stage: interpolation at pixel centres, batched shading.
#include "runtime/fragment_stage.h"

#include <algorithm>
#include <bit>

namespace glint {

bool program_discards(const Program& fragment) {
  return std::any_of(fragment.code.begin(), fragment.code.end(),
                     [](const Instruction& instruction) { return instruction.op == Op::Discard; });
}

FragmentStage::FragmentStage(const Program& fragment, const VaryingLayout& layout,
                             const std::vector<UniformAssignment>& uniforms, const ExecutionOptions& options,
                             OutputMerge& merge, RenderStatistics& statistics, int width, int height)
    : program_(fragment),
      layout_(layout),
      options_(options),
      merge_(merge),
      statistics_(statistics),
      width_(width),
      height_(height),
      executor_(fragment) {
  for (const UniformAssignment& uniform : uniforms) {
    if (uniform.reg != kNoRegister) executor_.broadcast(uniform.reg, uniform.value);
  }
  early_depth_ = merge.state().depth_test && !program_discards(fragment);
  color_register_ = fragment.builtins.frag_color != kNoRegister ? fragment.builtins.frag_color
                                                                 : fragment.builtins.frag_data;
  // Inputs nobody interpolates read 0 (gl_PointCoord has no meaning for triangles).
  if (fragment.builtins.point_coord != kNoRegister) {
    executor_.broadcast(fragment.builtins.point_coord, Scalar{0.0f});
    executor_.broadcast(fragment.builtins.point_coord + 1, Scalar{0.0f});
  }
}

void FragmentStage::quad(const Quad& quad) {
  if (error_.failed() || triangle_ == nullptr) return;
  const SetupTriangle& triangle = *triangle_;
  PendingQuad& pending = pending_[pending_count_];
  pending.quad = quad;

  int columns[4], rows[4];
  for (int lane = 0; lane < 4; ++lane) {
    columns[lane] = quad_lane_x(quad, lane);
    rows[lane] = height_ - 1 - quad_lane_y(quad, lane);
    // Depth is linear in window space; the test sees it clamped to the
    // depth range, as llvmpipe clamps fragment z to the viewport's.
    pending.depth[lane] = std::clamp(triangle.depth.at(columns[lane], rows[lane]), 0.0f, 1.0f);
  }

  pending.probe_record = probe_ ? probe_->begin_fragment(quad, source_triangle_, pending.depth, early_depth_) : -1;
  if (early_depth_) {
    for (int lane = 0; lane < 4; ++lane) {
      if ((pending.quad.coverage & (1u << lane)) == 0) continue;
      const int x = columns[lane], y = quad_lane_y(quad, lane);
      if (!merge_.depth_passes(x, y, pending.depth[lane])) {
        pending.quad.coverage &= static_cast<uint8_t>(~(1u << lane));
        ++statistics_.fragments_depth_failed;
        if (pending.probe_record >= 0 && (probe_->x() == x && probe_->y() == y)) {
          probe_->depth_tested(pending.probe_record, false);
        }
      } else {
        merge_.write_depth(x, y, pending.depth[lane]);
      }
    }
    // A quad hidden entirely is not shaded at all; partly hidden pixels
    // still run, as helpers, so derivatives keep their neighbours.
    if (pending.quad.coverage == 0) return;
  }

  const BuiltinRegisters& builtins = program_.builtins;
  const int base = pending_count_ * 4;
  for (int lane = 0; lane < 4; ++lane) {
    const int slot = base + lane;
    const int x = columns[lane], row = rows[lane];
    const float inverse_w = triangle.inverse_w.at(x, row);
    if (builtins.frag_coord != kNoRegister) {
      executor_.lanes(builtins.frag_coord)[slot].f = static_cast<float>(quad_lane_x(quad, lane)) + 0.5f;
      executor_.lanes(builtins.frag_coord + 1)[slot].f = static_cast<float>(quad_lane_y(quad, lane)) + 0.5f;
      executor_.lanes(builtins.frag_coord + 2)[slot].f = triangle.depth.at(x, row);
      executor_.lanes(builtins.frag_coord + 3)[slot].f = inverse_w;
    }
    if (builtins.front_facing != kNoRegister) {
      executor_.lanes(builtins.front_facing)[slot].i = triangle.front_facing ? 1 : 0;
    }
    const float w = 1.0f / inverse_w;
    for (const VaryingLink& link : layout_.links) {
      for (uint32_t c = 0; c < link.components; ++c) {
        executor_.lanes(link.fragment_register + c)[slot].f = triangle.varyings[link.offset + c].at(x, row) * w;
      }
    }
  }
  statistics_.varying_components_interpolated += 4ull * layout_.components;
  if (pending.probe_record >= 0) probe_->capture_start(pending.probe_record, executor_, base, pending.quad.coverage,
                                                       options_);

  ++pending_count_;
  if (pending_count_ == kQuadsPerBatch) flush();
}

const ExecutionError& FragmentStage::flush() {
  if (pending_count_ == 0 || error_.failed()) {
    pending_count_ = 0;
    return error_;
  }
  const int lane_count = pending_count_ * 4;
  const LaneMask present = lane_count == kBatchLanes ? ~LaneMask{0} : ((LaneMask{1} << lane_count) - 1);
  ExecutionError error = executor_.run(present, options_);
  if (error.failed()) {
    error_ = error;
    pending_count_ = 0;
    return error_;
  }
  const LaneMask discarded = executor_.discarded();
  for (int k = 0; k < pending_count_; ++k) {
    const PendingQuad& pending = pending_[k];
    const int covered = std::popcount(static_cast<unsigned>(pending.quad.coverage));
    statistics_.fragments_shaded += static_cast<uint64_t>(covered);
    statistics_.helper_invocations += static_cast<uint64_t>(4 - covered);
    for (int lane = 0; lane < 4; ++lane) {
      if ((pending.quad.coverage & (1u << lane)) == 0) continue;  // a helper: its outputs are ignored
      const int slot = k * 4 + lane;
      const bool probed = pending.probe_record >= 0 && lane == probe_->fragments()[pending.probe_record].lane;
      if (probed) probe_->shaded(pending.probe_record, executor_, k * 4, color_register_);
      if ((discarded >> slot) & 1u) {
        ++statistics_.fragments_discarded;
        continue;
      }
      const int x = quad_lane_x(pending.quad, lane), y = quad_lane_y(pending.quad, lane);
      if (!early_depth_) {
        if (!merge_.depth_passes(x, y, pending.depth[lane])) {
          ++statistics_.fragments_depth_failed;
          if (probed) probe_->depth_tested(pending.probe_record, false);
          continue;
        }
        merge_.write_depth(x, y, pending.depth[lane]);
      }
      float color[4] = {0.0f, 0.0f, 0.0f, 0.0f};
      if (color_register_ != kNoRegister) {
        for (int c = 0; c < 4; ++c) color[c] = executor_.lanes(color_register_ + c)[slot].f;
      }
      merge_.write_color(x, y, color);
      if (probed) probe_->written(pending.probe_record);
    }
  }
  pending_count_ = 0;
  return error_;
}

}  // namespace glint
