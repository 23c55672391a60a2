// Grading many submissions: each in a child process of glint itself (a
// hidden one-submission mode) under the assignment's [limits] (wall clock
// per check and per submission, address space, output size), so one
// submission's crash, endless loop or flood of output never touches the
// others. Finished submissions are kept and skipped on the next run unless
// forced; a run may grade one shard of the class.
#pragma once

#include <string>
#include <vector>

#include "tools/grade/assignment.h"
#include "tools/grade/report.h"
#include "tools/grade/shard.h"

namespace glint::grade {

struct SubmissionJob {
  size_t index = 0;                // its place among all the submissions given
  std::string name;                // the student: the path below the submissions' common folder, or the repository owner
  std::vector<std::string> paths;  // the folder or pages it is made of
  std::string identity;            // their absolute paths: whose result a folder holds
  std::string folder;              // where its results go
  std::string relative_folder;     // the same below the output folder; "" for the output folder itself
};

struct BatchOptions {
  std::string assignment_path;
  std::string out;       // output folder
  int jobs = 1;
  bool force = false;    // regrade finished submissions too
  bool progress = false; // draw a progress bar on stderr
  Shard shard;           // the share of the jobs this run grades
};

// The jobs for the given submissions: one folder each under `out`, named
// for the student, or `out` itself when there is only one.
std::vector<SubmissionJob> plan_jobs(const std::vector<std::vector<std::string>>& submissions, const std::string& out);

// Grades the jobs of `options.shard` (every job when unsharded), writes each
// one's results.json, report.html and images, then summary.csv, index.html
// and the run's record (.grade_run.json) for those jobs. A job whose folder
// holds the result of the same submission (every file discovery reads),
// assignment and glint is not graded again, and its result says it was
// reused. Returns the results of the graded jobs in job order.
std::vector<SubmissionResult> grade_jobs(const Assignment& assignment, const std::vector<SubmissionJob>& jobs,
                                         const BatchOptions& options);

// The files one submission's results are made of, in its folder.
const std::vector<std::string>& submission_output_entries();

// The result a submission's folder holds (its .grade_state.json), with
// the key and identity it was filed under; false when there is none.
bool read_finished(const std::string& folder, SubmissionResult& result, std::string& key, std::string& identity);

// summary.csv and index.html of `results`, and the run's record.
void write_class_files(const Assignment& assignment, const std::string& out,
                       const std::vector<SubmissionResult>& results, const RunRecord& record);

// A grading child's environment: the parent's, with glibc's malloc told to
// back the heap with transparent huge pages (glibc.malloc.hugetlb=1) and to
// keep it (trim and mmap thresholds of 1 GiB and 32 MiB), ahead of any
// GLIBC_TUNABLES the user set, which win. A child's frames and captures grow
// its heap by tens of megabytes, and each 4 KiB page's first touch is a
// fault: on a virtual machine some 13,000 of them took a third of a child's
// time, and about 1,200 are left. Only a hint: without THP the pages stay small.
std::vector<std::string> child_environment(const char* const* parent);

// The hidden child mode: grades one submission from check `first_index` on,
// appending one JSON record a line to `progress_file`. Returns the exit code.
int grade_in_child(const std::string& assignment_path, const std::vector<std::string>& paths,
                   const std::string& progress_file, size_t first_index, const std::string& image_folder,
                   const std::string& cache_folder);
// The same for an assignment already loaded (a spawner's child).
int grade_in_child(const Assignment& assignment, const std::vector<std::string>& paths,
                   const std::string& progress_file, size_t first_index, const std::string& image_folder,
                   const std::string& cache_folder);

}  // namespace glint::grade
