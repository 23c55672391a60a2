// glint bench: the interpreter's frame time against Mesa's drivers (tools/bench/bench.h).
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "tools/scene/reference_input.h"
#include "tools/bench/bench.h"
#include "tools/bench/grade_bench.h"
#include "tools/scene/terminal.h"

namespace glint {

namespace {

struct BenchCommand {
  BenchOptions bench;
  bool json = false;
  std::string measure_driver;  // hidden: the child mode timing one driver
  std::string tessellation;    // hidden: the child mode's torus knot segments
  GradeBenchOptions grade;     // with --grade, the positionals are the submissions
  CLI::App* app = nullptr;

  int run() {
    if (!grade.assignment.empty()) {
      // The assignment fixes the sizes, scenes and limits; a frame option
      // given with --grade would change nothing, so it is refused.
      for (const CLI::Option* option : app->get_options())
        if (option->count() > 0 && option->get_name() != "scenes" && option->get_name() != "--grade" &&
            option->get_name() != "--jobs" && option->get_name() != "--json" && option->get_name() != "--quiet")
          throw UsageError(option->get_name() + " does not apply to --grade: glint grade takes the size, scenes and "
                           "limits from the assignment; --jobs and --json do");
      grade.submissions = bench.inputs;
      const GradeBenchmark result = run_grade_bench(grade);
      std::cout << (json ? format_grade_bench_json(result) : format_grade_bench_table(result));
      return 0;
    }
    if (app->get_option("--jobs")->count() > 0) throw UsageError("--jobs goes with --grade");
    if (!measure_driver.empty()) {
      std::cout << nlohmann::json{{"frame_ms", time_driver_here(bench, measure_driver, tessellation)}}.dump() << "\n";
      return 0;
    }
    const BenchResult result = run_bench(bench);
    if (!bench.scene.quiet)
      for (const std::string& warning : result.warnings) print_warning(warning);
    std::cout << (json ? format_bench_json(result.scenes, result.series)
                       : format_bench_table(result.scenes, result.series));
    return 0;
  }
};

}  // namespace

void register_bench_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<BenchCommand>();
  CLI::App* bench_app = app.add_subcommand(
      "bench",
      "measure the interpreter's frame time against Mesa's llvmpipe and softpipe (same size and threads), with\n"
      "  parse, one-pixel trace and memory costs. With no scene: the lecture scene with the lecture's Phong shading");
  std::string columns = "What each measurement times (the JSON field in brackets):\n";
  for (const BenchColumn& column : bench_columns())
    columns += "  " + std::string(column.label) + " (" + column.field + "): " + column.times + ".\n";
  bench_app->footer(columns);
  add_scene_options(*bench_app, command->bench.scene);
  // Several scenes, where render takes one.
  if (CLI::Option* single = bench_app->get_option_no_throw("scene")) bench_app->remove_option(single);
  bench_app->add_option("scenes", command->bench.inputs, "SCENE.json or PAGE.html[#VERT_ID,FRAG_ID], one or more");
  bench_app->add_option("--frames", command->bench.frames, "timed frames per measurement (the median is shown)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_app->add_option("--threads", command->bench.threads, "threads of the interpreter and of llvmpipe (LP_NUM_THREADS)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  bench_app->add_flag("--json", command->json, "machine-readable output");
  bench_app->add_flag("--scaling", command->bench.scaling,
                      "also frame time against resolution (250..2000 square) and torus knot tessellation "
                      "(50x10..800x160)");
  bench_app->add_option("--grade", command->grade.assignment,
                        "time grading instead: the scenes are then submissions, graded against this assignment.toml "
                        "(whole grade process: " + std::string(kGradeBenchTimes) + ")");
  bench_app->add_option("--jobs", command->grade.jobs, "with --grade: glint grade's -j")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  bench_app->add_option("--measure-driver", command->measure_driver)
      ->group("")
      ->check(CLI::IsMember(reference_driver_names()));
  bench_app->add_option("--tessellation", command->tessellation)->group("");
  command->app = bench_app;
  registry.add(bench_app, [command] { return command->run(); });
}

}  // namespace glint
