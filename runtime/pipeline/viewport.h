// The viewport transform (GL ES 2.0 §2.12.1): clip space to window space,
// once per shaded vertex as llvmpipe's vertex shader epilogue does it, and
// again for each vertex the clipper makes.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace glint {

// A vertex after the viewport transform, in y-down window space.
struct WindowVertex {
  float x = 0, y = 0;     // y measured from the top of the framebuffer
  float z = 0;            // window depth, depth range [0, 1]
  float inverse_w = 1;    // 1 / w_clip
  const float* varyings = nullptr;
};

// The viewport covering the whole framebuffer, depth range [0, 1].
struct Viewport {
  int width = 1, height = 1;
  // x_w = (x_ndc + 1) W/2, y_w = (y_ndc + 1) H/2, z_w = (z_ndc + 1)/2, with y
  // then counted from the top. `fused` selects a multiply-add as llvmpipe's
  // vertex shader code emits (its clipper's C code does not fuse).
  WindowVertex to_window(const glm::vec4& clip, bool fused) const;

  // For each of `count` shaded vertices: the view-volume planes its
  // position lies outside of (clip_outcode) and its window position as
  // the vertex shader's code computes it (to_window, fused), pointing at
  // its `components` varyings.
  void project(const glm::vec4* positions, const float* varyings, uint32_t components, size_t count,
               uint8_t* clip_codes, WindowVertex* windows) const;
};

}  // namespace glint
