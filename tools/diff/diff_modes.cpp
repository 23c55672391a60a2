// glint diff --modes: one scene drawn by the interpreter in each float model
// (fp32, fp64, fp16) and by both Mesa drivers, with each row's median frame
// time and its error against the fp64 image and against llvmpipe.
//
// Mesa fixes the driver per process (runtime/reference/reference_driver.h),
// so the driver this process does not load is drawn by a child glint: the
// same command with the hidden --modes-driver-frame FILE, which draws only
// that driver and writes its frame and times to FILE.
//
// --json prints {scene, width, height, frames, glint_setup: {load_ms,
// parse_ms, lowering_ms}, rows: [{name, kind: "interpreter"|"driver",
// precision (interpreter) | renderer (driver), frame_ms, setup_ms,
// vs_fp64, vs_llvmpipe}], plot}, each vs_* being {pixels, max, mean,
// within_1} (8-bit levels over the pixels both images cover; within_1 the
// fraction of them whose channels all differ by at most 1/255).
#include "tools/diff/diff_modes.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "tools/scene/error_plot.h"
#include "tools/scene/output_file.h"
#include "tools/scene/reference_input.h"
#include "runtime/compare.h"

extern char** environ;

namespace glint {

namespace {

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::duration duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

struct DriverRun {
  Framebuffer frame;
  double setup_ms = 0, frame_ms = 0;
  std::string renderer;
};

// Draws `frames` frames with the driver this process loads; setup is the
// first frame's wall time less its draw (compile, link, upload, warm-up).
DriverRun draw_driver(const LoadedScene& loaded, const std::string& driver, int width, int height, int frames,
                      std::vector<std::string>& warnings) {
  std::unique_ptr<ReferenceDriver> reference = make_reference_driver(driver);
  ReferenceInput input = make_reference_input(loaded, width, height, false, warnings);
  input.scene.warm_up = true;
  input.scene.capture_vertex_outputs = false;
  DriverRun run;
  std::vector<double> times;
  for (int frame = 0; frame < frames; ++frame) {
    const Clock::time_point before = Clock::now();
    ReferenceFrame drawn = reference->draw(input.scene);
    times.push_back(drawn.draw_ms);
    if (frame == 0) {
      run.setup_ms = milliseconds(Clock::now() - before) - drawn.draw_ms;
      run.frame = std::move(drawn.frame);
      run.renderer = drawn.renderer;
      for (const std::string& warning : drawn.warnings) warnings.push_back(warning);
    }
  }
  run.frame_ms = median(times);
  return run;
}

// The child's frame file: a tag, the size, the times, the renderer, then
// the frame's arrays as they are in memory (parent and child are one binary).
constexpr char kFrameFileTag[8] = {'G', 'L', 'I', 'N', 'T', 'F', 'R', '1'};

template <class T>
void write_array(std::ofstream& out, const std::vector<T>& values) {
  out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(T)));
}

template <class T>
bool read_array(std::ifstream& in, std::vector<T>& values, size_t count) {
  values.resize(count);
  in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(count * sizeof(T)));
  return static_cast<bool>(in);
}

void write_frame_file(const std::string& path, const DriverRun& run) {
  std::ofstream out(path, std::ios::binary);
  const int32_t size[2] = {run.frame.width, run.frame.height};
  const double times[2] = {run.setup_ms, run.frame_ms};
  const uint32_t renderer_length = static_cast<uint32_t>(run.renderer.size());
  out.write(kFrameFileTag, sizeof kFrameFileTag);
  out.write(reinterpret_cast<const char*>(size), sizeof size);
  out.write(reinterpret_cast<const char*>(times), sizeof times);
  out.write(reinterpret_cast<const char*>(&renderer_length), sizeof renderer_length);
  out.write(run.renderer.data(), renderer_length);
  write_array(out, run.frame.color);
  write_array(out, run.frame.depth);
  write_array(out, run.frame.covered);
  if (!out) throw std::runtime_error("cannot write the driver frame to " + path);
}

DriverRun read_frame_file(const std::string& path, int width, int height) {
  std::ifstream in(path, std::ios::binary);
  char tag[sizeof kFrameFileTag] = {};
  int32_t size[2] = {0, 0};
  double times[2] = {0, 0};
  uint32_t renderer_length = 0;
  in.read(tag, sizeof tag);
  in.read(reinterpret_cast<char*>(size), sizeof size);
  in.read(reinterpret_cast<char*>(times), sizeof times);
  in.read(reinterpret_cast<char*>(&renderer_length), sizeof renderer_length);
  if (!in || std::string(tag, sizeof tag) != std::string(kFrameFileTag, sizeof kFrameFileTag) ||
      size[0] != width || size[1] != height || renderer_length > 4096) {
    throw std::runtime_error("the child process wrote no usable frame to " + path);
  }
  DriverRun run;
  run.setup_ms = times[0];
  run.frame_ms = times[1];
  run.renderer.resize(renderer_length);
  in.read(run.renderer.data(), renderer_length);
  run.frame.width = width;
  run.frame.height = height;
  const size_t pixels = static_cast<size_t>(width) * height;
  if (!read_array(in, run.frame.color, pixels * 4) || !read_array(in, run.frame.depth, pixels) ||
      !read_array(in, run.frame.covered, pixels)) {
    throw std::runtime_error("the child process's frame in " + path + " is truncated");
  }
  return run;
}

