// glint grade: marks students' submissions against an assignment file, one
// child process per submission, writing results.json and report.html per
// student, and summary.csv and the class's index.html; --shard K/N grades
// one share of the class. `glint grade merge` puts shards together, and
// `glint grade package` makes an assignment ready for Gradescope or GitHub
// Classroom.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <unistd.h>

#include "cli/commands.h"
#include "tools/grade/assignment.h"
#include "tools/grade/batch.h"
#include "tools/grade/child_spawner.h"
#include "tools/grade/merge.h"
#include "tools/grade/package.h"
#include "tools/grade/shard.h"
#include "tools/scene/scene_input.h"

namespace glint {

namespace {

// Prints each student's score; 0 when every one has full marks, else 1.
int report_scores(const std::vector<grade::SubmissionResult>& results, double max_score, bool quiet) {
  bool all_full = true;
  for (const grade::SubmissionResult& result : results) {
    if (!quiet)
      std::cout << result.name << ": " << result.score() << " / " << max_score
                << (result.reused ? "  (reused: nothing it was graded from has changed since " + result.graded_at + ")"
                                  : "")
                << "\n";
    all_full = all_full && result.score() >= max_score;
  }
  return all_full ? 0 : 1;
}

grade::Assignment load_for_command(const std::string& path) {
  try {
    return grade::load_assignment(path);
  } catch (const grade::AssignmentError& error) {
    throw UsageError(error.what());
  }
}

struct GradeCommand {
  std::string assignment_path;
  std::vector<std::string> submissions;
  std::string out = "grade-results";
  int jobs = 1;
  bool force = false;
  bool together = false;
  bool quiet = false;
  std::string shard;
  std::string classroom_result;
  // The hidden one-submission mode a batch runs in each child.
  std::string child_progress, child_images, child_cache;
  size_t child_start = 0;
  // The hidden mode that forks those children: the batch's end of a socket.
  int child_spawner = -1;
  // glint grade merge SHARD_OUT…
  CLI::App* merge = nullptr;
  std::vector<std::string> shard_folders;
  std::string merge_out = "grade-results";
  bool merge_quiet = false;
  // glint grade package ASSIGNMENT
  CLI::App* package = nullptr;
  std::string package_assignment, gradescope_zip, classroom_folder, source;

  int run() {
    if (merge->parsed()) return run_merge();
    if (package->parsed()) return run_package();
    if (child_spawner >= 0) return grade::serve_children(assignment_path, child_spawner);
    if (!child_progress.empty())
      return grade::grade_in_child(assignment_path, submissions, child_progress, child_start, child_images, child_cache);
    if (assignment_path.empty() || submissions.empty())
      throw UsageError("give the assignment file and the submissions (glint grade ASSIGNMENT SUBMISSION…; "
                       "see also glint grade merge and glint grade package)");
    const grade::Assignment assignment = load_for_command(assignment_path);
    for (const std::string& path : submissions) {
      std::error_code error;
      if (!std::filesystem::exists(path, error)) throw UsageError("submission '" + path + "' does not exist");
    }
    std::vector<std::vector<std::string>> groups;
    if (together) groups.push_back(submissions);
    else
      for (const std::string& path : submissions) groups.push_back({path});
    if (!classroom_result.empty() && groups.size() != 1)
      throw UsageError("--classroom-result reports one submission; give one (or --together)");
    grade::BatchOptions options;
    options.assignment_path = assignment_path;
    options.out = out;
    options.jobs = jobs;
    options.force = force;
    options.progress = !quiet && ::isatty(2) && groups.size() > 1;
    if (!shard.empty()) {
      try {
        options.shard = grade::parse_shard(shard);
      } catch (const std::invalid_argument& error) {
        throw UsageError(error.what());
      }
    }
    std::vector<grade::SubmissionResult> results;
    try {
      std::filesystem::create_directories(out);
      results = grade::grade_jobs(assignment, grade::plan_jobs(groups, out), options);
      if (!classroom_result.empty() && !results.empty())
        grade::write_text_file(classroom_result, grade::classroom_result_json(assignment, results.front()).dump(2) + "\n");
    } catch (const grade::AssignmentError& error) {
      throw UsageError(error.what());
    } catch (const std::filesystem::filesystem_error& error) {
      throw UsageError(std::string("cannot write the results: ") + error.what());
    }
    if (!quiet && options.shard.count > 1)
      std::cerr << "shard " << options.shard.text() << ": " << results.size() << " of " << groups.size()
                << " submissions; merge the shards' folders with glint grade merge\n";
    return report_scores(results, assignment.max_score(), quiet);
  }

