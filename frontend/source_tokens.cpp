#include "frontend/source_tokens.h"

#include <cctype>

namespace glint {

namespace {

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

}  // namespace

std::vector<bool> code_mask(const std::string& text) {
  std::vector<bool> code(text.size(), true);
  bool line_start = true;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      line_start = true;
      ++i;
      continue;
    }
    if (line_start && (c == ' ' || c == '\t' || c == '\r')) {
      ++i;
      continue;
    }
    if (line_start && c == '#') {
      // GLSL ES 1.00 §3.4: a directive runs to the end of its line (with continuations).
      while (i < text.size() && !(text[i] == '\n' && text[i - 1] != '\\')) code[i++] = false;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') code[i++] = false;
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const size_t end = text.find("*/", i + 2);
      const size_t stop = end == std::string::npos ? text.size() : end + 2;
      for (; i < stop; ++i)
        if (text[i] != '\n') code[i] = false;
      continue;
    }
    ++i;
  }
  return code;
}

std::vector<SourceToken> code_tokens(const std::string& text) {
  const std::vector<bool> code = code_mask(text);
  std::vector<SourceToken> tokens;
  size_t i = 0;
  while (i < text.size()) {
    if (!code[i] || std::isspace(static_cast<unsigned char>(text[i])) != 0) {
      ++i;
      continue;
    }
    SourceToken token{i, i + 1};
    if (is_identifier_char(text[i]))
      while (token.end < text.size() && code[token.end] && is_identifier_char(text[token.end])) ++token.end;
    tokens.push_back(token);
    i = token.end;
  }
  return tokens;
}

}  // namespace glint
