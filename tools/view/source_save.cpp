// Saving an edited shader to the file it came from: the one explicit act
// that changes a file on disk. The file as it was is copied to FILE.bak
// first, and the new text replaces exactly the shader's own bytes (a
// page's script block, a scene's material string, a whole shader file),
// found by the text glint loaded, so a file changed since is never
// overwritten blindly.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tools/view/workspace.h"
#include "tools/view/workspace_drawing.h"

namespace glint::view {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string with_crlf(const std::string& text) {
  std::string result;
  for (char c : text) {
    if (c == '\n') result += '\r';
    result += c;
  }
  return result;
}

// Every place `needle` starts in `haystack`.
std::vector<size_t> occurrences(const std::string& haystack, const std::string& needle) {
  std::vector<size_t> found;
  if (needle.empty()) return found;
  for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) found.push_back(at);
  return found;
}

uint32_t line_at(const std::string& text, size_t byte) {
  return 1 + static_cast<uint32_t>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

// The new bytes of a page: the block that starts on the source's first line replaced.
std::string replaced_block(const std::string& bytes, const ShaderSource& original, const std::string& text) {
  const bool crlf = bytes.find("\r\n") != std::string::npos;
  const std::string old_text = crlf ? with_crlf(original.text) : original.text;
  for (size_t at : occurrences(bytes, old_text)) {
    if (line_at(bytes, at) != original.first_line) continue;
    return bytes.substr(0, at) + (crlf ? with_crlf(text) : text) + bytes.substr(at + old_text.size());
  }
  throw RequestError(409, original.file + " has changed on disk since glint view loaded it (script '" + original.id +
                              "' is not there as it was); reload the page, then edit and save again");
}

// Every string of a JSON document equal to `text`, keys too, in the order the
// file holds them; the one at `wanted` (the material's field) gives its ordinal.
void find_strings(const nlohmann::ordered_json& value, const std::string& text, const nlohmann::ordered_json* wanted,
                  size_t& count, size_t& ordinal) {
  if (&value == wanted) ordinal = count;
  if (value.is_string() && value.get_ref<const std::string&>() == text) ++count;
  if (value.is_object()) {
    for (const auto& [key, member] : value.items()) {
      if (key == text) ++count;
      find_strings(member, text, wanted, count, ordinal);
    }
  } else if (value.is_array()) {
    for (const auto& element : value) find_strings(element, text, wanted, count, ordinal);
  }
}

// The new bytes of a three.js scene: the material's `field` string replaced,
// found among the places JSON writes the same text (materials often share one).
std::string replaced_string(const std::string& bytes, const std::string& file, const std::string& uuid,
                            const std::string& field, const std::string& original, const std::string& text) {
  const nlohmann::ordered_json document = nlohmann::ordered_json::parse(bytes, nullptr, false);
  const nlohmann::ordered_json* wanted = nullptr;
  if (document.is_object() && document.contains("materials") && document["materials"].is_array()) {
    for (const auto& material : document["materials"]) {
      if (material.is_object() && material.value("uuid", "") == uuid && material.contains(field) &&
          material[field].is_string() && material[field].get_ref<const std::string&>() == original) {
        wanted = &material[field];
      }
    }
  }
  if (wanted == nullptr) {
    throw RequestError(409, file + " has changed on disk since glint view loaded it; reload the page, then save again");
  }
  size_t count = 0, ordinal = 0;
  find_strings(document, original, wanted, count, ordinal);
  const std::string old_literal = json(original).dump();
  const std::vector<size_t> found = occurrences(bytes, old_literal);
  if (found.size() != count) {
    throw RequestError(409, file + " does not spell the shader as glint writes a JSON string (other escapes); copy "
                                   "the text into the file yourself");
  }
  const size_t at = found[ordinal];
  return bytes.substr(0, at) + json(text).dump() + bytes.substr(at + old_literal.size());
}

void write_replacing(const std::string& path, const std::string& bytes) {
  const std::string temporary = path + ".glint-saving";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << bytes;
    if (!file.flush()) throw RequestError(500, "cannot write " + temporary);
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, error);
    throw RequestError(500, "cannot replace " + path);
  }
}

}  // namespace

json Workspace::save(const json& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!request.is_object() || !request.contains("file") || !request["file"].is_string() ||
      (request.contains("id") && !request["id"].is_string())) {
    throw RequestError(400, "POST /api/save takes {\"file\": string, \"id\": string}");
  }
  const std::string file = request["file"], id = request.value("id", "");
  const auto edit = edits_.find({file, id});
  if (edit == edits_.end()) throw RequestError(409, "'" + file + (id.empty() ? "" : "#" + id) + "' has no unsaved edit");
  if (base_.input.empty()) {
    throw RequestError(409, "the lecture's built-in shaders have no file to save to; start glint view on a page or "
                            "shader files to edit those");
  }

  // The shader as the file holds it now, without the page's edits.
  PaneRequest pane;
  if (page_) {
    for (const std::string& vertex : vertex_ids_) {
      if (vertex == id) pane.pair = vertex + "," + fragment_ids_.front();
    }
    for (const std::string& fragment : fragment_ids_) {
      if (fragment == id) pane.pair = vertex_ids_.front() + "," + fragment;
    }
  }
  SceneOptions options = pane_options(pane);
  options.unsaved_sources.clear();
  LoadedScene loaded;
  try {
    loaded = load_scene_input(options);
  } catch (const UsageError& error) {
    throw RequestError(409, error.what());
  }
  const ShaderSource* original = nullptr;
  const CompiledMaterial* owner = nullptr;
  for (const auto& material : loaded.materials) {
    for (const ShaderSource* source : {&material->sources.vertex, &material->sources.fragment}) {
      if (source->file == file && source->id == id) {
        original = source;
        owner = material.get();
      }
    }
  }
  if (original == nullptr) throw RequestError(409, "'" + file + "' is not a shader of " + base_.input);

  // The file on disk: one the command line named, never another.
  std::string path;
  for (const std::string& input : input_files_) {
    if (input == file) path = input;
  }
  const bool from_scene = path.empty() && !loaded.scene.source.empty() &&
                          file.compare(0, loaded.scene.source.size() + 2, loaded.scene.source + ": ") == 0;
  if (from_scene) path = loaded.scene.source;
  if (path.empty()) throw RequestError(409, "'" + file + "' is not a file glint view was started on");

  if (!fs::is_regular_file(path)) throw RequestError(409, "cannot read " + path);
  const std::string bytes = file_bytes(path);
  std::string saved;
  if (from_scene) {
    const char* field = original == &owner->sources.vertex ? "vertexShader" : "fragmentShader";
    saved = replaced_string(bytes, path, owner->material->uuid, field, original->text, edit->second);
  } else if (!id.empty()) {
    saved = replaced_block(bytes, *original, edit->second);
  } else {
    // A whole shader file; the frontend read it with its line endings made \n.
    saved = bytes.find("\r\n") != std::string::npos ? with_crlf(edit->second) : edit->second;
  }
  const std::string backup = path + ".bak";
  write_replacing(backup, bytes);
  write_replacing(path, saved);
  edits_.erase(edit);
  ++generation_;
  drawings_.clear();
  return json{{"saved", path}, {"backup", backup}, {"generation", generation_}};
}

}  // namespace glint::view
