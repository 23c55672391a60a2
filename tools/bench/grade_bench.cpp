#include "tools/bench/grade_bench.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "runtime/compare.h"
#include "tools/bench/child_process.h"
#include "tools/scene/scene_input.h"
#include "tools/scene/scratch_folder.h"

namespace glint {

const char* const kGradeBenchTimes =
    "a whole glint grade -j JOBS process of every submission given, from start to exit, into a fresh output folder "
    "(so it draws the reference frames again, as a teacher's first run does); the median of three runs";

namespace {

std::string shown_command(const std::vector<std::string>& arguments) {
  std::string text = "glint";
  for (size_t i = 1; i < arguments.size(); ++i) text += " " + arguments[i];
  return text;
}

}  // namespace

GradeBenchmark run_grade_bench(const GradeBenchOptions& options) {
  if (options.submissions.empty())
    throw UsageError("--grade needs the submissions to grade, e.g. glint bench --grade assignment.toml submissions/*/");
  if (!std::filesystem::is_regular_file(options.assignment))
    throw UsageError("cannot read the assignment '" + options.assignment + "'");
  for (const std::string& submission : options.submissions)
    if (!std::filesystem::exists(submission)) throw UsageError("no submission at '" + submission + "'");
  GradeBenchmark bench;
  bench.assignment = options.assignment;
  bench.submissions = options.submissions.size();
  bench.jobs = options.jobs;
  ScratchFolder folder("glint-bench-grade");
  for (int run = 0; run < options.runs; ++run) {
    std::vector<std::string> arguments = {own_executable_path(), "grade", options.assignment};
    arguments.insert(arguments.end(), options.submissions.begin(), options.submissions.end());
    const std::string out = folder.path() + "/run" + std::to_string(run);
    arguments.insert(arguments.end(), {"-j", std::to_string(options.jobs), "-q", "--out", out});
    const ChildOutcome outcome = run_child(arguments, true, true);
    if (outcome.exit_code != 0 && outcome.exit_code != 1) {
      arguments.back() = "OUT";
      throw std::runtime_error("glint grade exited with " + std::to_string(outcome.exit_code) +
                               ", so the class could not be timed; run it to see why: " + shown_command(arguments));
    }
    bench.run_seconds.push_back(outcome.wall_ms / 1000.0);
  }
  bench.median_seconds = median(bench.run_seconds);
  return bench;
}

std::string format_grade_bench_table(const GradeBenchmark& bench) {
  char line[200];
  std::string out = bench.assignment + "\n";
  std::snprintf(line, sizeof line, "  %zu submission(s), glint grade -j %d, median of %zu run(s)\n", bench.submissions,
                bench.jobs, bench.run_seconds.size());
  out += line;
  std::snprintf(line, sizeof line, "  whole grade process  %8.2f s   per submission %8.1f ms   runs", bench.median_seconds,
                bench.submissions ? bench.median_seconds * 1000.0 / double(bench.submissions) : 0.0);
  out += line;
  for (double seconds : bench.run_seconds) {
    std::snprintf(line, sizeof line, " %.2f", seconds);
    out += line;
  }
  out += " s\n\nwhat it times:\n  whole grade process: " + std::string(kGradeBenchTimes) + ".\n";
  return out;
}

std::string format_grade_bench_json(const GradeBenchmark& bench) {
  nlohmann::json grade = {{"assignment", bench.assignment},   {"submissions", bench.submissions},
                          {"jobs", bench.jobs},               {"run_seconds", bench.run_seconds},
                          {"median_seconds", bench.median_seconds}, {"times", kGradeBenchTimes}};
  return nlohmann::json{{"grade", grade}}.dump(2) + "\n";
}

}  // namespace glint
