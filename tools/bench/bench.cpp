#include "tools/bench/bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "runtime/compare.h"
#include "tools/bench/child_process.h"
#include "tools/bench/measure.h"
#include "tools/scene/scratch_folder.h"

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

std::string scene_label(const SceneOptions& options) {
  if (!options.vertex_override.empty())
    return (options.input.empty() ? "lecture scene" : options.input) + " with " + options.vertex_override + " " +
           options.fragment_override;
  return options.input.empty() ? "lecture scene (embedded shaders)" : options.input;
}

// Loads and compiles. Throws ShaderFailure, with the diagnostics, when the shaders do not compile.
std::unique_ptr<LoadedScene> load(SceneOptions& options, double* load_ms) {
  const auto started = std::chrono::steady_clock::now();
  auto loaded = std::make_unique<LoadedScene>(load_scene_input(options));
  if (load_ms)
    *load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  if (!loaded->ok()) {
    std::string diagnostics;
    for (const Diagnostic& diagnostic : loaded->diagnostics) diagnostics += "\n" + format_diagnostic(diagnostic);
    throw ShaderFailure("the shaders do not compile:" + diagnostics);
  }
  return loaded;
}

RenderOptions render_options(const BenchOptions& bench, const LoadedScene& loaded, const SceneOptions& options) {
  RenderOptions render = loaded.render_options(options);
  render.threads = bench.threads;
  return render;
}

// Interpreter frame time. Throws ShaderFailure when a shader stopped.
InterpreterTiming time_frames(const BenchOptions& bench, const LoadedScene& loaded, const SceneOptions& options) {
  // Into an 8-bit image, as glint render draws and as the driver's RGBA8 target holds it.
  RenderOptions render = render_options(bench, loaded, options);
  render.float_color = false;
  // The timed frames are those of a long session, which compiles at its start.
  render.execution.machine_code = native::CompilePolicy::Now;
  InterpreterTiming timing = time_interpreter(loaded, render, bench.frames);
  if (timing.last.error.failed()) throw ShaderFailure(format_execution_error(timing.last.error, loaded));
  return timing;
}

std::vector<std::string> child_arguments(const SceneOptions& options, const std::string& command) {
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
std::optional<double> time_driver(const BenchOptions& bench, const SceneOptions& options, const std::string& driver,
                                  std::vector<std::string>& warnings, const std::string& segments = {}) {
  std::vector<std::string> arguments = child_arguments(options, "bench");
  arguments.insert(arguments.end(), {"--frames", std::to_string(bench.frames), "--threads", std::to_string(bench.threads),
                                     "--measure-driver", driver});
  if (!segments.empty()) arguments.insert(arguments.end(), {"--tessellation", segments});
  const ChildOutcome outcome = run_child(arguments, false, true);
  try {
    if (outcome.exit_code == 0) return nlohmann::json::parse(outcome.output).at("frame_ms").get<double>();
  } catch (const std::exception&) {
  }
  warnings.push_back(driver + " could not be timed (exit " + std::to_string(outcome.exit_code) + ")");
  return std::nullopt;
}

// Whole glint render processes of the frame to a PNG, by the interpreter and
// by llvmpipe in turn, so that a machine growing busier tilts neither. The
// PNGs go to a folder of the bench's own, removed afterwards.
void add_render_processes(const SceneOptions& options, SceneBenchmark& bench) {
  std::unique_ptr<ScratchFolder> folder;
  try {
    folder = std::make_unique<ScratchFolder>("glint-bench");
  } catch (const std::exception&) {
    return;  // the two columns stay empty
  }
  std::vector<double> interpreter, llvmpipe;
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (const std::string driver : {"interp", "llvmpipe"}) {
      std::vector<std::string> arguments = child_arguments(options, "render");
      arguments.insert(arguments.end(), {"--driver", driver, "-q", "-o", folder->path() + "/" + driver + ".png"});
      const ChildOutcome outcome = run_child(arguments, true, false);
      if (outcome.exit_code == 0) (driver == "interp" ? interpreter : llvmpipe).push_back(outcome.wall_ms);
    }
  }
  if (interpreter.size() == 3) bench.render_process_ms = median(interpreter);
  if (llvmpipe.size() == 3) bench.llvmpipe_process_ms = median(llvmpipe);
}

