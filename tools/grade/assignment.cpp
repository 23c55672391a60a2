#include "tools/grade/assignment.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace glint::grade {

namespace {

namespace fs = std::filesystem;

// A JSON assignment is turned into the TOML tree so one reader serves both.
toml::table table_from_json(const nlohmann::json& object);

toml::array array_from_json(const nlohmann::json& list) {
  toml::array array;
  for (const nlohmann::json& item : list) {
    if (item.is_object()) array.push_back(table_from_json(item));
    else if (item.is_array()) array.push_back(array_from_json(item));
    else if (item.is_boolean()) array.push_back(item.get<bool>());
    else if (item.is_number_integer()) array.push_back(item.get<int64_t>());
    else if (item.is_number()) array.push_back(item.get<double>());
    else if (item.is_string()) array.push_back(item.get<std::string>());
  }
  return array;
}

toml::table table_from_json(const nlohmann::json& object) {
  toml::table table;
  for (auto it = object.begin(); it != object.end(); ++it) {
    const nlohmann::json& item = it.value();
    if (item.is_object()) table.insert(it.key(), table_from_json(item));
    else if (item.is_array()) table.insert(it.key(), array_from_json(item));
    else if (item.is_boolean()) table.insert(it.key(), item.get<bool>());
    else if (item.is_number_integer()) table.insert(it.key(), item.get<int64_t>());
    else if (item.is_number()) table.insert(it.key(), item.get<double>());
    else if (item.is_string()) table.insert(it.key(), item.get<std::string>());
  }
  return table;
}

class Reader {
 public:
  Reader(std::string file, fs::path folder) : file_(std::move(file)), folder_(std::move(folder)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw AssignmentError(file_ + ": " + where + ": " + message);
  }

  std::string text(const toml::table& table, const std::string& where, const char* key,
                   const std::string& fallback = "") const {
    const toml::node* node = table.get(key);
    if (!node) return fallback;
    if (!node->is_string()) fail(where + "." + key, "must be a string");
    return *node->value<std::string>();
  }

  double number(const toml::table& table, const std::string& where, const char* key, double fallback) const {
    const toml::node* node = table.get(key);
    if (!node) return fallback;
    if (auto value = node->value<double>()) return *value;
    fail(where + "." + key, "must be a number");
  }

  std::vector<std::string> texts(const toml::table& table, const std::string& where, const char* key) const {
    std::vector<std::string> list;
    const toml::node* node = table.get(key);
    if (!node) return list;
    if (node->is_string()) return {*node->value<std::string>()};
    const toml::array* array = node->as_array();
    if (!array) fail(where + "." + key, "must be a list of strings");
    for (const toml::node& item : *array) {
      if (!item.is_string()) fail(where + "." + key, "must be a list of strings");
      list.push_back(*item.value<std::string>());
    }
    return list;
  }

  glm::vec3 vector3(const toml::table& table, const std::string& where, const char* key, glm::vec3 fallback) const {
    const toml::node* node = table.get(key);
    if (!node) return fallback;
    const toml::array* array = node->as_array();
    if (!array || array->size() != 3) fail(where + "." + key, "must be a list of three numbers");
    glm::vec3 value;
    for (int i = 0; i < 3; ++i) {
      auto component = (*array)[static_cast<size_t>(i)].value<double>();
      if (!component) fail(where + "." + key, "must be a list of three numbers");
      value[i] = static_cast<float>(*component);
    }
    return value;
  }

  std::string path(const std::string& relative) const {
    if (relative.empty()) return "";
    fs::path value(relative);
    return (value.is_absolute() ? value : folder_ / value).lexically_normal().string();
  }

