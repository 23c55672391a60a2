// tools/trace/: one shader invocation told statement by statement, as
// `glint trace` prints it and the web page's /api/trace serves it. The
// reports are built from tools/invocation/'s replay, so every value is the
// draw's own. May include tools/invocation/, tools/scene/ and below.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "interp/program.h"
#include "interp/trace.h"
#include "tools/invocation/invocation.h"

namespace glint {

// One fragment of the pixel's history, in draw order.
struct HistoryEntry {
  size_t mesh = 0;
  std::string mesh_name;
  PrimitiveKind primitive = PrimitiveKind::Triangles;
  uint32_t triangle = 0;  // the primitive's number in its draw (a point or line segment's when the mesh draws those)
  float depth = 0;
  bool shaded = false, depth_passed = false, discarded = false, written = false;
  float color[4] = {0, 0, 0, 0};
};

// A vertex of the traced fragment's primitive.
struct CornerVertex {
  uint32_t vertex = 0;    // the geometry's vertex number
  std::string command;    // the command line that traces its vertex invocation
};

// Everything one trace shows.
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
  SourceLocation discarded_at;            // the `discard` that dropped it, when it was discarded
  std::string note;                       // e.g. why there is no trace

  // Fragment only.
  int layer = -1;
  PrimitiveKind primitive = PrimitiveKind::Triangles;
  uint32_t triangle = 0;  // the primitive's number, as in HistoryEntry
  // A triangle's weights at the pixel centre; points and lines have none.
  float screen_barycentric[3] = {0, 0, 0};
  float perspective_barycentric[3] = {0, 0, 0};
  std::vector<CornerVertex> corners;  // 3, 2 or 1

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

// What one trace run found: the pixel (null for a vertex), a report per
// traced invocation, and the traces they point into.
struct TraceResult {
  std::unique_ptr<PixelSummary> pixel;
  std::vector<TraceReport> reports;
  std::vector<std::unique_ptr<Trace>> traces;
  std::vector<std::string> warnings;  // the draw's, and any disagreement between the draw and its replay
};

// Traces the fragments at `pixel`: the one the image shows, or with
// `layer` "all" every fragment in draw order, or "K" the K-th. Throws
// UsageError for a layer the pixel lacks and ShaderFailure when the draw or
// the replay stops (step budget).
TraceResult trace_pixel(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel,
                        const std::string& layer);

// Traces vertex `vertex` of mesh `mesh`, run in its batch as in the draw.
TraceResult trace_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh, uint32_t vertex);

}  // namespace glint
