// Output of `glint trace`: annotated source for people, JSON for tools.
#pragma once

#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "interp/program.h"
#include "interp/trace.h"

namespace glint {

// One fragment of the pixel's history, in draw order.
struct HistoryEntry {
  size_t mesh = 0;
  std::string mesh_name;
  uint32_t triangle = 0;
  float depth = 0;
  bool shaded = false, depth_passed = false, discarded = false, written = false;
  float color[4] = {0, 0, 0, 0};
};

// A corner of the traced fragment's triangle.
struct CornerVertex {
  uint32_t vertex = 0;    // the geometry's vertex number
  std::string command;    // the command line that traces its vertex invocation
};

// Everything one trace shows; built by cli/trace_command.cpp.
struct TraceReport {
  Stage stage = Stage::Fragment;
  const Program* program = nullptr;
  const Trace* trace = nullptr;           // null: the invocation was not run (hidden before shading)
  std::vector<const ShaderSource*> sources;  // to show the student's lines
  size_t mesh = 0;
  std::string mesh_name;
  std::vector<NamedValue> inputs;         // varyings and built-ins as the invocation read them (or attributes)
  std::vector<NamedValue> outputs;        // gl_FragColor, or gl_Position and the varyings
  bool discarded = false;
  std::string note;                       // e.g. why there is no trace

  // Fragment only.
  int layer = -1;
  uint32_t triangle = 0;
  float screen_barycentric[3] = {0, 0, 0};
  float perspective_barycentric[3] = {0, 0, 0};
  CornerVertex corners[3];

  // Vertex only.
  uint32_t vertex = 0;
};

// The pixel and its history, shared by every trace of a --pixel run.
struct PixelSummary {
  int x = 0, y = 0;        // image coordinates, origin top left
  int gl_x = 0, gl_y = 0;  // GL window coordinates, origin bottom left
  int width = 0, height = 0;
  std::vector<HistoryEntry> history;
  int visible = -1;        // the layer the image shows, -1: the background
  float framebuffer[4] = {0, 0, 0, 0};  // the colour render() left there, before 8-bit quantization
};

// `pixel` is null for a vertex trace.
std::string format_trace_text(const PixelSummary* pixel, const std::vector<TraceReport>& reports);
std::string format_trace_json(const PixelSummary* pixel, const std::vector<TraceReport>& reports);

// A value as text: 0.5, (0.1, 0.2, 0.3), matrices as [(column 0), (column 1), …].
std::string value_text(const NamedValue& value);

}  // namespace glint
