// What grading writes: Gradescope's results.json, a human-readable HTML
// report, the batch's summary CSV, and the one-line records a child process
// hands its parent.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/grade/assignment.h"
#include "tools/grade/grader.h"

namespace glint::grade {

nlohmann::json outcome_to_json(const CheckOutcome& outcome);
CheckOutcome outcome_from_json(const nlohmann::json& record);

struct SubmissionResult {
  std::string name;
  std::string folder;                  // the result's folder, relative to the batch's output folder ("" for itself)
  std::vector<CheckOutcome> outcomes;  // one per check, in the assignment's order
  std::vector<std::string> notes;      // how the shaders were found, unreadable files, restarts
  std::string graded_at;               // when it was graded (UTC, ISO 8601)
  bool reused = false;                 // taken from an earlier run: nothing it was made from has changed
  double score() const;
  double max_score() const;
  double task_score(const std::string& task_id) const;
  int failed_checks() const;  // checks that did not pass
};

// Gradescope's format: score, output, visibility, extra_data {max_score, limits}, tests[] {name,
// score, max_score, output, visibility, status, extra_data {used, pixels}}.
nlohmann::json results_json(const Assignment& assignment, const SubmissionResult& result);
// GitHub Classroom's runner result, which autograding-grading-reporter reads (base64 encoded):
// version 1, status pass or fail, max_score, tests[] {name, status, score, message}.
nlohmann::json classroom_result_json(const Assignment& assignment, const SubmissionResult& result);
std::string report_html(const Assignment& assignment, const SubmissionResult& result);
// One header line, then per submission: name, score, max score, each task's
// score, failed checks, and whether it was graded now or reused.
std::string summary_csv(const Assignment& assignment, const std::vector<SubmissionResult>& results);
// The teacher's page: every student with a score per task and a link to the
// report, sortable by any column, and a histogram of each task's scores.
std::string class_index_html(const Assignment& assignment, const std::vector<SubmissionResult>& results);

// Writes through a temporary file and a rename, so a file is never half written.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace glint::grade
