// The debugger's reading of an expression's text before glslang sees it.
#pragma once

#include <string>
#include <vector>

namespace glint {

// The identifiers of an expression that are not fields or swizzles (after a '.').
std::vector<std::string> expression_names(const std::string& expression);

}  // namespace glint
