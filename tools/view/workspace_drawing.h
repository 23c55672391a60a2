// One pane's drawing and what the tools have found in it, kept while the
// page uses it: the loaded scene with the page's edits, the frame, and,
// made on first request, traces, debugger sessions, check's findings and
// the comparison with llvmpipe. Private to the workspace's files.
#pragma once

#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/pipeline/render.h"
#include "tools/debug/session.h"
#include "tools/scene/scene_input.h"

namespace glint::view {

// A debugger session on one invocation, and the stop it stands at: stop 0
// is before the first statement, each later stop the start of a line's
// visit (what `step` reaches), the last one the end.
struct Debugging {
  std::ostringstream out;  // what the session printed since the last command
  std::unique_ptr<Session> session;
  size_t stop = 0;
  bool finished = false;
  uint32_t line = 0;  // the line it stands before; 0 at the end
};

struct Drawing {
  std::string key;          // input, frame and size it was drawn for
  SceneOptions options;
  LoadedScene loaded;
  double load_ms = 0, draw_ms = 0;
  RenderResult result;      // empty when the shaders do not compile
  std::string png;          // the frame; empty when there is none to show

  std::map<std::string, std::string> traces;  // trace JSON by target
  std::map<std::string, std::unique_ptr<Debugging>> debuggers;  // by target

  bool checked = false;
  nlohmann::json check;

  bool compared = false;
  std::string compare_error;  // why there is no comparison (no OSMesa, the driver refused)
  nlohmann::json diff;
  std::string reference_png, heat_map_png;

  // --show frames by their request, with their statistics.
  std::map<std::string, std::pair<nlohmann::json, std::string>> shows;
};

// A Diagnostic as the page reads it, its caret text included.
nlohmann::json diagnostic_json(const Diagnostic& diagnostic);

// A file's bytes; "" when it cannot be read.
std::string file_bytes(const std::string& path);

// Whether `text` is a whole number of at most `digits` digits.
bool whole_number(const std::string& text, size_t digits = 9);

}  // namespace glint::view