// The arguments that make a child glint load the same scene.
std::vector<std::string> scene_arguments(const SceneOptions& scene) {
  std::vector<std::string> arguments;
  if (!scene.input.empty()) arguments.push_back(scene.input);
  if (!scene.vertex_override.empty()) arguments.insert(arguments.end(), {"--vertex", scene.vertex_override});
  if (!scene.fragment_override.empty()) arguments.insert(arguments.end(), {"--fragment", scene.fragment_override});
  if (!scene.camera.empty()) arguments.insert(arguments.end(), {"--camera", scene.camera});
  arguments.insert(arguments.end(), {"--size", scene.size, "--frame", std::to_string(scene.frame), "--step-budget",
                                     std::to_string(scene.step_budget)});
  return arguments;
}

// Runs this glint executable again with `arguments`; its standard output
// is dropped, its errors are passed through. Returns the exit code, or -1.
int run_own_executable(const std::vector<std::string>& arguments) {
  std::vector<std::string> full{std::filesystem::read_symlink("/proc/self/exe").string()};
  full.insert(full.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& argument : full) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

DriverRun draw_driver_in_child(const SceneOptions& scene, const std::string& driver, int frames) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("glint-modes-" + std::to_string(::getpid()) + "-" + driver + ".frame");
  std::vector<std::string> arguments{"diff"};
  for (const std::string& argument : scene_arguments(scene)) arguments.push_back(argument);
  arguments.insert(arguments.end(), {"--driver", driver, "--frames", std::to_string(frames), "--modes-driver-frame",
                                     file.string()});
  const int exit_code = run_own_executable(arguments);
  std::error_code ignored;
  if (exit_code != 0) {
    std::filesystem::remove(file, ignored);
    throw ReferenceError(driver + " in a child process failed (exit code " + std::to_string(exit_code) + ")");
  }
  DriverRun run = read_frame_file(file.string(), scene.width, scene.height);
  std::filesystem::remove(file, ignored);
  return run;
}

struct ErrorStatistics {
  uint64_t pixels = 0;
  int max = 0;
  double mean = 0;
  double within_1 = 1;
};

ErrorStatistics error_between(const Framebuffer& image, const Framebuffer& reference) {
  const ShadingStatistics both = compare_frames(image, reference, 1).shading.both;
  return {both.pixels, both.max_difference, both.mean_difference, both.within_fraction};
}

struct ModeRow {
  std::string name, kind, detail;  // detail: the precision, or the driver's GL_RENDERER
  double frame_ms = 0, setup_ms = 0;
  Framebuffer frame;
  ErrorStatistics vs_fp64, vs_llvmpipe;
};

nlohmann::json error_json(const ErrorStatistics& error) {
  return {{"pixels", error.pixels}, {"max", error.max}, {"mean", error.mean}, {"within_1", error.within_1}};
}

std::string format(const char* pattern, double value) {
  char text[48];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

void print_table(std::ostream& out, const std::vector<ModeRow>& rows) {
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %10s %10s | %-24s | %-24s\n", "mode", "frame ms", "setup ms",
                "vs fp64: max mean <=1", "vs llvmpipe: max mean <=1");
  out << line;
  for (const ModeRow& row : rows) {
    auto error_text = [](const ErrorStatistics& error) {
      char text[64];
      std::snprintf(text, sizeof text, "%4d %9.3g %8.3f%%", error.max, error.mean, error.within_1 * 100.0);
      return std::string(text);
    };
    std::snprintf(line, sizeof line, "%-22s %10.2f %10.1f | %-24s | %-24s\n", row.name.c_str(), row.frame_ms,
                  row.setup_ms, error_text(row.vs_fp64).c_str(), error_text(row.vs_llvmpipe).c_str());
    out << line;
  }
}

}  // namespace

