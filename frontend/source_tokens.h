// The code of a shader's text as tokens, for the rewrites that work on the
// student's own text (probes, the grader's renamed main): what is inside a
// comment or on a preprocessor line is no code.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace glint {

// Which bytes are code: not inside a comment, not on a preprocessor line.
std::vector<bool> code_mask(const std::string& text);

// One token of the code, the bytes [start, end) of the text.
struct SourceToken {
  size_t start = 0, end = 0;
};

// Identifiers, numbers and single punctuation characters of the code, in order.
std::vector<SourceToken> code_tokens(const std::string& text);

}  // namespace glint
