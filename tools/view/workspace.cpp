#include "tools/view/workspace.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/image.h"
#include "tools/grade/discovery.h"
#include "tools/view/workspace_drawing.h"

namespace glint::view {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// Drawings kept at once: two panes, each at a frame or size the page just left.
constexpr size_t kKeptDrawings = 4;

double milliseconds(Clock::duration duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

// The page's path in "PAGE.html#VERT,FRAG": the ids follow the last '#' after the last '/', as the frontend reads it.
std::string page_path(const std::string& input) {
  const size_t slash = input.find_last_of('/');
  return input.substr(0, input.find('#', slash == std::string::npos ? 0 : slash + 1));
}

std::string pair_of(const std::string& input) {
  const std::string path = page_path(input);
  return path.size() < input.size() ? input.substr(path.size() + 1) : "";
}

const char* severity_name(Diagnostic::Severity severity) {
  switch (severity) {
    case Diagnostic::Severity::Error: return "error";
    case Diagnostic::Severity::Warning: return "warning";
    case Diagnostic::Severity::Note: return "note";
  }
  return "error";
}

json source_json(const ShaderSource& source, const char* stage, bool edited, bool can_save) {
  return json{{"stage", stage},          {"file", source.file},   {"id", source.id},
              {"first_line", source.first_line}, {"first_column", source.first_column},
              {"text", source.text},     {"edited", edited},      {"can_save", can_save}};
}

}  // namespace

std::string file_bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

bool whole_number(const std::string& text, size_t digits) {
  return !text.empty() && text.size() <= digits && text.find_first_not_of("0123456789") == std::string::npos;
}

json diagnostic_json(const Diagnostic& diagnostic) {
  return json{{"severity", severity_name(diagnostic.severity)},
              {"file", diagnostic.file},
              {"line", diagnostic.line},
              {"column", diagnostic.column},
              {"message", diagnostic.message},
              {"hint", diagnostic.hint},
              {"source_line", diagnostic.source_line},
              {"text", format_diagnostic(diagnostic)}};
}

Workspace::Workspace(const SceneOptions& base) : base_(base) {
  SceneOptions first = base_;
  std::string page_error;
  LoadedScene loaded;
  try {
    loaded = load_scene_input(first);
  } catch (const UsageError& error) {
    // A page with several pairs and none chosen: the page lets the student choose; start on the first pair.
    page_error = error.what();
  }
  const std::string page = page_path(base_.input);
  if (!base_.input.empty() && base_.vertex_override.empty()) {
    const grade::Submission found = grade::discover_submission({page});
    for (const grade::ShaderBlock& block : found.blocks) {
      try {
        load_page_block(page, block.source.id);
      } catch (const SourceError&) {
        continue;  // a shader in the page's JavaScript, not a script block
      }
      std::vector<std::string>& ids = block.stage == Stage::Vertex ? vertex_ids_ : fragment_ids_;
      // getElementById finds the first of repeated ids, as the frontend does.
      if (std::find(ids.begin(), ids.end(), block.source.id) == ids.end()) ids.push_back(block.source.id);
    }
    page_ = !vertex_ids_.empty() && !fragment_ids_.empty();
  }
  if (!page_error.empty()) {
    if (!page_ || !pair_of(base_.input).empty()) throw UsageError(page_error);
    base_.input = page + "#" + vertex_ids_.front() + "," + fragment_ids_.front();
    first = base_;
    loaded = load_scene_input(first);
  }
  input_files_ = loaded.inputs;
  try {
    scratch_ = std::make_unique<ScratchFolder>("glint-view");
  } catch (const std::runtime_error& error) {
    throw UsageError(error.what());
  }
}

Workspace::~Workspace() = default;

SceneOptions Workspace::pane_options(const PaneRequest& pane) {
  SceneOptions options = base_;
  if (!pane.pair.empty()) {
    if (!page_) throw RequestError(400, "'pair' chooses a page's shaders; " + std::string(base_.input.empty() ? "the lecture scene" : base_.input) + " is not a page");
    const size_t comma = pane.pair.find(',');
    const std::string vertex = pane.pair.substr(0, comma);
    const std::string fragment = comma == std::string::npos ? "" : pane.pair.substr(comma + 1);
    auto known = [](const std::vector<std::string>& ids, const std::string& id) {
      return std::find(ids.begin(), ids.end(), id) != ids.end();
    };
    if (!known(vertex_ids_, vertex) || !known(fragment_ids_, fragment)) {
      throw RequestError(400, "'pair' must be VERT_ID,FRAG_ID of the page's shaders (got '" + pane.pair + "')");
    }
    options.input = page_path(base_.input) + "#" + vertex + "," + fragment;
  }
  if (!pane.frame.empty()) {
    if (!whole_number(pane.frame, 9) || std::stol(pane.frame) > 100000000) {
      throw RequestError(400, "'frame' must be a whole number 0..100000000 (got '" + pane.frame + "')");
    }
    options.frame = std::stoi(pane.frame);
  }
  if (!pane.size.empty()) options.size = pane.size;
  const size_t x = options.size.find_first_of("xX");
  if (x != std::string::npos && whole_number(options.size.substr(0, x), 9) &&
      whole_number(options.size.substr(x + 1), 9) &&
      (std::stol(options.size.substr(0, x)) > kMaxViewSide || std::stol(options.size.substr(x + 1)) > kMaxViewSide)) {
    throw RequestError(400, "'size' " + options.size + " is larger than glint view draws: at most " +
                                std::to_string(kMaxViewSide) + " on each side");
  }
  for (const auto& [place, text] : edits_) {
    ShaderSource unsaved;
    unsaved.file = place.first;
    unsaved.id = place.second;
    unsaved.text = text;
    options.unsaved_sources.push_back(unsaved);
  }
  return options;
}

std::string Workspace::png_bytes(int width, int height, const std::vector<uint8_t>& rgba) {
  const std::string path = scratch_->path() + "/frame.png";
  write_png(path, width, height, rgba);
  return file_bytes(path);
}

Drawing& Workspace::drawing(const PaneRequest& pane) {
  SceneOptions options = pane_options(pane);
  const std::string key = options.input + "|" + std::to_string(options.frame) + "|" + options.size;
  for (auto it = drawings_.begin(); it != drawings_.end(); ++it) {
    if ((*it)->key != key) continue;
    drawings_.splice(drawings_.begin(), drawings_, it);
    return *drawings_.front();
  }
  auto drawing = std::make_unique<Drawing>();
  drawing->key = key;
  drawing->options = options;
  const Clock::time_point started = Clock::now();
  try {
    drawing->loaded = load_scene_input(drawing->options);
  } catch (const UsageError& error) {
    throw RequestError(400, error.what());
  }
  const Clock::time_point loaded = Clock::now();
  drawing->load_ms = milliseconds(loaded - started);
  if (drawing->loaded.ok()) {
    drawing->result = render(drawing->loaded.scene, *drawing->loaded.camera, drawing->loaded.programs,
                             drawing->loaded.render_options(drawing->options));
    drawing->draw_ms = milliseconds(Clock::now() - loaded);
    if (!drawing->result.error.failed()) {
      const Framebuffer& frame = drawing->result.frame;
      drawing->png = png_bytes(frame.width, frame.height, frame.rgba8());
    }
  }
  drawings_.push_front(std::move(drawing));
  while (drawings_.size() > kKeptDrawings) drawings_.pop_back();
  return *drawings_.front();
}

json Workspace::info() {
  std::lock_guard<std::mutex> lock(mutex_);
  json files = json::array();
  for (const std::string& file : input_files_) files.push_back(fs::path(file).filename().string());
  const bool lecture_scene = base_.input.empty() || page_;
  return json{{"input", base_.input},
              {"kind", page_ ? "page" : base_.input.empty() ? "lecture" : !base_.vertex_override.empty() ? "shaders" : "scene"},
              {"pair", page_ ? pair_of(base_.input) : ""},
              {"vertex_ids", vertex_ids_},
              {"fragment_ids", fragment_ids_},
              {"size", base_.size},
              {"frame", base_.frame},
              {"frame_turns_the_scene", lecture_scene},
              {"camera", base_.camera},
              {"precision", float_model_name(base_.float_model)},
              {"step_budget", base_.step_budget},
              {"max_side", kMaxViewSide},
              {"files", files},
              {"generation", generation_}};
}

json Workspace::sources(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  Drawing& drawn = drawing(pane);
  json materials = json::array();
  const LoadedScene& loaded = drawn.loaded;
  for (size_t index = 0; index < loaded.materials.size(); ++index) {
    const CompiledMaterial& material = *loaded.materials[index];
    json meshes = json::array();
    for (size_t mesh = 0; mesh < loaded.scene.meshes.size(); ++mesh) {
      if (loaded.scene.meshes[mesh].material.get() == material.material) meshes.push_back(mesh);
    }
    auto edited = [&](const ShaderSource& source) { return edits_.count({source.file, source.id}) > 0; };
    // The lecture's own shaders have no file to save to.
    const bool can_save = !base_.input.empty();
    materials.push_back(json{{"index", index},
                             {"name", material.material->name},
                             {"meshes", meshes},
                             {"vertex", source_json(material.sources.vertex, "vertex", edited(material.sources.vertex), can_save)},
                             {"fragment", source_json(material.sources.fragment, "fragment",
                                                      edited(material.sources.fragment), can_save)}});
  }
  return json{{"generation", generation_}, {"materials", materials}};
}

json Workspace::render_status(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  Drawing& drawn = drawing(pane);
  json diagnostics = json::array();
  for (const Diagnostic& diagnostic : drawn.loaded.diagnostics) diagnostics.push_back(diagnostic_json(diagnostic));
  json stopped = nullptr;
  const ExecutionError& error = drawn.result.error;
  if (error.failed()) {
    stopped = json{{"message", error.message},
                   {"stage", stage_name(error.stage)},
                   {"file", error.file},
                   {"line", error.where.line},
                   {"column", error.where.column},
                   {"text", format_execution_error(error, drawn.loaded)}};
  }
  const SceneOptions& options = drawn.options;
  return json{{"ok", drawn.loaded.ok() && !error.failed()},
              {"compiles", drawn.loaded.ok()},
              {"generation", generation_},
              {"input", options.input},
              {"frame", options.frame},
              {"size", options.size},
              {"width", options.width},
              {"height", options.height},
              {"diagnostics", diagnostics},
              {"stopped", stopped},
              {"warnings", drawn.result.warnings},
              {"load_ms", drawn.load_ms},
              {"draw_ms", drawn.draw_ms},
              {"fragments_shaded", drawn.result.statistics.fragments_shaded}};
}

std::string Workspace::frame_png(const PaneRequest& pane) {
  std::lock_guard<std::mutex> lock(mutex_);
  Drawing& drawn = drawing(pane);
  if (!drawn.loaded.ok()) {
    for (const Diagnostic& diagnostic : drawn.loaded.diagnostics) {
      if (diagnostic.severity == Diagnostic::Severity::Error) {
        throw RequestError(422, "no frame: the shaders do not compile: " + format_diagnostic(diagnostic));
      }
    }
  }
  if (drawn.result.error.failed()) {
    throw RequestError(422, "no frame: " + format_execution_error(drawn.result.error, drawn.loaded));
  }
  return drawn.png;
}

json Workspace::set_sources(const PaneRequest& pane, const json& edits) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!edits.is_object() || !edits.contains("sources") || !edits["sources"].is_array() ||
        edits["sources"].size() > 8) {
      throw RequestError(400, "POST /api/source takes {\"sources\": [{\"file\", \"id\", \"text\"}, …]} (at most 8)");
    }
    // Every edit must name a shader the pane draws: an unknown one would be ignored silently.
    Drawing& drawn = drawing(pane);
    std::vector<std::pair<std::pair<std::string, std::string>, const json*>> accepted;
    for (const json& edit : edits["sources"]) {
      if (!edit.is_object() || !edit.contains("file") || !edit["file"].is_string() ||
          (edit.contains("id") && !edit["id"].is_string()) ||
          (edit.contains("text") && !edit["text"].is_string())) {
        throw RequestError(400, "each source is {\"file\": string, \"id\": string, \"text\": string}");
      }
      const std::string file = edit["file"], id = edit.value("id", "");
      bool known = false;
      for (const auto& material : drawn.loaded.materials) {
        for (const ShaderSource* source : {&material->sources.vertex, &material->sources.fragment}) {
          known = known || (source->file == file && source->id == id);
        }
      }
      if (!known) throw RequestError(400, "the pane draws no shader '" + file + (id.empty() ? "" : "#" + id) + "'");
      if (edit.contains("text") && edit["text"].get_ref<const std::string&>().size() > kMaxSourceBytes) {
        throw RequestError(413, "a shader may hold at most " + std::to_string(kMaxSourceBytes / 1024) + " KiB");
      }
      accepted.push_back({{file, id}, &edit});
    }
    for (const auto& [place, edit] : accepted) {
      // No text, or "revert": the file's own text again.
      if (!edit->contains("text") || edit->value("revert", false)) {
        edits_.erase(place);
      } else {
        edits_[place] = (*edit)["text"].get<std::string>();
      }
    }
    ++generation_;
    drawings_.clear();
  }
  return render_status(pane);
}

bool Workspace::input_file(const std::string& name, std::string& content) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const std::string& file : input_files_) {
    if (fs::path(file).filename().string() != name) continue;
    content = file_bytes(file);
    return true;
  }
  return false;
}

}  // namespace glint::view
