// The functions a shader defines, as the frontend lists them, parsed once a
// process for each source: a submission's checks ask for the same few
// shaders' functions some thirty times, and each asking was a glslang parse.
#pragma once

#include "frontend/frontend.h"

namespace glint::grade {

// list_functions(source, stage, options), from the last listings made when
// one of them is of the same source (file, text and place), stage and options.
FunctionListing listed_functions(const ShaderSource& source, Stage stage, const MaterialOptions& options);

}  // namespace glint::grade