int run_diff_modes(SceneOptions& scene, const std::string& driver, int frames, bool json,
                   const DiffModesOptions& options) {
  const Clock::time_point started = Clock::now();
  LoadedScene loaded = load_scene_input(scene);
  const double load_ms = milliseconds(Clock::now() - started);
  if (!options.plot.empty()) check_output_path(options.plot, loaded.inputs);
  print_diagnostics(loaded.diagnostics);
  if (!loaded.ok()) return 1;
  std::vector<std::string> warnings;

  if (!options.driver_frame_file.empty()) {
    // The child's side: only the driver, whose frame goes to the parent.
    try {
      write_frame_file(options.driver_frame_file,
                       draw_driver(loaded, driver, scene.width, scene.height, frames, warnings));
    } catch (const std::exception& error) {
      std::cerr << "glint diff: " << driver << ": " << error.what() << "\n";
      return 1;
    }
    return 0;
  }

  double parse_ms = 0, lowering_ms = 0;
  for (const std::unique_ptr<CompiledMaterial>& material : loaded.materials) {
    parse_ms += material->programs.parse_ms;
    lowering_ms += material->programs.lowering_ms;
  }

  std::vector<ModeRow> rows;
  for (FloatModel model : {FloatModel::Fp32, FloatModel::Fp64, FloatModel::MediumpAsFp16}) {
    RenderOptions render_options = loaded.render_options(scene);
    render_options.execution.float_model = model;
    ModeRow row;
    row.name = std::string("interpreter ") + float_model_name(model);
    row.kind = "interpreter";
    row.detail = float_model_name(model);
    std::vector<double> times;
    for (int frame = 0; frame < frames; ++frame) {
      const Clock::time_point before = Clock::now();
      RenderResult result = render(loaded.scene, *loaded.camera, loaded.programs, render_options);
      times.push_back(milliseconds(Clock::now() - before));
      if (result.error.failed()) {
        std::cerr << format_execution_error(result.error, loaded) << "\n";
        return 1;
      }
      if (frame == 0) {
        row.frame = std::move(result.frame);
        if (model == FloatModel::Fp32) warnings = result.warnings;
      }
    }
    row.frame_ms = median(times);
    row.setup_ms = parse_ms + lowering_ms;
    rows.push_back(std::move(row));
  }

  for (const std::string& name : {std::string("llvmpipe"), std::string("softpipe")}) {
    DriverRun run;
    try {
      run = name == driver ? draw_driver(loaded, name, scene.width, scene.height, frames, warnings)
                           : draw_driver_in_child(scene, name, frames);
    } catch (const std::exception& error) {
      std::cerr << "glint diff: " << name << ": " << error.what() << "\n";
      return 1;
    }
    ModeRow row;
    row.name = name;
    row.kind = "driver";
    row.detail = run.renderer;
    row.frame_ms = run.frame_ms;
    row.setup_ms = run.setup_ms;
    row.frame = std::move(run.frame);
    rows.push_back(std::move(row));
  }

  const Framebuffer& fp64 = rows[1].frame;
  const Framebuffer& llvmpipe = rows[3].frame;
  for (ModeRow& row : rows) {
    row.vs_fp64 = error_between(row.frame, fp64);
    row.vs_llvmpipe = error_between(row.frame, llvmpipe);
  }

  if (!options.plot.empty()) {
    std::vector<PlotPoint> points;
    for (const ModeRow& row : rows) {
      points.push_back({row.kind == "interpreter" ? row.detail : row.name, row.frame_ms, row.vs_fp64.mean});
    }
    int width = 0, height = 0;
    std::vector<uint8_t> image =
        draw_error_plot(points, "glint diff --modes: " + (scene.input.empty() ? std::string("lecture scene") : scene.input),
                        "median frame time (ms)", "mean error vs fp64 (8-bit levels, log)", width, height);
    write_png_replacing(options.plot, width, height, image);
  }

  const std::string scene_name = scene.input.empty() ? "lecture scene" : scene.input;
  if (json) {
    nlohmann::json table = nlohmann::json::array();
    for (const ModeRow& row : rows) {
      nlohmann::json entry = {{"name", row.name},
                              {"kind", row.kind},
                              {"frame_ms", row.frame_ms},
                              {"setup_ms", row.setup_ms},
                              {"vs_fp64", error_json(row.vs_fp64)},
                              {"vs_llvmpipe", error_json(row.vs_llvmpipe)}};
      entry[row.kind == "interpreter" ? "precision" : "renderer"] = row.detail;
      table.push_back(entry);
    }
    nlohmann::json output = {{"scene", scene_name},
                             {"width", scene.width},
                             {"height", scene.height},
                             {"frames", frames},
                             {"glint_setup", {{"load_ms", load_ms - parse_ms - lowering_ms},
                                              {"parse_ms", parse_ms},
                                              {"lowering_ms", lowering_ms}}},
                             {"rows", table},
                             {"plot", options.plot.empty() ? nlohmann::json() : nlohmann::json(options.plot)},
                             {"warnings", warnings}};
    std::cout << output.dump(2) << "\n";
    return 0;
  }
  for (const std::string& warning : warnings) std::cerr << "warning: " << warning << "\n";
  std::cout << "glint diff --modes " << scene_name << " (" << scene.width << "x" << scene.height << ", median of "
            << frames << " frames; errors in 8-bit levels over pixels both images cover)\n";
  print_table(std::cout, rows);
  std::cout << "glint setup: scene and text " << format("%.1f", load_ms - parse_ms - lowering_ms) << " ms, parse "
            << format("%.1f", parse_ms) << " ms, lowering " << format("%.1f", lowering_ms)
            << " ms (the interpreter rows' setup is parse + lowering)\n";
  if (!options.plot.empty()) std::cout << "plot: " << options.plot << "\n";
  return 0;
}

}  // namespace glint
