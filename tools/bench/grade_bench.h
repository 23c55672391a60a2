// glint bench --grade: a whole class graded as a teacher grades it, a whole
// `glint grade -j N` process from start to exit, timed as wall clock.
#pragma once

#include <string>
#include <vector>

namespace glint {

struct GradeBenchOptions {
  std::string assignment;                // assignment.toml
  std::vector<std::string> submissions;  // one folder, page or .zip per student
  int jobs = 2;                          // glint grade -j
  int runs = 3;                          // the median of these is reported
};

struct GradeBenchmark {
  std::string assignment;
  size_t submissions = 0;
  int jobs = 0;
  std::vector<double> run_seconds;  // each run's wall time, in order
  double median_seconds = 0;
};

// Runs glint grade `runs` times, each into a fresh output folder of the
// bench's own (so no run reuses another's reference frames). A grade that
// exits with 0 (all passed) or 1 (some checks failed) counts; any other exit
// throws std::runtime_error naming it and the command to run. A missing
// assignment or submission throws UsageError before anything runs.
GradeBenchmark run_grade_bench(const GradeBenchOptions& options);

std::string format_grade_bench_table(const GradeBenchmark& bench);
// {"grade": {"assignment", "submissions", "jobs", "run_seconds": [...], "median_seconds", "times"}}
std::string format_grade_bench_json(const GradeBenchmark& bench);

// One sentence: what the grade row times.
extern const char* const kGradeBenchTimes;

}  // namespace glint
