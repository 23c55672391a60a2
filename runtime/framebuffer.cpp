#include "runtime/framebuffer.h"

namespace glint {

std::vector<uint8_t> Framebuffer::rgba8() const {
  std::vector<uint8_t> bytes(color.size());
  for (std::size_t i = 0; i < color.size(); ++i) bytes[i] = unorm8(color[i]);
  return bytes;
}

}  // namespace glint