 private:
  std::string file_;
  fs::path folder_;
};

CheckKind check_kind(const Reader& reader, const std::string& where, const std::string& name) {
  static const std::map<std::string, CheckKind> kinds = {
      {"compiles", CheckKind::Compiles},         {"image", CheckKind::Image},
      {"function", CheckKind::Function},         {"reflection", CheckKind::Reflection},
      {"coefficients", CheckKind::Coefficients}, {"vectors", CheckKind::Vectors},
      {"per_fragment", CheckKind::PerFragment},  {"per_vertex", CheckKind::PerVertex},
      {"distinct_colors", CheckKind::DistinctColors}, {"quantization", CheckKind::Quantization},
      {"follows_diffuse", CheckKind::FollowsDiffuse}};
  auto found = kinds.find(name);
  if (found == kinds.end()) {
    std::string known;
    for (const auto& [kind, value] : kinds) known += (known.empty() ? "" : ", ") + kind;
    reader.fail(where + ".kind", "unknown check kind '" + name + "' (" + known + ")");
  }
  return found->second;
}

Argument parse_argument(const Reader& reader, const std::string& where, const std::string& spec) {
  // "vec3 L direction": type, the lecture's name, and how to sample it.
  std::istringstream words(spec);
  Argument argument;
  words >> argument.type >> argument.name >> argument.kind;
  static const std::set<std::string> types = {"float", "vec2", "vec3", "vec4"};
  static const std::set<std::string> kinds = {"color", "direction", "scalar", "exponent"};
  if (!types.count(argument.type) || argument.name.empty())
    reader.fail(where, "argument '" + spec + "' must be 'TYPE NAME [KIND]' with TYPE float, vec2, vec3 or vec4");
  if (argument.kind.empty()) argument.kind = argument.type == "float" ? "scalar" : "direction";
  if (!kinds.count(argument.kind))
    reader.fail(where, "argument '" + spec + "': kind must be color, direction, scalar or exponent");
  return argument;
}

Check parse_check(const Reader& reader, const toml::table& table, const std::string& where) {
  Check check;
  check.name = reader.text(table, where, "name");
  if (check.name.empty()) reader.fail(where, "a check needs a name");
  check.kind = check_kind(reader, where, reader.text(table, where, "kind", "image"));
  check.points = reader.number(table, where, "points", 1);
  if (check.points < 0) reader.fail(where + ".points", "must not be negative");
  check.feedback = reader.text(table, where, "feedback");
  check.visibility = reader.text(table, where, "visibility", "visible");
  static const std::set<std::string> visibilities = {"hidden", "after_due_date", "after_published", "visible"};
  if (!visibilities.count(check.visibility))
    reader.fail(where + ".visibility", "must be hidden, after_due_date, after_published or visible (Gradescope's settings)");
  check.scene = reader.text(table, where, "scene");
  check.references = reader.texts(table, where, "references");
  check.tolerance = static_cast<int>(reader.number(table, where, "tolerance", 4));
  check.min_within = reader.number(table, where, "min_within", 0);
  check.min_psnr = reader.number(table, where, "min_psnr", 0);
  check.min_ssim = reader.number(table, where, "min_ssim", 0);
  check.max_coverage_mismatch = reader.number(table, where, "max_coverage_mismatch", 1);
  check.max_colors = static_cast<int>(reader.number(table, where, "max_colors", 0));
  check.function = reader.text(table, where, "function");
  check.return_type = reader.text(table, where, "returns", "vec3");
  for (const std::string& spec : reader.texts(table, where, "arguments"))
    check.arguments.push_back(parse_argument(reader, where + ".arguments", spec));
  check.samples = static_cast<int>(reader.number(table, where, "samples", 256));
  check.function_tolerance = reader.number(table, where, "function_tolerance", 2e-3);
  if (check.kind == CheckKind::Function && (check.function.empty() || check.arguments.empty()))
    reader.fail(where, "a function check needs 'function' and 'arguments'");
  if (check.samples < 1 || check.samples > 100000) reader.fail(where + ".samples", "must be 1..100000");
  return check;
}

}  // namespace

double Task::max_score() const {
  double total = 0;
  for (const Check& check : checks) total += check.points;
  return total;
}

double Assignment::max_score() const {
  double total = 0;
  for (const Task& task : tasks) total += task.max_score();
  return total;
}

size_t Assignment::check_count() const {
  size_t count = 0;
  for (const Task& task : tasks) count += task.checks.size();
  return count;
}

std::vector<std::string> assignment_files(const Assignment& assignment) {
  std::vector<std::string> files = {assignment.path};
  for (const auto& [name, reference] : assignment.references)
    for (const std::string& path : {reference.page, reference.vertex_file, reference.fragment_file})
      if (!path.empty()) files.push_back(path);
  if (!assignment.accepted.page.empty()) files.push_back(assignment.accepted.page);
  return files;
}

