// The viewport transform, as llvmpipe computes it.
#include "runtime/pipeline/viewport.h"

#include <cmath>

#include "runtime/pipeline/clipper.h"

namespace glint {

namespace {

[[gnu::always_inline]] inline WindowVertex window_of(const glm::vec4& clip, float half_width, float half_height,
                                                     bool fused) {
  const float inverse_w = 1.0f / clip.w;
  const float x = clip.x * inverse_w;
  const float y = clip.y * inverse_w;
  const float z = clip.z * inverse_w;
  WindowVertex window;
  // Mesa flips y for window-system framebuffers: scale -H/2, translate H/2.
  if (fused) {
    window.x = std::fma(x, half_width, half_width);
    window.y = std::fma(y, -half_height, half_height);
    window.z = std::fma(z, 0.5f, 0.5f);
  } else {
    window.x = x * half_width + half_width;
    window.y = y * -half_height + half_height;
    window.z = z * 0.5f + 0.5f;
  }
  window.inverse_w = inverse_w;
  return window;
}

}  // namespace

// The x86-64-v3 clones fuse with one instruction (vfmadd) instead of a
// libm call, with the same results.
__attribute__((target_clones("arch=x86-64-v3", "default")))
WindowVertex Viewport::to_window(const glm::vec4& clip, bool fused) const {
  return window_of(clip, 0.5f * static_cast<float>(width), 0.5f * static_cast<float>(height), fused);
}

__attribute__((target_clones("arch=x86-64-v3", "default")))
void Viewport::project(const glm::vec4* positions, const float* varyings, uint32_t components, size_t count,
                       uint8_t* clip_codes, WindowVertex* windows) const {
  const float half_width = 0.5f * static_cast<float>(width);
  const float half_height = 0.5f * static_cast<float>(height);
  for (size_t v = 0; v < count; ++v) {
    clip_codes[v] = static_cast<uint8_t>(clip_outcode(positions[v]));
    windows[v] = window_of(positions[v], half_width, half_height, true);
    windows[v].varyings = varyings + v * components;
  }
}

}  // namespace glint
