// glint grade merge: the --out folders of the shards of one class (glint
// grade --shard K/N) put together into one, as an unsharded run would have
// written it: every student's results, one summary.csv and one index.html.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "tools/grade/assignment.h"
#include "tools/grade/report.h"

namespace glint::grade {

// Shards that do not make one class, or cannot be read; `what()` is one line. Exit code 2.
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MergedClass {
  Assignment assignment;                 // its name and tasks, as the shards recorded them
  std::vector<SubmissionResult> results;  // in the class's order
  int shards = 0;
};

// Refuses shards graded against different assignments or by different glint
// programs, of different splits or lists of submissions, given twice,
// missing, or overlapping, and any shard that lacks a student's result.
MergedClass merge_shards(const std::vector<std::string>& shard_folders, const std::string& out);

}  // namespace glint::grade
