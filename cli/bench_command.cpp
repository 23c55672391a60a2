// glint bench: the interpreter's frame time against Mesa's llvmpipe and
// softpipe at the same size and thread count, with parse, trace and memory
// costs. Each driver runs in a child glint process (a hidden mode of this
// command), since Mesa fixes the driver and its threads once per process.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "tools/bench/child_process.h"
#include "tools/bench/measure.h"
#include "tools/bench/report.h"
#include "cli/commands.h"
#include "tools/scene/scene_input.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

namespace {

constexpr const char* kPhongSample = "samples/w06_task2_phong.html";
constexpr const char* kPhongShaders = "#phong.vert,phong_phong.frag";

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports kilobytes
}

// The lecture's Phong-shading sample next to the build directory, where the
// source tree keeps it; empty when this glint runs from elsewhere.
std::string find_phong_sample() {
  std::error_code error;
  const std::filesystem::path executable = own_executable_path();
  for (const std::filesystem::path& root : {executable.parent_path().parent_path(), executable.parent_path()}) {
    const std::filesystem::path candidate = root / kPhongSample;
    if (std::filesystem::is_regular_file(candidate, error)) return candidate.string() + kPhongShaders;
  }
  return {};
}

struct Tessellation {
  int tubular = 0, radial = 0;  // 0: the scene's own
};

Tessellation parse_tessellation(const std::string& text) {
  Tessellation tessellation;
  if (text.empty()) return tessellation;
  const size_t x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    tessellation.tubular = std::stoi(text.substr(0, x));
    tessellation.radial = std::stoi(text.substr(x + 1));
  } catch (const std::exception&) {
    throw UsageError("--tessellation '" + text + "': expected TUBULARxRADIAL, e.g. 100x20");
  }
  if (tessellation.tubular < 3 || tessellation.radial < 3 || tessellation.tubular > 4000 || tessellation.radial > 4000)
    throw UsageError("--tessellation '" + text + "': segments must be 3..4000");
  return tessellation;
}

struct BenchCommand {
  SceneOptions scene;  // the shared options; `input` is set per scene
  std::vector<std::string> inputs;
  int frames = 5;
  int threads = std::max(1u, std::thread::hardware_concurrency());
  bool json = false;
  bool scaling = false;
  std::string measure_driver;  // hidden: the child mode timing one driver
  std::string tessellation;    // hidden: the child mode's torus knot segments

  int run() {
    if (!measure_driver.empty()) return run_driver_child();
    std::vector<std::string> scenes = inputs;
    if (scenes.empty()) scenes.push_back(find_phong_sample());  // empty: the embedded lecture shaders

    std::vector<SceneBenchmark> results;
    std::vector<ScalingSeries> series;
    for (const std::string& input : scenes) {
      SceneOptions options = scene;
      options.input = input;
      std::optional<SceneBenchmark> result = bench_scene(options);
      if (!result) return 1;
      results.push_back(*result);
      if (scaling) add_scaling(options, series);
    }
    std::cout << (json ? format_bench_json(results, series) : format_bench_table(results, series));
    return 0;
  }

 private:
  static std::string scene_label(const SceneOptions& options) {
    if (!options.vertex_override.empty())
      return (options.input.empty() ? "lecture scene" : options.input) + " with " + options.vertex_override + " " +
             options.fragment_override;
    return options.input.empty() ? "lecture scene (embedded shaders)" : options.input;
  }

  // Loads and compiles; prints diagnostics. Null when the shaders do not compile.
  static std::unique_ptr<LoadedScene> load(SceneOptions& options, double* load_ms) {
    const auto started = std::chrono::steady_clock::now();
    auto loaded = std::make_unique<LoadedScene>(load_scene_input(options));
    if (load_ms)
      *load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    if (!loaded->ok()) {
      print_diagnostics(loaded->diagnostics);
      return nullptr;
    }
    return loaded;
  }

  RenderOptions render_options(const LoadedScene& loaded, const SceneOptions& options) const {
    RenderOptions render = loaded.render_options(options);
    render.threads = threads;
    return render;
  }

