// What glint view serves, independent of HTTP: the scene the command line
// named, drawn for each pane the page shows (a pair of a page's shaders, a
// frame number, a size), the shaders as the page has edited them, and every
// tool the page offers (trace, the debugger's expressions, check, diff)
// called on exactly that drawing. One lock serializes the work, so requests
// from several tabs never race on a scene.
#pragma once

#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/scene/scene_input.h"
#include "tools/scene/scratch_folder.h"

namespace glint::view {

// A request the page or a script got wrong, or one that cannot be served
// now; `status` is the HTTP status to answer with.
class RequestError : public std::runtime_error {
 public:
  RequestError(int status, const std::string& message) : std::runtime_error(message), status(status) {}
  int status;
};

// Which drawing a request means. Empty fields take the command line's.
struct PaneRequest {
  std::string pair;  // "VERT_ID,FRAG_ID" of the page; only for a page
  std::string frame;
  std::string size;
};

// The page's sizes are bounded so that one request cannot take the machine's memory.
inline constexpr int kMaxViewSide = 2048;
// Bounds on what a request may carry.
inline constexpr size_t kMaxSourceBytes = 256 * 1024;
inline constexpr size_t kMaxExpressionBytes = 2000;
inline constexpr size_t kMaxExpressions = 32;

struct Drawing;  // workspace_drawing.h

class Workspace {
 public:
  // Loads the scene once to fail early (UsageError) on bad input.
  explicit Workspace(const SceneOptions& base);
  ~Workspace();

  // What the page starts from: the input, its kind, a page's shader ids,
  // the defaults, the files that may be fetched.
  nlohmann::json info();
  // The pane's shaders, as edited, per material.
  nlohmann::json sources(const PaneRequest& pane);
  // Draws the pane: diagnostics, a shader that stopped, warnings, timing.
  nlohmann::json render_status(const PaneRequest& pane);
  // The drawn frame as PNG; RequestError 422 when there is none to show.
  std::string frame_png(const PaneRequest& pane);
  // What `glint trace --json` prints for the pane and the pixel (x, y,
  // layer) or vertex (mesh, vertex).
  std::string trace_json(const PaneRequest& pane, const std::map<std::string, std::string>& target);
  // Replaces shader texts with the page's edits and draws again.
  nlohmann::json set_sources(const PaneRequest& pane, const nlohmann::json& edits);
  // Writes one edited shader to its file, keeping a backup.
  nlohmann::json save(const nlohmann::json& request);
  // glint check's findings (`glint check --json`).
  nlohmann::json check(const PaneRequest& pane);
  // glint diff against llvmpipe (`glint diff --json`), with the heat map's legend.
  nlohmann::json diff(const PaneRequest& pane);
  std::string reference_png(const PaneRequest& pane);
  std::string heat_map_png(const PaneRequest& pane);
  // `glint render --show` / `--map` over the pane's frame: its statistics
  // (`--json`'s) and its image, drawn once per request and kept. `query`
  // holds expr or map, and at, range, colormap, legend as render takes them.
  nlohmann::json show(const PaneRequest& pane, const std::map<std::string, std::string>& query);
  std::string show_png(const PaneRequest& pane, const std::map<std::string, std::string>& query);
  // Watches and the quad through the debugger, at one stop of an invocation.
  nlohmann::json evaluate(const PaneRequest& pane, const nlohmann::json& request);
  // One of the input files by the name info() lists; false when it is not one.
  bool input_file(const std::string& name, std::string& content);

 private:
  // The drawing of `pane` at the current edits, drawn on first use.
  Drawing& drawing(const PaneRequest& pane);
  // The same, compared with llvmpipe; RequestError 503 when it cannot be.
  Drawing& compared(const PaneRequest& pane);
  SceneOptions pane_options(const PaneRequest& pane);
  // The statistics and PNG of one --show request, drawn on first use; held by the pane's drawing.
  const std::pair<nlohmann::json, std::string>& shown(const PaneRequest& pane,
                                                      const std::map<std::string, std::string>& query);
  std::string png_bytes(int width, int height, const std::vector<uint8_t>& rgba);

  std::mutex mutex_;
  SceneOptions base_;
  bool page_ = false;                             // the input is a page, so panes may choose pairs
  std::vector<std::string> vertex_ids_, fragment_ids_;
  std::vector<std::string> input_files_;          // what the command line named
  std::map<std::pair<std::string, std::string>, std::string> edits_;  // (file, id) -> text
  uint64_t generation_ = 0;                       // counts changes of the shader texts
  std::list<std::unique_ptr<Drawing>> drawings_;  // most recently used first
  std::unique_ptr<ScratchFolder> scratch_;        // where PNG files are written to be read back
};

}  // namespace glint::view
