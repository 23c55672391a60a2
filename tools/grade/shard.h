// Grading one class on several machines. `--shard K/N` grades the
// submissions whose student name (the path below the submissions' common
// folder, or the repository owner) hashes to K of N: the same share on every
// machine, whatever order a directory lists them in. Every run leaves a
// record (.grade_run.json) of what it graded, against which assignment and
// with which glint, from which `glint grade merge` puts the class together.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tools/grade/assignment.h"

namespace glint::grade {

struct Shard {
  int index = 1;  // K, from 1
  int count = 1;  // N
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "K/N" with 1 <= K <= N; throws std::invalid_argument with a one-line message.
Shard parse_shard(const std::string& text);

// Whether the student of this name is graded in `shard`.
bool shard_holds(const Shard& shard, const std::string& student);

// What one run of glint grade graded: the file below its --out folder.
struct RunRecord {
  static constexpr const char* kFile = ".grade_run.json";
  std::string assignment_name;
  // The assignment's files, relative to its folder, and their hashes.
  std::vector<std::pair<std::string, std::string>> assignment_files;
  // The tasks as summary.csv and index.html show them: id, name, each check's points.
  struct TaskPoints {
    std::string id, name;
    std::vector<double> points;
  };
  std::vector<TaskPoints> tasks;
  std::string program;  // the hash of the glint that graded
  Shard shard;
  size_t class_size = 0;   // submissions in the whole class, every shard's
  std::string class_hash;  // of their names in the order they were given
  struct Entry {
    size_t index = 0;    // position in the whole class
    std::string name;    // the student
    std::string folder;  // below the output folder; "" for the folder itself
    bool reused = false;
  };
  std::vector<Entry> graded;  // in class order
};

// The record's assignment part, from the assignment itself.
RunRecord record_of_assignment(const Assignment& assignment);
// An assignment with just what summary.csv and index.html read (name, tasks, points).
Assignment assignment_of_record(const RunRecord& record);

void write_run_record(const std::string& folder, const RunRecord& record);
// Throws std::runtime_error naming the folder when there is no record or it is not one.
RunRecord read_run_record(const std::string& folder);

}  // namespace glint::grade