  // Interpreter frame time; nullopt (after a message) when a shader stopped.
  std::optional<InterpreterTiming> time_frames(const LoadedScene& loaded, const SceneOptions& options) const {
    InterpreterTiming timing = time_interpreter(loaded, render_options(loaded, options), frames);
    if (timing.last.error.failed()) {
      std::cerr << format_execution_error(timing.last.error, loaded) << "\n";
      return std::nullopt;
    }
    return timing;
  }

  std::vector<std::string> child_arguments(const SceneOptions& options, const std::string& command) const {
    std::vector<std::string> arguments = {own_executable_path(), command};
    if (!options.input.empty()) arguments.push_back(options.input);
    arguments.insert(arguments.end(), {"--size", options.size, "--frame", std::to_string(options.frame),
                                       "--step-budget", std::to_string(options.step_budget)});
    if (!options.vertex_override.empty())
      arguments.insert(arguments.end(), {"--vertex", options.vertex_override, "--fragment", options.fragment_override});
    if (!options.camera.empty()) arguments.insert(arguments.end(), {"--camera", options.camera});
    return arguments;
  }

  // The median frame time of one driver, from a child glint; nullopt when it failed.
  std::optional<double> time_driver(const SceneOptions& options, const std::string& driver,
                                    const std::string& segments = {}) const {
    std::vector<std::string> arguments = child_arguments(options, "bench");
    arguments.insert(arguments.end(), {"--frames", std::to_string(frames), "--threads", std::to_string(threads),
                                       "--measure-driver", driver});
    if (!segments.empty()) arguments.insert(arguments.end(), {"--tessellation", segments});
    const ChildOutcome outcome = run_child(arguments, false, true);
    try {
      if (outcome.exit_code == 0) return nlohmann::json::parse(outcome.output).at("frame_ms").get<double>();
    } catch (const std::exception&) {
    }
    std::cerr << "warning: " << driver << " could not be timed (exit " << outcome.exit_code << ")\n";
    return std::nullopt;
  }

  std::optional<SceneBenchmark> bench_scene(SceneOptions& options) const {
    SceneBenchmark bench;
    bench.scene = scene_label(options);
    std::unique_ptr<LoadedScene> loaded = load(options, &bench.load_ms);
    if (!loaded) return std::nullopt;
    for (const std::unique_ptr<CompiledMaterial>& material : loaded->materials) {
      bench.parse_ms += material->programs.parse_ms + material->programs.lowering_ms;
    }
    bench.width = options.width;
    bench.height = options.height;
    bench.threads = threads;
    bench.frames = frames;
    bench.triangles = submitted_triangles(*loaded);

    std::optional<InterpreterTiming> timing = time_frames(*loaded, options);
    if (!timing) return std::nullopt;
    bench.interp_ms = timing->frame_ms;

    const ImagePixel traced = pixel_to_trace(timing->last.frame);
    std::vector<double> traces;
    for (int run = 0; run < std::min(frames, 3); ++run)
      traces.push_back(time_pixel_trace(*loaded, render_options(*loaded, options), traced));
    bench.trace_ms = median(traces);
    bench.peak_rss_mb = peak_rss_mb();
    std::vector<double> samples = timing->samples;
    timing.reset();

    bench.llvmpipe_ms = time_driver(options, "llvmpipe");
    bench.softpipe_ms = time_driver(options, "softpipe");
    // The interpreter's frames are timed again after the drivers, and the
    // median taken over both runs, so that a machine growing busier or
    // quieter meanwhile does not tilt the ratios.
    timing = time_frames(*loaded, options);
    if (!timing) return std::nullopt;
    samples.insert(samples.end(), timing->samples.begin(), timing->samples.end());
    bench.interp_ms = median(samples);
    timing.reset();
    loaded.reset();
    std::vector<std::string> trace_arguments = child_arguments(options, "trace");
    trace_arguments.insert(trace_arguments.end(), {"--pixel", std::to_string(traced.x) + "," + std::to_string(traced.y)});
    std::vector<double> processes;
    for (int run = 0; run < 3; ++run) {
      const ChildOutcome outcome = run_child(trace_arguments, true, false);
      if (outcome.exit_code != 0) break;
      processes.push_back(outcome.wall_ms);
    }
    if (processes.size() == 3) bench.trace_process_ms = median(processes);
    return bench;
  }

