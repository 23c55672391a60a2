// What `glint bench` measured, printed as a table or as JSON.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace glint {

struct SceneBenchmark {
  std::string scene;
  int width = 0, height = 0, threads = 1, frames = 0;
  size_t triangles = 0;
  double interp_ms = 0;
  std::optional<double> llvmpipe_ms, softpipe_ms;  // empty when the driver could not run
  double parse_ms = 0;  // glslang's parse and the lowering to IR, of every material
  double load_ms = 0;   // reading, building the scene and compiling, as `glint render` does before drawing
  double trace_ms = 0;
  std::optional<double> show_ms;  // a --show gl_FragColor frame; empty when the shaders write gl_FragData
  std::optional<double> trace_process_ms;  // a whole `glint trace --pixel` process
  // Whole `glint render` processes of the same frame to PNG, drawn by the
  // interpreter and by llvmpipe; empty when one failed.
  std::optional<double> render_process_ms, llvmpipe_process_ms;
  double peak_rss_mb = 0;
};

// One point of a scaling series: the same scene at another size or tessellation.
struct ScalingPoint {
  std::string label;  // "500x500", "100x20"
  int width = 0, height = 0;
  size_t triangles = 0;
  double interp_ms = 0;
  std::optional<double> llvmpipe_ms;
};

struct ScalingSeries {
  std::string scene;
  std::string varied;  // "resolution" or "tessellation"
  std::vector<ScalingPoint> points;
};

// What each measurement times, one entry per JSON field ("interp_ms", …),
// in the order the table prints them. The table's legend, the JSON's
// "columns" and `glint bench --help` all print these.
struct BenchColumn {
  const char* field;
  const char* label;  // the table's row
  const char* times;  // one sentence
};
const std::vector<BenchColumn>& bench_columns();

std::string format_bench_table(const std::vector<SceneBenchmark>& scenes, const std::vector<ScalingSeries>& scaling);
// {"columns": {field: what it times}, "scenes": [{"scene", "width", "height", "threads", "interp_ms",
// "llvmpipe_ms", "softpipe_ms", "parse_ms", "trace_ms", "show_ms", "peak_rss_mb", …}], "scaling": […]};
// a driver that could not run gives null.
std::string format_bench_json(const std::vector<SceneBenchmark>& scenes, const std::vector<ScalingSeries>& scaling);

}  // namespace glint