SceneBenchmark bench_scene(const BenchOptions& run, SceneOptions& options, std::vector<std::string>& warnings) {
  SceneBenchmark bench;
  bench.scene = scene_label(options);
  std::unique_ptr<LoadedScene> loaded = load(options, &bench.load_ms);
  for (const std::unique_ptr<CompiledMaterial>& material : loaded->materials) {
    bench.parse_ms += material->programs.parse_ms + material->programs.lowering_ms;
  }
  bench.width = options.width;
  bench.height = options.height;
  bench.threads = run.threads;
  bench.frames = run.frames;
  bench.triangles = submitted_triangles(*loaded);

  std::optional<InterpreterTiming> timing = time_frames(run, *loaded, options);
  bench.interp_ms = timing->frame_ms;

  const ImagePixel traced = pixel_to_trace(timing->last.frame);
  std::vector<double> traces;
  for (int repeat = 0; repeat < std::min(run.frames, 3); ++repeat)
    traces.push_back(time_pixel_trace(*loaded, render_options(run, *loaded, options), traced));
  bench.trace_ms = median(traces);
  bench.show_ms = time_show_frames(*loaded, render_options(run, *loaded, options), run.frames);
  bench.peak_rss_mb = peak_rss_mb();
  std::vector<double> samples = timing->samples;
  timing.reset();

  bench.llvmpipe_ms = time_driver(run, options, "llvmpipe", warnings);
  bench.softpipe_ms = time_driver(run, options, "softpipe", warnings);
  // The interpreter's frames are timed again after the drivers, and the
  // median taken over both runs, so that a machine growing busier or
  // quieter meanwhile does not tilt the ratios.
  timing = time_frames(run, *loaded, options);
  samples.insert(samples.end(), timing->samples.begin(), timing->samples.end());
  bench.interp_ms = median(samples);
  timing.reset();
  loaded.reset();
  std::vector<std::string> trace_arguments = child_arguments(options, "trace");
  trace_arguments.insert(trace_arguments.end(), {"--pixel", std::to_string(traced.x) + "," + std::to_string(traced.y)});
  std::vector<double> processes;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const ChildOutcome outcome = run_child(trace_arguments, true, false);
    if (outcome.exit_code != 0) break;
    processes.push_back(outcome.wall_ms);
  }
  if (processes.size() == 3) bench.trace_process_ms = median(processes);
  add_render_processes(options, bench);
  return bench;
}

bool has_torus_knot(const LoadedScene& loaded) {
  for (const Mesh& mesh : loaded.scene.meshes)
    if (mesh.geometry && mesh.geometry->type == "TorusKnotGeometry") return true;
  return false;
}

// Frame time against resolution, and against the torus knot's segments.
void add_scaling(const BenchOptions& bench, const SceneOptions& base, std::vector<ScalingSeries>& series,
                 std::vector<std::string>& warnings) {
  ScalingSeries by_size{scene_label(base), "resolution", {}};
  for (int side : {250, 500, 1000, 2000}) {
    SceneOptions options = base;
    options.size = std::to_string(side) + "x" + std::to_string(side);
    std::unique_ptr<LoadedScene> loaded = load(options, nullptr);
    const InterpreterTiming timing = time_frames(bench, *loaded, options);
    by_size.points.push_back({options.size, side, side, submitted_triangles(*loaded), timing.frame_ms,
                              time_driver(bench, options, "llvmpipe", warnings)});
  }
  series.push_back(by_size);

  ScalingSeries by_triangles{scene_label(base), "tessellation", {}};
  for (int scale : {1, 2, 4, 8, 16}) {
    SceneOptions options = base;
    std::unique_ptr<LoadedScene> loaded = load(options, nullptr);
    if (!has_torus_knot(*loaded)) return;  // nothing to tessellate
    const std::string segments = std::to_string(50 * scale) + "x" + std::to_string(10 * scale);
    retessellate_torus_knots(*loaded, 50 * scale, 10 * scale);
    const InterpreterTiming timing = time_frames(bench, *loaded, options);
    by_triangles.points.push_back({segments, options.width, options.height, submitted_triangles(*loaded),
                                   timing.frame_ms, time_driver(bench, options, "llvmpipe", warnings, segments)});
  }
  series.push_back(by_triangles);
}

}  // namespace

BenchResult run_bench(const BenchOptions& bench) {
  std::vector<std::string> scenes = bench.inputs;
  if (scenes.empty()) scenes.push_back(find_phong_sample());  // empty: the embedded lecture shaders

  BenchResult result;
  for (const std::string& input : scenes) {
    SceneOptions options = bench.scene;
    options.input = input;
    result.scenes.push_back(bench_scene(bench, options, result.warnings));
    if (bench.scaling) add_scaling(bench, options, result.series, result.warnings);
  }
  return result;
}

double time_driver_here(const BenchOptions& bench, const std::string& driver, const std::string& tessellation) {
  if (bench.inputs.size() > 1) throw UsageError("--measure-driver takes one scene");
  SceneOptions options = bench.scene;
  if (!bench.inputs.empty()) options.input = bench.inputs.front();
  std::unique_ptr<LoadedScene> loaded = load(options, nullptr);
  const Tessellation segments = parse_tessellation(tessellation);
  if (segments.tubular > 0) retessellate_torus_knots(*loaded, segments.tubular, segments.radial);
  try {
    return time_reference_driver(*loaded, driver, options.width, options.height, bench.threads, bench.frames);
  } catch (const std::exception& error) {
    throw ShaderFailure(driver + ": " + error.what());
  }
}

}  // namespace glint
