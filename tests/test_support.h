// What several test files need: a shader pair compiled from strings (a real
// Program from glslang rather than one built by hand), its diagnostics, and
// a frame's coverage.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "frontend/frontend.h"
#include "runtime/framebuffer.h"

namespace glint::testing_support {

// "test.vert" and "test.frag", compiled as one material; `raw` leaves out
// three.js's prelude (a RawShaderMaterial).
inline CompiledPair compile_sources(const std::string& vertex, const std::string& fragment, bool raw,
                                    uint32_t first_line = 1) {
  ShaderPair pair;
  pair.vertex.file = "test.vert";
  pair.vertex.text = vertex;
  pair.vertex.first_line = first_line;
  pair.fragment.file = "test.frag";
  pair.fragment.text = fragment;
  pair.fragment.first_line = first_line;
  MaterialOptions options;
  options.raw = raw;
  return compile_pair(pair, options);
}

// Every diagnostic, one per line.
inline std::string diagnostics_text(const CompiledPair& compiled) {
  std::string text;
  for (const Diagnostic& diagnostic : compiled.diagnostics) text += format_diagnostic(diagnostic) + "\n";
  return text;
}

// Pixels any fragment was written to.
inline int covered_count(const Framebuffer& frame) {
  return static_cast<int>(std::count(frame.covered.begin(), frame.covered.end(), uint8_t{1}));
}

}  // namespace glint::testing_support
