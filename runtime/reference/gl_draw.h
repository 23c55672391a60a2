// The backend-neutral half of a reference driver: draws a ReferenceScene
// with whatever GL context is current, in the state three.js r92 sets.
#pragma once

#include <string>
#include <vector>

#include "runtime/reference/gl_functions.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

// Throws ReferenceError for input GL must never see (null pointers, sizes out
// of range, short attribute arrays, indices past vertex_count): Mesa does not
// bounds-check vertex fetches, so these would read stray memory.
void validate_reference_scene(const ReferenceScene& scene);

// The text handed to GL: "#version 100\n" + source, unless the source already
// starts with a #version line. A compat-profile desktop context then compiles
// it as GLSL ES 1.00 (Mesa's ARB_ES2_compatibility).
std::string versioned_source(const std::string& source);

// Draws into the current context's default framebuffer, which must be
// scene.width × scene.height with RGBA8 colour, depth and 8-bit stencil.
// Validates first. Throws ReferenceError.
ReferenceFrame draw_reference_scene(const GlFunctions& gl, const ReferenceScene& scene);

// Draws as an application does: compiles, links and uploads once, draws one
// untimed frame, then times `frames` frames of clear, draw calls and
// glFinish, with no capture, no stencil marking and no read-back inside.
// Reads the last frame back after the timing. Throws ReferenceError.
ApplicationFrames time_application_frames(const GlFunctions& gl, const ReferenceScene& scene, int frames);

// RGBA float pixels read back from GL, whose rows run bottom-up, in image
// order (rows top-down).
std::vector<float> float_rows_top_down(const float* bottom_up, int width, int height);

}  // namespace glint
