// What a draw counts as it goes, so that tests and --explain can see what
// was pruned; each stage adds to it.
#pragma once

#include <cstdint>

namespace glint {

// Counters of the work a frame did, so tests can see what was pruned.
struct RenderStatistics {
  uint64_t vertices_shaded = 0;
  uint64_t triangles_in = 0, triangles_culled = 0, triangles_clipped = 0;
  uint64_t fragments_shaded = 0;     // non-helper fragment invocations
  uint64_t helper_invocations = 0;
  uint64_t fragments_discarded = 0;
  uint64_t fragments_depth_failed = 0;
  uint64_t varying_components_interpolated = 0;
  // Fragments not discarded whose colour output holds NaN or ±Inf (before
  // the depth test), which the framebuffer stores clamped, NaN as 0.
  uint64_t fragments_non_finite_colour = 0;
};

}  // namespace glint
