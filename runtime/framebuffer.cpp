#include "runtime/framebuffer.h"

#include <cmath>

namespace glint {

std::vector<uint8_t> Framebuffer::rgba8() const {
  std::vector<uint8_t> bytes(color.size());
  for (size_t i = 0; i < color.size(); ++i) {
    // GL ES 2.0 §2.1.2: a float becomes UNORM8 as round(clamp(c, 0, 1) * 255).
    const float value = color[i] >= 0.0f ? (color[i] <= 1.0f ? color[i] : 1.0f) : 0.0f;
    bytes[i] = static_cast<uint8_t>(std::nearbyint(value * 255.0f));
  }
  return bytes;
}

}  // namespace glint
