// The text three.js r92 puts in front of a ShaderMaterial's shaders.
#pragma once

#include <string>

#include "frontend/frontend.h"
#include "interp/program.h"

namespace glint {

// The prelude for one stage: the same names, macros and functions r92's
// WebGLProgram declares for a ShaderMaterial (precision, SHADER_NAME, the
// matrices and cameraPosition, position/normal/uv, tone mapping, encodings).
// Written for glint, not copied. "" when options.raw (RawShaderMaterial).
// It is handed to glslang as its own string, before the student's.
std::string prelude_text(Stage stage, const MaterialOptions& options);

}  // namespace glint
