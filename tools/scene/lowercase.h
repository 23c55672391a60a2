// Text compared without regard to case: option values, file patterns,
// function names. ASCII only, as GLSL identifiers and the options are.
#pragma once

#include <cctype>
#include <string>

namespace glint {

inline std::string ascii_lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace glint
