// launch, the breakpoints, and the sources a session's shaders come from.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tools/dap/adapter.h"
#include "tools/invocation/invocation.h"

namespace glint {

using nlohmann::json;

namespace {

std::string string_argument(const json& arguments, const char* name) {
  const auto found = arguments.find(name);
  if (found == arguments.end() || found->is_null()) return "";
  if (!found->is_string()) throw RequestError(std::string("'") + name + "' must be a string");
  return found->get<std::string>();
}

long long integer_argument(const json& arguments, const char* name, long long otherwise, long long low,
                           long long high) {
  const auto found = arguments.find(name);
  if (found == arguments.end() || found->is_null()) return otherwise;
  if (!found->is_number_integer() || found->get<long long>() < low || found->get<long long>() > high) {
    throw RequestError(std::string("'") + name + "' must be a whole number from " + std::to_string(low) + " to " +
                       std::to_string(high));
  }
  return found->get<long long>();
}

// A path the client gave, made absolute against the launch's cwd, with a page's "#ids" kept.
std::string absolute_spec(const std::string& spec, const std::filesystem::path& base) {
  if (spec.empty()) return spec;
  const size_t hash = spec.find('#');
  const std::string file = spec.substr(0, hash);
  const std::string ids = hash == std::string::npos ? "" : spec.substr(hash);
  std::filesystem::path path(file);
  if (path.is_relative()) path = base / path;
  return path.lexically_normal().string() + ids;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The same file, however the two paths spell it.
bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  if (a == b) return true;
  return std::filesystem::weakly_canonical(a, error) == std::filesystem::weakly_canonical(b, error) && !error;
}

}  // namespace

json DebugAdapter::launch(const json& arguments) {
  if (session_) throw RequestError("a shader is being debugged already; a session launches once");
  std::filesystem::path base = std::filesystem::current_path();
  const std::string cwd = string_argument(arguments, "cwd");
  if (!cwd.empty()) base = std::filesystem::path(cwd);

  SceneOptions scene;
  scene.quiet = true;
  const std::string program = absolute_spec(string_argument(arguments, "program"), base);
  const std::string vertex = absolute_spec(string_argument(arguments, "vertex"), base);
  const std::string fragment = absolute_spec(string_argument(arguments, "fragment"), base);
  // A page's "#ids" may name a .frag script; only the file's own name says what it is.
  const std::string program_file = program.substr(0, program.find('#'));
  if (ends_with(program_file, ".frag")) {
    if (vertex.empty()) throw RequestError("a .frag program needs its vertex shader: give \"vertex\": \"FILE.vert\"");
    scene.fragment_override = program;
    scene.vertex_override = vertex;
  } else if (ends_with(program_file, ".vert")) {
    if (fragment.empty()) {
      throw RequestError("a .vert program needs its fragment shader: give \"fragment\": \"FILE.frag\"");
    }
    scene.vertex_override = program;
    scene.fragment_override = fragment;
  } else {
    scene.input = program;
    scene.vertex_override = vertex;
    scene.fragment_override = fragment;
  }
  scene.frame = static_cast<int>(integer_argument(arguments, "frame", 0, 0, 100000000));
  if (arguments.contains("size")) {
    const json& size = arguments["size"];
    if (size.is_string()) {
      scene.size = size.get<std::string>();
    } else if (size.is_array() && size.size() == 2 && size[0].is_number_integer() && size[1].is_number_integer()) {
      scene.size = std::to_string(size[0].get<long long>()) + "x" + std::to_string(size[1].get<long long>());
    } else {
      throw RequestError("'size' must be \"WIDTHxHEIGHT\" or [width, height]");
    }
  }
  const std::string precision = string_argument(arguments, "precision");
  if (!precision.empty()) {
    bool known = false;
    for (FloatModel model : {FloatModel::Fp32, FloatModel::Fp64, FloatModel::MediumpAsFp16}) {
      if (precision == float_model_name(model)) {
        scene.float_model = model;
        known = true;
      }
    }
    if (!known) throw RequestError("'precision' must be \"fp32\", \"fp64\" or \"fp16\" (got '" + precision + "')");
  }
  scene.step_budget = static_cast<uint64_t>(
      integer_argument(arguments, "stepBudget", static_cast<long long>(scene.step_budget), 1, 1LL << 50));
  scene.camera = string_argument(arguments, "camera");
  stop_on_entry_ = arguments.value("stopOnEntry", false);

  Session::Target target;
  const bool has_pixel = arguments.contains("pixel") && !arguments["pixel"].is_null();
  const long long vertex_index = integer_argument(arguments, "vertexIndex", -1, 0, 1 << 30);
  if (has_pixel == (vertex_index >= 0)) {
    throw RequestError("choose what to debug: \"pixel\": [x, y] (image coordinates, origin top left) or "
                       "\"vertexIndex\": N");
  }
  std::string pixel;
  if (has_pixel) {
    const json& spelled = arguments["pixel"];
    if (spelled.is_array() && spelled.size() == 2 && spelled[0].is_number_integer() && spelled[1].is_number_integer()) {
      pixel = std::to_string(spelled[0].get<long long>()) + "," + std::to_string(spelled[1].get<long long>());
    } else if (spelled.is_string()) {
      pixel = spelled.get<std::string>();
    } else {
      throw RequestError("'pixel' must be [x, y] in image coordinates (origin top left)");
    }
  }

  scene_ = scene;
  loaded_ = std::make_unique<LoadedScene>(load_scene_input(scene_));
  for (const Diagnostic& diagnostic : loaded_->diagnostics) {
    if (diagnostic.severity != Diagnostic::Severity::Error) continue;
    json place = json::object();
    if (!diagnostic.file.empty()) place["source"] = source_json(diagnostic.file);
    if (diagnostic.line != 0) place["line"] = diagnostic.line;
    if (diagnostic.column != 0) place["column"] = diagnostic.column;
    output("stderr", format_diagnostic(diagnostic), place);
  }
  if (!loaded_->ok()) {
    event("terminated", json::object());
    throw RequestError("the shaders do not compile; the debug console lists each error with its line");
  }
  target.fragment = has_pixel;
  if (has_pixel) {
    target.pixel = parse_image_pixel(pixel, scene_, "pixel");
    target.layer = static_cast<int>(integer_argument(arguments, "layer", -1, 0, 1 << 20));
  } else {
    target.vertex = static_cast<uint32_t>(vertex_index);
    const auto mesh = arguments.find("mesh");
    std::string chosen;
    if (mesh != arguments.end() && mesh->is_number_integer()) chosen = std::to_string(mesh->get<long long>());
    if (mesh != arguments.end() && mesh->is_string()) chosen = mesh->get<std::string>();
    target.mesh = choose_mesh(*loaded_, chosen);
  }
  session_ = std::make_unique<Session>(*loaded_, scene_, target, console_);
  for (const std::string& warning : session_->draw_warnings()) output("console", "warning: " + warning);
  output("console", take_console());
  return json::object();
}

json DebugAdapter::source_json(const std::string& file) {
  json source = {{"name", std::filesystem::path(file).filename().string()}, {"path", file}};
  return source;
}

std::string DebugAdapter::session_file(const std::string& path) {
  const MeshPrograms& programs = loaded_->programs[session().recording().mesh];
  for (const Program* program : {programs.vertex, programs.fragment}) {
    if (program == nullptr) continue;
    for (const std::string& file : program->files) {
      if (same_file(file, path)) return file;
    }
  }
  return "";
}

json DebugAdapter::set_breakpoints(const json& arguments) {
  Session& debugged = session();
  const json& source = arguments.at("source");
  const std::string path = string_argument(source, "path");
  const std::string file = session_file(path);
  std::vector<int>& placed = breakpoints_[file.empty() ? path : file];
  if (!placed.empty()) {
    std::string numbers;
    for (int number : placed) numbers += std::to_string(number) + " ";
    debugged.delete_breakpoints(numbers);
    placed.clear();
  }
  take_console();
  json result = json::array();
  const json wanted = arguments.value("breakpoints", json::array());
  for (const json& breakpoint : wanted) {
    const long long line = integer_argument(breakpoint, "line", 0, 1, 1 << 30);
    json answer = {{"verified", false}, {"line", line}};
    if (file.empty()) {
      answer["message"] = "not a shader of this session: " + path;
      result.push_back(answer);
      continue;
    }
    HitCondition hits;
    if (!HitCondition::parse(string_argument(breakpoint, "hitCondition"), hits)) {
      answer["message"] = "a hit count is N, >= N, > N, == N or % N (got '" +
                          string_argument(breakpoint, "hitCondition") + "')";
      result.push_back(answer);
      continue;
    }
    const int number = debugged.add_breakpoint(file + ":" + std::to_string(line),
                                               string_argument(breakpoint, "condition"), false, hits,
                                               string_argument(breakpoint, "logMessage"));
    const std::string said = take_console();
    if (number == 0) {
      answer["message"] = said.empty() ? "no code at or after this line" : said.substr(0, said.find_last_not_of('\n') + 1);
    } else {
      placed.push_back(number);
      answer = {{"id", number}, {"verified", true}, {"line", debugged.find_breakpoint(number)->line},
                {"source", source_json(file)}};
    }
    result.push_back(answer);
  }
  return {{"breakpoints", result}};
}

json DebugAdapter::loaded_sources() {
  json list = json::array();
  const std::vector<const ShaderSource*>& sources = session().recording().sources;
  for (size_t k = 0; k < sources.size(); ++k) {
    const ShaderSource* shader = sources[k];
    if (shader == nullptr) continue;
    json entry = source_json(shader->file);
    if (!shader->id.empty()) {
      // A page's script block: its text by reference; the page itself is the path breakpoints and frames use.
      const uint32_t lines = static_cast<uint32_t>(std::count(shader->text.begin(), shader->text.end(), '\n'));
      entry["name"] = shader->id;
      entry["sourceReference"] = static_cast<int>(k) + 1;
      entry["origin"] = "script block '" + shader->id + "', lines " + std::to_string(shader->first_line) + "-" +
                        std::to_string(shader->first_line + lines) + " of " +
                        std::filesystem::path(shader->file).filename().string();
    }
    list.push_back(entry);
  }
  return {{"sources", list}};
}

json DebugAdapter::source(const json& arguments) {
  const std::vector<const ShaderSource*>& sources = session().recording().sources;
  const long long reference = integer_argument(arguments, "sourceReference", 0, 0, 1 << 30);
  if (reference > 0) {
    if (static_cast<size_t>(reference) > sources.size() || sources[static_cast<size_t>(reference - 1)] == nullptr) {
      throw RequestError("no source " + std::to_string(reference) + "; loadedSources lists them");
    }
    return {{"content", sources[static_cast<size_t>(reference - 1)]->text}, {"mimeType", "text/x-glsl"}};
  }
  const std::string path = arguments.contains("source") ? string_argument(arguments["source"], "path") : "";
  const std::string file = session_file(path);
  if (file.empty()) throw RequestError("not a shader of this session: " + path);
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw RequestError("cannot read " + file);
  std::ostringstream text;
  text << stream.rdbuf();
  return {{"content", text.str()}};
}

}  // namespace glint
