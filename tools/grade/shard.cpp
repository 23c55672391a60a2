#include "tools/grade/shard.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tools/grade/fingerprint.h"
#include "tools/grade/report.h"

namespace glint::grade {

namespace {

namespace fs = std::filesystem;

constexpr int kRecordFormat = 1;

bool parse_count(const std::string& text, int& value) {
  if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  value = std::stoi(text);
  return true;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !parse_count(text.substr(0, slash), shard.index) ||
      !parse_count(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count)
    throw std::invalid_argument("--shard takes K/N with 1 <= K <= N (e.g. 3/8), not '" + text + "'");
  return shard;
}

bool shard_holds(const Shard& shard, const std::string& student) {
  // FNV-1a's low bits follow the last bytes too closely (alice1, alice2, …);
  // a 64-bit finalizer (splitmix64's) spreads every byte over all of them.
  uint64_t hash = hash_bytes(kHashSeed, student);
  hash = (hash ^ (hash >> 30)) * 0xbf58476d1ce4e5b9ull;
  hash = (hash ^ (hash >> 27)) * 0x94d049bb133111ebull;
  hash ^= hash >> 31;
  return static_cast<int>(hash % static_cast<uint64_t>(shard.count)) == shard.index - 1;
}

RunRecord record_of_assignment(const Assignment& assignment) {
  RunRecord record;
  record.assignment_name = assignment.name;
  record.assignment_files = assignment_fingerprints(assignment);
  for (const Task& task : assignment.tasks) {
    RunRecord::TaskPoints points{task.id, task.name, {}};
    for (const Check& check : task.checks) points.points.push_back(check.points);
    record.tasks.push_back(points);
  }
  record.program = program_fingerprint();
  return record;
}

Assignment assignment_of_record(const RunRecord& record) {
  Assignment assignment;
  assignment.name = record.assignment_name;
  for (const RunRecord::TaskPoints& points : record.tasks) {
    Task task;
    task.id = points.id;
    task.name = points.name;
    for (double value : points.points) {
      Check check;
      check.points = value;
      task.checks.push_back(check);
    }
    assignment.tasks.push_back(task);
  }
  return assignment;
}

void write_run_record(const std::string& folder, const RunRecord& record) {
  nlohmann::json files = nlohmann::json::array(), tasks = nlohmann::json::array(), graded = nlohmann::json::array();
  for (const auto& [file, hash] : record.assignment_files) files.push_back({{"file", file}, {"hash", hash}});
  for (const RunRecord::TaskPoints& task : record.tasks)
    tasks.push_back({{"id", task.id}, {"name", task.name}, {"points", task.points}});
  for (const RunRecord::Entry& entry : record.graded)
    graded.push_back({{"index", entry.index}, {"name", entry.name}, {"folder", entry.folder}, {"reused", entry.reused}});
  const nlohmann::json json = {{"format", kRecordFormat},
                               {"assignment", {{"name", record.assignment_name}, {"files", files}, {"tasks", tasks}}},
                               {"program", record.program},
                               {"shard", record.shard.text()},
                               {"class", {{"size", record.class_size}, {"hash", record.class_hash}}},
                               {"graded", graded}};
  write_text_file((fs::path(folder) / RunRecord::kFile).string(),
                  json.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

RunRecord read_run_record(const std::string& folder) {
  const std::string path = (fs::path(folder) / RunRecord::kFile).string();
  std::error_code error;
  if (!fs::is_regular_file(path, error))
    throw std::runtime_error("'" + folder + "' holds no record of a glint grade run (" + RunRecord::kFile +
                             "): give the --out folders that glint grade --shard K/N wrote");
  try {
    const nlohmann::json json = nlohmann::json::parse(read_file_bytes(path));
    if (json.at("format").get<int>() != kRecordFormat)
      throw std::runtime_error("format " + std::to_string(json.at("format").get<int>()) + ", this glint reads format " +
                               std::to_string(kRecordFormat));
    RunRecord record;
    const nlohmann::json& assignment = json.at("assignment");
    record.assignment_name = assignment.at("name").get<std::string>();
    for (const nlohmann::json& file : assignment.at("files"))
      record.assignment_files.emplace_back(file.at("file").get<std::string>(), file.at("hash").get<std::string>());
    for (const nlohmann::json& task : assignment.at("tasks"))
      record.tasks.push_back({task.at("id").get<std::string>(), task.at("name").get<std::string>(),
                              task.at("points").get<std::vector<double>>()});
    record.program = json.at("program").get<std::string>();
    record.shard = parse_shard(json.at("shard").get<std::string>());
    record.class_size = json.at("class").at("size").get<size_t>();
    record.class_hash = json.at("class").at("hash").get<std::string>();
    for (const nlohmann::json& entry : json.at("graded"))
      record.graded.push_back({entry.at("index").get<size_t>(), entry.at("name").get<std::string>(),
                               entry.at("folder").get<std::string>(), entry.at("reused").get<bool>()});
    return record;
  } catch (const std::exception& failure) {
    throw std::runtime_error("'" + path + "' is not a record glint grade wrote: " + failure.what());
  }
}

}  // namespace glint::grade
