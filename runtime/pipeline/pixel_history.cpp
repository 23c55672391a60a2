// Pixel history: the fragment stage's record of one pixel.
#include "runtime/pipeline/pixel_history.h"

#include <cstring>

namespace glint {

int PixelProbe::begin_fragment(const Quad& quad, uint32_t triangle, const float depth[4], bool early_depth) {
  for (int lane = 0; lane < 4; ++lane) {
    if (quad_lane_x(quad, lane) != x_ || quad_lane_y(quad, lane) != y_) continue;
    if ((quad.coverage & (1u << lane)) == 0) return -1;  // a helper here is no fragment of this pixel
    ProbedFragment fragment;
    fragment.mesh = mesh_;
    fragment.triangle = triangle;
    fragment.quad = quad;
    fragment.lane = lane;
    fragment.depth = depth[lane];
    fragment.early_depth = early_depth;
    fragment.depth_passed = true;
    fragments_.push_back(std::move(fragment));
    return static_cast<int>(fragments_.size() - 1);
  }
  return -1;
}

void PixelProbe::built_in_inputs(int record, const float frag_coord[4][4], bool front_facing) {
  ProbedFragment& fragment = fragments_[static_cast<size_t>(record)];
  std::memcpy(fragment.frag_coord, frag_coord, sizeof fragment.frag_coord);
  fragment.front_facing = front_facing;
}

void PixelProbe::depth_tested(int record, bool passed) {
  fragments_[static_cast<size_t>(record)].depth_passed = passed;
}

void PixelProbe::capture_start(int record, const Executor& executor, int first_slot, uint8_t coverage,
                               const ExecutionOptions& execution) {
  ProbedFragment& fragment = fragments_[static_cast<size_t>(record)];
  fragment.quad.coverage = coverage;
  fragment.execution = execution;
  const uint32_t registers = executor.program().register_count();
  fragment.start_registers.resize(static_cast<size_t>(registers) * 4);
  for (uint32_t reg = 0; reg < registers; ++reg) {
    for (int lane = 0; lane < 4; ++lane) {
      fragment.start_registers[static_cast<size_t>(reg) * 4 + lane] = executor.lanes(reg)[first_slot + lane];
    }
  }
}

void PixelProbe::shaded(int record, const Executor& executor, int first_slot, uint32_t color_register) {
  ProbedFragment& fragment = fragments_[static_cast<size_t>(record)];
  const int slot = first_slot + fragment.lane;
  fragment.shaded = true;
  fragment.discarded = ((executor.discarded() >> slot) & 1u) != 0;
  if (color_register != kNoRegister) {
    for (int c = 0; c < 4; ++c) fragment.color[c] = executor.lanes(color_register + c)[slot].f;
  }
}

int PixelProbe::visible() const {
  for (size_t i = fragments_.size(); i > 0; --i) {
    if (fragments_[i - 1].written) return static_cast<int>(i - 1);
  }
  return -1;
}

void load_probed_quad(const ProbedFragment& fragment, Executor& executor) {
  const uint32_t registers = executor.program().register_count();
  if (fragment.start_registers.size() != static_cast<size_t>(registers) * 4) return;
  for (uint32_t reg = 0; reg < registers; ++reg) {
    for (int lane = 0; lane < 4; ++lane) {
      executor.lanes(reg)[lane] = fragment.start_registers[static_cast<size_t>(reg) * 4 + lane];
    }
  }
}

}  // namespace glint