Assignment load_assignment(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw AssignmentError("cannot read assignment '" + path + "'");
  toml::table root;
  const bool is_json = path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  try {
    if (is_json) {
      std::ifstream stream(path);
      root = table_from_json(nlohmann::json::parse(stream));
    } else {
      root = toml::parse_file(path);
    }
  } catch (const toml::parse_error& failure) {
    throw AssignmentError(path + ":" + std::to_string(failure.source().begin.line) + ": " +
                          std::string(failure.description()));
  } catch (const nlohmann::json::exception& failure) {
    throw AssignmentError(path + ": " + failure.what());
  }
  Reader reader(path, fs::absolute(path).parent_path());
  Assignment assignment;
  assignment.path = path;
  assignment.name = reader.text(root, "", "name", fs::path(path).stem().string());

  if (const toml::table* limits = root["limits"].as_table()) {
    assignment.limits.width = static_cast<int>(reader.number(*limits, "limits", "width", 160));
    assignment.limits.height = static_cast<int>(reader.number(*limits, "limits", "height", 160));
    assignment.limits.step_budget = static_cast<uint64_t>(reader.number(*limits, "limits", "step_budget", 5e6));
    assignment.limits.check_seconds = reader.number(*limits, "limits", "check_seconds", 20);
    assignment.limits.submission_seconds = reader.number(*limits, "limits", "submission_seconds", 600);
    const double memory = reader.number(*limits, "limits", "memory_mb", 2048);
    const double output = reader.number(*limits, "limits", "output_kb", 4096);
    if (!(assignment.limits.check_seconds > 0) || !(assignment.limits.submission_seconds > 0))
      reader.fail("limits", "check_seconds and submission_seconds must be more than 0");
    if (!(memory >= 64) || !(output >= 1))
      reader.fail("limits", "memory_mb must be at least 64 and output_kb at least 1");
    assignment.limits.memory_megabytes = static_cast<uint64_t>(memory);
    assignment.limits.output_kilobytes = static_cast<uint64_t>(output);
    if (assignment.limits.width < 8 || assignment.limits.height < 8 || assignment.limits.width > 2048 ||
        assignment.limits.height > 2048)
      reader.fail("limits", "width and height must be 8..2048");
  }

  if (const toml::table* references = root["references"].as_table()) {
    for (const auto& [key, node] : *references) {
      const std::string name(key.str());
      const toml::table* table = node.as_table();
      if (!table) reader.fail("references." + name, "must be a table");
      ReferenceShaders shaders;
      shaders.name = name;
      shaders.page = reader.path(reader.text(*table, "references." + name, "page"));
      const std::string vertex = reader.text(*table, "references." + name, "vertex");
      const std::string fragment = reader.text(*table, "references." + name, "fragment");
      if (vertex.empty() || fragment.empty()) reader.fail("references." + name, "needs 'vertex' and 'fragment'");
      if (shaders.page.empty()) {
        shaders.vertex_file = reader.path(vertex);
        shaders.fragment_file = reader.path(fragment);
      } else {
        shaders.vertex_id = vertex;
        shaders.fragment_id = fragment;
      }
      assignment.references[name] = shaders;
    }
  }
  if (const toml::table* accepted = root["accepted"].as_table()) {
    assignment.accepted.name = "accepted";
    assignment.accepted.page = reader.path(reader.text(*accepted, "accepted", "page"));
    assignment.accepted.vertex_id = reader.text(*accepted, "accepted", "vertex");
    assignment.accepted.fragment_id = reader.text(*accepted, "accepted", "fragment");
    assignment.accepted.shared_id = reader.text(*accepted, "accepted", "shared");
    if (assignment.accepted.page.empty() || assignment.accepted.vertex_id.empty() ||
        assignment.accepted.fragment_id.empty())
      reader.fail("accepted", "needs 'page', 'vertex' and 'fragment'");
  }
  if (assignment.references.empty() && assignment.accepted.page.empty())
    reader.fail("references", "the assignment declares no reference shaders");

  if (const toml::table* scenes = root["scenes"].as_table()) {
    for (const auto& [key, node] : *scenes) {
      const std::string name(key.str()), where = "scenes." + name;
      const toml::table* table = node.as_table();
      if (!table) reader.fail(where, "must be a table");
      SceneSpec scene;
      scene.name = name;
      scene.frame = static_cast<int>(reader.number(*table, where, "frame", 0));
      LectureVariation& lecture = scene.lecture;
      lecture.geometry = reader.text(*table, where, "geometry", "torus_knot");
      if (lecture.geometry != "torus_knot" && lecture.geometry != "sphere")
        reader.fail(where + ".geometry", "must be torus_knot or sphere");
      lecture.tubular_segments = reader.number(*table, where, "tubular_segments", 100);
      lecture.radial_segments = reader.number(*table, where, "radial_segments", 20);
      lecture.width_segments = reader.number(*table, where, "width_segments", 32);
      lecture.height_segments = reader.number(*table, where, "height_segments", 16);
      lecture.light_position = reader.vector3(*table, where, "light_position", lecture.light_position);
      lecture.camera_position = reader.vector3(*table, where, "camera_position", *lecture.camera_position);
      assignment.scenes[name] = scene;
    }
  }
  if (!assignment.scenes.count("lecture")) assignment.scenes["lecture"] = SceneSpec{"lecture"};

  const toml::array* tasks = root["tasks"].as_array();
  if (!tasks || tasks->empty()) reader.fail("tasks", "the assignment declares no [[tasks]]");
  std::set<std::string> task_ids;
  for (size_t t = 0; t < tasks->size(); ++t) {
    const toml::table* table = (*tasks)[t].as_table();
    std::string where = "tasks[" + std::to_string(t) + "]";
    if (!table) reader.fail(where, "must be a table");
    Task task;
    task.id = reader.text(*table, where, "id", "task" + std::to_string(t + 1));
    if (!task_ids.insert(task.id).second) reader.fail(where + ".id", "'" + task.id + "' is used twice");
    task.name = reader.text(*table, where, "name", task.id);
    task.reference = reader.text(*table, where, "reference");
    task.models = reader.texts(*table, where, "models");
    static const std::set<std::string> models = {"lambert", "phong", "blinn_phong", "cook_torrance", "toon"};
    for (const std::string& model : task.models)
      if (!models.count(model))
        reader.fail(where + ".models", "unknown model '" + model + "' (lambert, phong, blinn_phong, cook_torrance, toon)");
    if (!task.models.empty() && assignment.accepted.page.empty())
      reader.fail(where + ".models", "an accepted set needs the [accepted] shaders");
    task.shading = reader.text(*table, where, "shading", "either");
    if (task.shading != "either" && task.shading != "per_vertex" && task.shading != "per_fragment")
      reader.fail(where + ".shading", "must be per_vertex, per_fragment or either");
    if (table->get("views")) task.views = reader.texts(*table, where, "views");
    for (const std::string& view : task.views)
      if (view != "eye" && view != "camera") reader.fail(where + ".views", "each view is eye or camera");
    if (const toml::table* hint = (*table)["hint"].as_table())
      for (const auto& [key, node] : *hint) {
        const std::string model(key.str()), at = where + ".hint." + model;
        const toml::table* values = node.as_table();
        if (!values) reader.fail(at, "must be a table of ka, kd, ks, n");
        task.hint[model] = {reader.number(*values, at, "ka", 0), reader.number(*values, at, "kd", 0),
                            reader.number(*values, at, "ks", 0), reader.number(*values, at, "n", 0)};
      }
    if (task.models.empty() && !assignment.references.count(task.reference))
      reader.fail(where + ".reference", "names no [references] entry ('" + task.reference + "')");
    if (const toml::table* find = (*table)["find"].as_table()) {
      const std::string at = where + ".find";
      for (const std::string& pair : reader.texts(*find, at, "ids")) {
        size_t comma = pair.find(',');
        if (comma == std::string::npos) reader.fail(at + ".ids", "each entry is 'VERT_ID,FRAG_ID'");
        task.find.id_pairs.emplace_back(pair.substr(0, comma), pair.substr(comma + 1));
      }
      task.find.vertex_patterns = reader.texts(*find, at, "vertex");
      task.find.fragment_patterns = reader.texts(*find, at, "fragment");
      task.find.file_patterns = reader.texts(*find, at, "files");
      task.find.avoid_patterns = reader.texts(*find, at, "avoid");
      task.find.functions = reader.texts(*find, at, "functions");
    }
    const toml::array* checks = (*table)["checks"].as_array();
    if (!checks || checks->empty()) reader.fail(where + ".checks", "a task needs [[tasks.checks]]");
    for (size_t c = 0; c < checks->size(); ++c) {
      const toml::table* check_table = (*checks)[c].as_table();
      std::string at = where + ".checks[" + std::to_string(c) + "]";
      if (!check_table) reader.fail(at, "must be a table");
      Check check = parse_check(reader, *check_table, at);
      if (check.kind != CheckKind::Compiles && check.kind != CheckKind::Function) {
        if (check.scene.empty()) check.scene = check.kind == CheckKind::PerFragment || check.kind == CheckKind::PerVertex
                                                   ? (assignment.scenes.count("coarse_sphere") ? "coarse_sphere" : "lecture")
                                                   : "lecture";
        if (!assignment.scenes.count(check.scene)) reader.fail(at + ".scene", "names no scene '" + check.scene + "'");
      }
      const bool needs_models = check.kind == CheckKind::Reflection || check.kind == CheckKind::Coefficients ||
                                check.kind == CheckKind::Vectors || check.kind == CheckKind::Quantization ||
                                check.kind == CheckKind::FollowsDiffuse;
      if (needs_models && task.models.empty()) reader.fail(at + ".kind", "this kind of check needs the task's 'models'");
      if (check.kind == CheckKind::Coefficients && task.hint.empty()) reader.fail(at + ".kind", "needs the task's [hint]");
      if (check.references.empty() && task.models.empty()) check.references = {task.reference};
      for (const std::string& name : check.references)
        if (!assignment.references.count(name)) reader.fail(at + ".references", "names no reference '" + name + "'");
      if (check.kind == CheckKind::Function && check.references.empty())
        reader.fail(at + ".references", "a function check needs a reference to compare with");
      task.checks.push_back(check);
    }
    assignment.tasks.push_back(task);
  }
  return assignment;
}

}  // namespace glint::grade