  int run_merge() {
    grade::MergedClass merged;
    try {
      merged = grade::merge_shards(shard_folders, merge_out);
    } catch (const grade::MergeError& error) {
      throw UsageError(error.what());
    } catch (const std::filesystem::filesystem_error& error) {
      throw UsageError(std::string("cannot write the merged results: ") + error.what());
    }
    if (!merge_quiet)
      std::cerr << "merged " << merged.shards << " shard" << (merged.shards == 1 ? "" : "s") << ": "
                << merged.results.size() << " submissions into " << merge_out << "\n";
    return report_scores(merged.results, merged.assignment.max_score(), merge_quiet);
  }

  int run_package() {
    if (gradescope_zip.empty() && classroom_folder.empty())
      throw UsageError("say what to package for: --gradescope OUT.zip, --github-classroom DIR, or both");
    const grade::Assignment assignment = load_for_command(package_assignment);
    try {
      const std::string glint_source = grade::find_glint_source(source);
      std::vector<grade::PackageSummary> written;
      if (!gradescope_zip.empty()) {
        written.push_back(grade::write_gradescope_package(assignment, glint_source, gradescope_zip));
        std::cout << "wrote " << gradescope_zip << "\n";
      }
      if (!classroom_folder.empty()) {
        written.push_back(grade::write_github_classroom_package(assignment, glint_source, classroom_folder));
        std::cout << "wrote " << classroom_folder << "/.github/\n";
      }
      for (const grade::PackageSummary& summary : written) {
        std::cout << "  " << summary.assignment_files << " assignment files, " << summary.source_files
                  << " files of glint's source (" << glint_source << ")\n";
        for (const std::string& note : summary.notes) std::cout << "  " << note << "\n";
      }
    } catch (const grade::PackageError& error) {
      throw UsageError(error.what());
    } catch (const std::filesystem::filesystem_error& error) {
      throw UsageError(std::string("cannot write the package: ") + error.what());
    }
    return 0;
  }
};

}  // namespace

void register_grade_command(CLI::App& app, CommandRegistry& registry) {
  auto state = std::make_shared<GradeCommand>();
  CLI::App* command = app.add_subcommand(
      "grade", "grade students' submissions against an assignment file (exit 0: all full marks, 1: points lost)");
  // Not required by the parser: `glint grade merge` and `glint grade package` have none.
  command->add_option("assignment", state->assignment_path, "ASSIGNMENT.toml (or .json)");
  command->add_option("submissions", state->submissions, "submission folders or pages, one submission each");
  command->add_option("--out", state->out, "folder for results.json, report.html, summary.csv and index.html")
      ->capture_default_str();
  command->add_option("-j,--jobs", state->jobs, "submissions graded at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_flag("--force", state->force,
                    "regrade submissions whose files, assignment and glint are unchanged since they were graded");
  command->add_flag("--together", state->together, "all the given paths are one submission");
  command->add_flag("-q,--quiet", state->quiet, "print no scores and no progress bar");
  command->add_option("--shard", state->shard,
                      "K/N: grade the K-th of N shares of the submissions, the same share on every machine; "
                      "merge the shares with glint grade merge");
  command->add_option("--classroom-result", state->classroom_result,
                      "also write one submission's result as GitHub Classroom's runner result (JSON)");
  command->add_option("--child-progress", state->child_progress)->group("");
  command->add_option("--child-start", state->child_start)->group("");
  command->add_option("--child-images", state->child_images)->group("");
  command->add_option("--child-cache", state->child_cache)->group("");
  command->add_option("--child-spawner", state->child_spawner)->group("");

  state->merge = command->add_subcommand(
      "merge", "merge the --out folders of glint grade --shard K/N into one, as one unsharded run writes it");
  state->merge->add_option("shards", state->shard_folders, "the shards' --out folders")->required();
  state->merge->add_option("--out", state->merge_out, "folder for the merged results")->capture_default_str();
  state->merge->add_flag("-q,--quiet", state->merge_quiet, "print no scores");

  state->package = command->add_subcommand(
      "package", "write an assignment, its references and glint's source as a Gradescope autograder zip or "
                 "a GitHub Classroom workflow");
  state->package->add_option("assignment", state->package_assignment, "ASSIGNMENT.toml (or .json)")->required();
  state->package->add_option("--gradescope", state->gradescope_zip, "write Gradescope's autograder zip here");
  state->package->add_option("--github-classroom", state->classroom_folder,
                             "write .github/ (workflow, grading script, assignment, glint) into this repository folder");
  state->package->add_option("--source", state->source,
                             "glint's source folder (default: the checkout this glint was built in)");
  registry.add(command, [state] { return state->run(); });
}

}  // namespace glint
