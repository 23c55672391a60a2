// Table and JSON forms of the benchmark results.
#include "tools/bench/report.h"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace glint {

namespace {

std::string fixed(double value, int decimals = 1) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string optional_ms(const std::optional<double>& value) { return value ? fixed(*value) : "-"; }

// "2.40x" = how many times the interpreter's time the driver's is; "-" without one.
std::string ratio(double interp_ms, const std::optional<double>& driver_ms) {
  if (!driver_ms || *driver_ms <= 0) return "-";
  return fixed(interp_ms / *driver_ms, 2) + "x";
}

std::string padded(const std::string& text, size_t width, bool right_aligned = true) {
  if (text.size() >= width) return text;
  const std::string fill(width - text.size(), ' ');
  return right_aligned ? fill + text : text + fill;
}

nlohmann::json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

const std::vector<BenchColumn>& bench_columns() {
  static const std::vector<BenchColumn> columns = {
      {"interp_ms", "interpreter frame",
       "glint's Renderer drawing the loaded scene into an RGBA8 image, as glint render does (clear, vertex and "
       "fragment shading, rasterization, depth test and blending), median of the timed frames after one untimed "
       "frame; loading, compiling and thread start are outside. Its straight-line shader code runs as machine code "
       "compiled in the untimed frame (glint --version says by what), as it does in any run long enough to pay "
       "for the compiler; GLINT_MACHINE_CODE=off times the executor alone"},
      {"llvmpipe_ms", "llvmpipe frame",
       "Mesa llvmpipe through OSMesa timed as an application draws: clear, the draw calls and glFinish only; "
       "shader compile and link, buffer and uniform upload and one untimed frame come before, read-back after, "
       "none of it timed; median of the timed frames"},
      {"softpipe_ms", "softpipe frame", "Mesa softpipe, timed as the llvmpipe frame is"},
      {"parse_ms", "parse + lowering", "glslang's parse and the lowering to glint's IR, of every material"},
      {"load_ms", "whole scene load",
       "reading the input, building the scene and compiling, as glint render does before drawing"},
      {"trace_ms", "trace one pixel",
       "glint trace --pixel in process: the frame drawn with a pixel probe, then the visible fragment replayed "
       "under a trace recorder"},
      {"trace_process_ms", "whole glint trace process", "a whole glint trace --pixel process, start to exit"},
      {"render_process_ms", "whole render process",
       "a whole glint render process of the frame to a PNG, start to exit: reading the input, building the scene, "
       "compiling, thread start, one frame and the PNG; median of three"},
      {"llvmpipe_process_ms", "llvmpipe's whole process",
       "the same glint render process with --driver llvmpipe: the same reading, building and PNG, with OSMesa's "
       "context, GL compile and link, llvmpipe's shader JIT, the frame and its read-back in place of the "
       "interpreter; median of three, run in turn with the interpreter's"},
      {"show_ms", "--show frame", "a glint render --show gl_FragColor frame, the probe read back per fragment"},
      {"peak_rss_mb", "peak memory", "the bench process's peak resident memory, in MB"},
      {"ratio", "interpreter / llvmpipe",
       "the interpreter frame's time over the driver's frame time (the scaling tables' ratio too); under 1 "
       "means glint draws faster"},
  };
  return columns;
}

std::string format_bench_table(const std::vector<SceneBenchmark>& scenes, const std::vector<ScalingSeries>& scaling) {
  std::string out;
  for (const SceneBenchmark& bench : scenes) {
    out += bench.scene + "\n";
    out += "  " + std::to_string(bench.width) + "x" + std::to_string(bench.height) + ", " +
           std::to_string(bench.threads) + " thread(s), " + std::to_string(bench.triangles) +
           " triangles, median of " + std::to_string(bench.frames) + " frame(s)\n";
    out += "  interpreter frame   " + padded(fixed(bench.interp_ms), 9) + " ms\n";
    out += "  llvmpipe frame      " + padded(optional_ms(bench.llvmpipe_ms), 9) +
           " ms   interpreter / llvmpipe " + padded(ratio(bench.interp_ms, bench.llvmpipe_ms), 8) + "\n";
    out += "  softpipe frame      " + padded(optional_ms(bench.softpipe_ms), 9) +
           " ms   interpreter / softpipe " + padded(ratio(bench.interp_ms, bench.softpipe_ms), 8) + "\n";
    out += "  parse + lowering    " + padded(fixed(bench.parse_ms), 9) + " ms   whole scene load " +
           padded(fixed(bench.load_ms), 15) + " ms\n";
    out += "  trace one pixel     " + padded(fixed(bench.trace_ms), 9) + " ms   whole glint trace process " +
           padded(optional_ms(bench.trace_process_ms), 6) + " ms\n";
    out += "  whole render process" + padded(optional_ms(bench.render_process_ms), 9) +
           " ms   llvmpipe's whole process " + padded(optional_ms(bench.llvmpipe_process_ms), 6) + " ms   ratio " +
           (bench.render_process_ms ? ratio(*bench.render_process_ms, bench.llvmpipe_process_ms) : "-") + "\n";
    out += "  --show frame        " + padded(optional_ms(bench.show_ms), 9) + " ms   --show / plain frame " +
           padded(bench.show_ms ? ratio(*bench.show_ms, bench.interp_ms) : "-", 8) + "\n";
    out += "  peak memory         " + padded(fixed(bench.peak_rss_mb), 9) + " MB\n";
  }
  if (!scenes.empty()) {
    out += "\nwhat each row times:\n";
    for (const BenchColumn& column : bench_columns())
      out += "  " + std::string(column.label) + ": " + column.times + ".\n";
  }
  for (const ScalingSeries& series : scaling) {
    out += "\nscaling by " + series.varied + ": " + series.scene + "\n";
    out += "  " + padded(series.varied == "resolution" ? "size" : "segments", 10, false) + padded("triangles", 10) +
           padded("interp ms", 11) + padded("llvmpipe ms", 13) + padded("ratio", 8) + padded("interp ns/px", 14) +
           "\n";
    for (const ScalingPoint& point : series.points) {
      const double pixels = static_cast<double>(point.width) * point.height;
      out += "  " + padded(point.label, 10, false) + padded(std::to_string(point.triangles), 10) +
             padded(fixed(point.interp_ms), 11) + padded(optional_ms(point.llvmpipe_ms), 13) +
             padded(ratio(point.interp_ms, point.llvmpipe_ms), 8) + padded(fixed(point.interp_ms * 1e6 / pixels), 14) +
             "\n";
    }
  }
  return out;
}

std::string format_bench_json(const std::vector<SceneBenchmark>& scenes, const std::vector<ScalingSeries>& scaling) {
  nlohmann::json root;
  root["columns"] = nlohmann::json::object();
  for (const BenchColumn& column : bench_columns()) root["columns"][column.field] = column.times;
  root["scenes"] = nlohmann::json::array();
  for (const SceneBenchmark& bench : scenes) {
    root["scenes"].push_back({{"scene", bench.scene},
                              {"width", bench.width},
                              {"height", bench.height},
                              {"threads", bench.threads},
                              {"frames", bench.frames},
                              {"triangles", bench.triangles},
                              {"interp_ms", bench.interp_ms},
                              {"llvmpipe_ms", optional_json(bench.llvmpipe_ms)},
                              {"softpipe_ms", optional_json(bench.softpipe_ms)},
                              {"parse_ms", bench.parse_ms},
                              {"load_ms", bench.load_ms},
                              {"trace_ms", bench.trace_ms},
                              {"trace_process_ms", optional_json(bench.trace_process_ms)},
                              {"render_process_ms", optional_json(bench.render_process_ms)},
                              {"llvmpipe_process_ms", optional_json(bench.llvmpipe_process_ms)},
                              {"show_ms", optional_json(bench.show_ms)},
                              {"peak_rss_mb", bench.peak_rss_mb}});
  }
  if (!scaling.empty()) {
    root["scaling"] = nlohmann::json::array();
    for (const ScalingSeries& series : scaling) {
      nlohmann::json points = nlohmann::json::array();
      for (const ScalingPoint& point : series.points) {
        points.push_back({{"label", point.label},
                          {"width", point.width},
                          {"height", point.height},
                          {"triangles", point.triangles},
                          {"interp_ms", point.interp_ms},
                          {"llvmpipe_ms", optional_json(point.llvmpipe_ms)}});
      }
      root["scaling"].push_back({{"scene", series.scene}, {"varied", series.varied}, {"points", points}});
    }
  }
  return root.dump(2) + "\n";
}

}  // namespace glint
