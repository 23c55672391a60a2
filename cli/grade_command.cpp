// glint grade: marks students' submissions against an assignment file, one
// child process per submission, writing results.json and report.html per
// student, and summary.csv and the class's index.html.
#include <filesystem>
#include <iostream>
#include <memory>

#include <unistd.h>

#include "cli/commands.h"
#include "tools/grade/assignment.h"
#include "tools/grade/batch.h"
#include "tools/scene/scene_input.h"

namespace glint {

namespace {

struct GradeCommand {
  std::string assignment_path;
  std::vector<std::string> submissions;
  std::string out = "grade-results";
  int jobs = 1;
  bool force = false;
  bool together = false;
  bool quiet = false;
  // The hidden one-submission mode a batch runs in each child.
  std::string child_progress, child_images, child_cache;
  size_t child_start = 0;

  int run() {
    if (!child_progress.empty())
      return grade::grade_in_child(assignment_path, submissions, child_progress, child_start, child_images, child_cache);
    grade::Assignment assignment;
    try {
      assignment = grade::load_assignment(assignment_path);
    } catch (const grade::AssignmentError& error) {
      throw UsageError(error.what());
    }
    for (const std::string& path : submissions) {
      std::error_code error;
      if (!std::filesystem::exists(path, error)) throw UsageError("submission '" + path + "' does not exist");
    }
    std::vector<std::vector<std::string>> groups;
    if (together) groups.push_back(submissions);
    else
      for (const std::string& path : submissions) groups.push_back({path});
    grade::BatchOptions options;
    options.assignment_path = assignment_path;
    options.out = out;
    options.jobs = jobs;
    options.force = force;
    options.progress = !quiet && ::isatty(2) && groups.size() > 1;
    std::vector<grade::SubmissionResult> results;
    try {
      std::filesystem::create_directories(out);
      results = grade::grade_jobs(assignment, grade::plan_jobs(groups, out), options);
    } catch (const grade::AssignmentError& error) {
      throw UsageError(error.what());
    } catch (const std::filesystem::filesystem_error& error) {
      throw UsageError(std::string("cannot write the results: ") + error.what());
    }
    bool all_full = true;
    for (const grade::SubmissionResult& result : results) {
      if (!quiet)
        std::cout << result.name << ": " << result.score() << " / " << assignment.max_score()
                  << (result.reused ? "  (reused: nothing it was graded from has changed since " + result.graded_at + ")"
                                    : "")
                  << "\n";
      all_full = all_full && result.score() >= assignment.max_score();
    }
    return all_full ? 0 : 1;
  }
};

}  // namespace

void register_grade_command(CLI::App& app, CommandRegistry& registry) {
  auto state = std::make_shared<GradeCommand>();
  CLI::App* command = app.add_subcommand(
      "grade", "grade students' submissions against an assignment file (exit 0: all full marks, 1: points lost)");
  command->add_option("assignment", state->assignment_path, "ASSIGNMENT.toml (or .json)")->required();
  command->add_option("submissions", state->submissions, "submission folders or pages, one submission each")
      ->required();
  command->add_option("--out", state->out, "folder for results.json, report.html, summary.csv and index.html")
      ->capture_default_str();
  command->add_option("-j,--jobs", state->jobs, "submissions graded at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_flag("--force", state->force,
                    "regrade submissions whose files, assignment and glint are unchanged since they were graded");
  command->add_flag("--together", state->together, "all the given paths are one submission");
  command->add_flag("-q,--quiet", state->quiet, "print no scores and no progress bar");
  command->add_option("--child-progress", state->child_progress)->group("");
  command->add_option("--child-start", state->child_start)->group("");
  command->add_option("--child-images", state->child_images)->group("");
  command->add_option("--child-cache", state->child_cache)->group("");
  registry.add(command, [state] { return state->run(); });
}

}  // namespace glint
