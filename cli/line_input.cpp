// GNU readline on a terminal, std::getline elsewhere.
#include "cli/line_input.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <readline/history.h>
#include <readline/readline.h>
#include <unistd.h>

namespace glint {

LineInput::LineInput() : interactive_(isatty(STDIN_FILENO) != 0 && isatty(STDOUT_FILENO) != 0) {}

std::optional<std::string> LineInput::read(const std::string& prompt) {
  if (!interactive_) {
    std::string line;
    if (!std::getline(std::cin, line)) return std::nullopt;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  }
  std::cout.flush();
  char* text = readline(prompt.c_str());
  if (text == nullptr) return std::nullopt;
  std::string line = text;
  std::free(text);
  // As gdb's history: every non-empty line, so Up brings back what was typed.
  if (!line.empty()) add_history(line.c_str());
  return line;
}

}  // namespace glint
