// Line setup as llvmpipe's lp_setup_line.c does it for aliased lines one
// pixel wide: a line is a parallelogram with four edge functions,
// rasterized as triangles are.
#pragma once

#include <cstdint>

#include "interp/program.h"
#include "runtime/pipeline/rasterizer.h"
#include "runtime/pipeline/triangle_setup.h"

namespace glint {

// Sets up the one-pixel-wide line from v1 to v2 with llvmpipe's diamond-exit
// rule; varyings are interpolated perspective-correctly along it. Returns
// false for a zero-length line or one that covers no pixel.
bool setup_line(const WindowVertex& v1, const WindowVertex& v2, int width, int height,
                uint32_t varying_components, SetupPrimitive& line);

}  // namespace glint
