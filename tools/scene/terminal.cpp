#include "tools/scene/terminal.h"

#include <cstdlib>
#include <iostream>

#include <unistd.h>

#include "frontend/hint_names.h"

namespace glint {

namespace {

// The colours GCC and Clang give each severity: bold red, magenta, cyan; the caret green.
constexpr const char* kReset = "\033[0m";
constexpr const char* kError = "\033[1;31m";
constexpr const char* kWarning = "\033[1;35m";
constexpr const char* kNote = "\033[1;36m";
constexpr const char* kCaret = "\033[1;32m";

bool is_caret_line(const std::string& line) {
  const size_t caret = line.find_first_not_of(' ');
  return caret != std::string::npos && line[caret] == '^' && caret + 1 == line.size();
}

// The first line of a message: the first severity label after the place,
// e.g. "file:3:7: error: …", "warning: …", "  error: …".
std::string painted_line(const std::string& line) {
  if (is_caret_line(line)) {
    const size_t caret = line.find('^');
    return line.substr(0, caret) + kCaret + "^" + kReset;
  }
  static const std::pair<const char*, const char*> kLabels[] = {
      {"error:", kError}, {"warning:", kWarning}, {"note:", kNote}};
  size_t best = std::string::npos;
  const char* label = nullptr;
  const char* colour = nullptr;
  for (const auto& [name, code] : kLabels) {
    for (size_t at = line.find(name); at != std::string::npos; at = line.find(name, at + 1)) {
      // A label starts the line (after indentation) or follows ": ".
      const bool starts = line.find_first_not_of(' ') == at || (at >= 2 && line.compare(at - 2, 2, ": ") == 0);
      if (!starts) continue;
      if (at < best) {
        best = at;
        label = name;
        colour = code;
      }
      break;
    }
  }
  if (label == nullptr) return line;
  const size_t length = std::char_traits<char>::length(label);
  return line.substr(0, best) + colour + line.substr(best, length) + kReset + line.substr(best + length);
}

}  // namespace

bool colour_enabled(Stream stream) {
  const char* no_colour = std::getenv("NO_COLOR");
  if (no_colour != nullptr && no_colour[0] != '\0') return false;
  return ::isatty(stream == Stream::Output ? STDOUT_FILENO : STDERR_FILENO) != 0;
}

std::string painted(const std::string& text, bool colour) {
  if (!colour) return text;
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    const bool last = end == std::string::npos;
    if (last) end = text.size();
    out += painted_line(text.substr(start, end - start));
    if (!last) out += '\n';
    start = end + 1;
  }
  return out;
}

void print_warning(const std::string& text) {
  std::cerr << painted("warning: " + text, colour_enabled(Stream::Errors)) << "\n";
}

void print_error(const std::string& prefix, const std::string& text) {
  if (colour_enabled(Stream::Errors)) {
    std::cerr << kError << prefix << ":" << kReset << " " << text << "\n";
  } else {
    std::cerr << prefix << ": " << text << "\n";
  }
}

std::string closest_spelling(const std::string& typed, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = 3;
  for (const std::string& candidate : candidates) {
    const size_t distance =
        !typed.empty() && candidate.rfind(typed, 0) == 0 ? 1 : edit_distance(typed, candidate);
    if (distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace glint