  static bool has_torus_knot(const LoadedScene& loaded) {
    for (const Mesh& mesh : loaded.scene.meshes)
      if (mesh.geometry && mesh.geometry->type == "TorusKnotGeometry") return true;
    return false;
  }

  // Frame time against resolution, and against the torus knot's segments.
  void add_scaling(const SceneOptions& base, std::vector<ScalingSeries>& series) const {
    ScalingSeries by_size{scene_label(base), "resolution", {}};
    for (int side : {250, 500, 1000, 2000}) {
      SceneOptions options = base;
      options.size = std::to_string(side) + "x" + std::to_string(side);
      std::unique_ptr<LoadedScene> loaded = load(options, nullptr);
      if (!loaded) return;
      std::optional<InterpreterTiming> timing = time_frames(*loaded, options);
      if (!timing) return;
      by_size.points.push_back(
          {options.size, side, side, submitted_triangles(*loaded), timing->frame_ms, time_driver(options, "llvmpipe")});
    }
    series.push_back(by_size);

    ScalingSeries by_triangles{scene_label(base), "tessellation", {}};
    for (int scale : {1, 2, 4, 8, 16}) {
      SceneOptions options = base;
      std::unique_ptr<LoadedScene> loaded = load(options, nullptr);
      if (!loaded || !has_torus_knot(*loaded)) return;  // nothing to tessellate
      const std::string segments = std::to_string(50 * scale) + "x" + std::to_string(10 * scale);
      retessellate_torus_knots(*loaded, 50 * scale, 10 * scale);
      std::optional<InterpreterTiming> timing = time_frames(*loaded, options);
      if (!timing) return;
      by_triangles.points.push_back({segments, options.width, options.height, submitted_triangles(*loaded),
                                     timing->frame_ms, time_driver(options, "llvmpipe", segments)});
    }
    series.push_back(by_triangles);
  }

  // The child mode: times one driver and prints {"frame_ms": …}.
  int run_driver_child() {
    if (inputs.size() > 1) throw UsageError("--measure-driver takes one scene");
    SceneOptions options = scene;
    if (!inputs.empty()) options.input = inputs.front();
    std::unique_ptr<LoadedScene> loaded = load(options, nullptr);
    if (!loaded) return 1;
    const Tessellation segments = parse_tessellation(tessellation);
    if (segments.tubular > 0) retessellate_torus_knots(*loaded, segments.tubular, segments.radial);
    try {
      const double frame_ms =
          time_reference_driver(*loaded, measure_driver, options.width, options.height, threads, frames);
      std::cout << nlohmann::json{{"frame_ms", frame_ms}}.dump() << "\n";
    } catch (const std::exception& error) {
      std::cerr << "glint bench: " << measure_driver << ": " << error.what() << "\n";
      return 1;
    }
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
  add_scene_options(*bench_app, command->scene);
  // Several scenes, where render takes one.
  if (CLI::Option* single = bench_app->get_option_no_throw("scene")) bench_app->remove_option(single);
  bench_app->add_option("scenes", command->inputs, "SCENE.json or PAGE.html[#VERT_ID,FRAG_ID], one or more");
  bench_app->add_option("--frames", command->frames, "timed frames per measurement (the median is shown)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench_app->add_option("--threads", command->threads, "threads of the interpreter and of llvmpipe (LP_NUM_THREADS)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  bench_app->add_flag("--json", command->json, "machine-readable output");
  bench_app->add_flag("--scaling", command->scaling,
                      "also frame time against resolution (250..2000 square) and torus knot tessellation "
                      "(50x10..800x160)");
  bench_app->add_option("--measure-driver", command->measure_driver)
      ->group("")
      ->check(CLI::IsMember(reference_driver_names()));
  bench_app->add_option("--tessellation", command->tessellation)->group("");
  registry.add(bench_app, [command] { return command->run(); });
}

}  // namespace glint
