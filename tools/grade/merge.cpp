#include "tools/grade/merge.h"

#include <filesystem>
#include <map>
#include <set>

#include "tools/grade/batch.h"
#include "tools/grade/shard.h"

namespace glint::grade {

namespace {

namespace fs = std::filesystem;

struct ShardRun {
  std::string folder;
  RunRecord record;
  std::string label() const { return "shard " + record.shard.text() + " ('" + folder + "')"; }
};

// The first way `other` was graded against another assignment than `first`, or "".
std::string assignment_difference(const RunRecord& first, const RunRecord& other) {
  std::map<std::string, std::string> files(first.assignment_files.begin(), first.assignment_files.end());
  for (const auto& [file, hash] : other.assignment_files) {
    auto found = files.find(file);
    if (found == files.end()) return "it has " + file + ", the other has not";
    if (found->second != hash) return file + " differs";
    files.erase(found);
  }
  if (!files.empty()) return "it lacks " + files.begin()->first;
  return "";
}

void check_same_class(const ShardRun& first, const ShardRun& other) {
  const std::string against = " than " + first.label();
  const std::string difference = assignment_difference(first.record, other.record);
  if (!difference.empty())
    throw MergeError(other.label() + " was graded against another assignment" + against + ": " + difference +
                     "; grade every shard with the same assignment files");
  if (other.record.program != first.record.program)
    throw MergeError(other.label() + " was graded by another glint program" + against + " (" + other.record.program +
                     " and " + first.record.program + "); grade every shard with one build of glint");
  if (other.record.shard.count != first.record.shard.count)
    throw MergeError(other.label() + " splits the class in " + std::to_string(other.record.shard.count) + ", " +
                     first.label() + " in " + std::to_string(first.record.shard.count) + "; merge the shards of one split");
  if (other.record.class_size != first.record.class_size || other.record.class_hash != first.record.class_hash)
    throw MergeError(other.label() + " was graded from another list of submissions" + against + " (" +
                     std::to_string(other.record.class_size) + " and " + std::to_string(first.record.class_size) +
                     " given); give every shard the same submissions in the same order (with LC_ALL=C, a shell "
                     "glob sorts alike everywhere)");
}

bool same_folder(const std::string& a, const std::string& b) {
  std::error_code error;
  return fs::equivalent(a, b, error);
}

void copy_entry(const fs::path& from, const fs::path& to) {
  std::error_code error;
  if (!fs::exists(from, error)) return;
  fs::remove_all(to, error);
  fs::create_directories(to.parent_path());
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

}  // namespace

MergedClass merge_shards(const std::vector<std::string>& shard_folders, const std::string& out) {
  if (shard_folders.empty()) throw MergeError("give the --out folders of the shards to merge");
  std::vector<ShardRun> runs;
  for (const std::string& folder : shard_folders) {
    if (same_folder(folder, out))
      throw MergeError("the merged output '" + out + "' is also a shard's folder; give --out another folder");
    try {
      runs.push_back({folder, read_run_record(folder)});
    } catch (const std::runtime_error& error) {
      throw MergeError(error.what());
    }
  }
  std::map<int, const ShardRun*> by_index;
  for (const ShardRun& run : runs) {
    check_same_class(runs.front(), run);
    auto [at, fresh] = by_index.emplace(run.record.shard.index, &run);
    if (!fresh)
      throw MergeError("shard " + run.record.shard.text() + " is given twice: '" + at->second->folder + "' and '" +
                       run.folder + "'");
  }
  const int count = runs.front().record.shard.count;
  std::string missing;
  int missing_count = 0;
  for (int index = 1; index <= count; ++index)
    if (!by_index.count(index)) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(index) + "/" + std::to_string(count);
      ++missing_count;
    }
  if (missing_count == 1)
    throw MergeError("shard " + missing + " is missing: grade it with glint grade --shard " + missing + " and merge all " +
                     std::to_string(count));
  if (missing_count > 1)
    throw MergeError("shards " + missing + " are missing: grade each with glint grade --shard K/" + std::to_string(count) +
                     " and merge all " + std::to_string(count));

  // Every student once: the shards' records together must cover the class.
  const size_t size = runs.front().record.class_size;
  std::vector<const RunRecord::Entry*> entries(size, nullptr);
  std::vector<const ShardRun*> owner(size, nullptr);
  for (const ShardRun& run : runs)
    for (const RunRecord::Entry& entry : run.record.graded) {
      if (entry.index >= size)
        throw MergeError(run.label() + " lists a submission at " + std::to_string(entry.index + 1) + " of a class of " +
                         std::to_string(size));
      if (entries[entry.index])
        throw MergeError(entry.name + " was graded in " + owner[entry.index]->label() + " and in " + run.label() +
                         ": the shards overlap");
      entries[entry.index] = &entry;
      owner[entry.index] = &run;
    }
  for (size_t index = 0; index < size; ++index)
    if (!entries[index])
      throw MergeError("submission " + std::to_string(index + 1) + " of " + std::to_string(size) +
                       " is in no shard's record; grade its shard again");

  MergedClass merged;
  merged.assignment = assignment_of_record(runs.front().record);
  merged.shards = count;
  RunRecord record = runs.front().record;
  record.shard = Shard{};
  record.graded.clear();
  fs::create_directories(out);
  for (size_t index = 0; index < size; ++index) {
    const RunRecord::Entry& entry = *entries[index];
    const fs::path from = fs::path(owner[index]->folder) / entry.folder;
    SubmissionResult result;
    std::string key, identity;
    if (!read_finished(from.string(), result, key, identity))
      throw MergeError(owner[index]->label() + " lists " + entry.name + " but holds no result of theirs in '" +
                       from.string() + "'; grade the shard again");
    result.name = entry.name;
    result.folder = entry.folder;
    result.reused = entry.reused;
    for (const std::string& name : submission_output_entries()) copy_entry(from / name, fs::path(out) / entry.folder / name);
    merged.results.push_back(std::move(result));
    record.graded.push_back(entry);
  }
  write_class_files(merged.assignment, out, merged.results, record);
  return merged;
}

}  // namespace glint::grade
