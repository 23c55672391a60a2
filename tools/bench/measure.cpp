// Timing the interpreter, the OSMesa drivers and a one-pixel trace.
#include "tools/bench/measure.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <memory>

#include "tools/scene/reference_input.h"
#include "interp/trace.h"
#include "runtime/threejs/geometry.h"
#include "runtime/pipeline/pixel_history.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

namespace {

using Milliseconds = std::chrono::duration<double, std::milli>;

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return Milliseconds(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

double median_of(std::vector<double> samples) {
  if (samples.empty()) return 0;
  std::sort(samples.begin(), samples.end());
  const size_t middle = samples.size() / 2;
  return samples.size() % 2 == 1 ? samples[middle] : 0.5 * (samples[middle - 1] + samples[middle]);
}

void retessellate_torus_knots(LoadedScene& loaded, int tubular_segments, int radial_segments) {
  std::shared_ptr<Geometry> replacement;
  for (Mesh& mesh : loaded.scene.meshes) {
    if (!mesh.geometry || mesh.geometry->type != "TorusKnotGeometry") continue;
    if (!replacement) {
      const TorusKnotParameters parameters{1, 0.3, static_cast<double>(tubular_segments),
                                           static_cast<double>(radial_segments), absent(), absent()};
      LegacyGeometry knot = legacy_from_buffers(torus_knot_buffers(parameters, "benchmark knot"));
      merge_vertices(knot);
      replacement = std::make_shared<Geometry>(legacy_triangle_geometry(knot));
      replacement->uuid = "benchmark-torus-knot";
      replacement->type = "TorusKnotGeometry";
      loaded.scene.geometries.push_back(replacement);
    }
    mesh.geometry = replacement;
  }
}

size_t submitted_triangles(const LoadedScene& loaded) {
  size_t triangles = 0;
  for (size_t i = 0; i < loaded.scene.meshes.size(); ++i) {
    const Mesh& mesh = loaded.scene.meshes[i];
    if (!mesh.visible || !mesh.geometry || mesh.primitive != PrimitiveKind::Triangles) continue;
    const Geometry& geometry = *mesh.geometry;
    triangles += (geometry.index.empty() ? geometry.vertex_count : geometry.index.size()) / 3;
  }
  return triangles;
}

InterpreterTiming time_interpreter(const LoadedScene& loaded, const RenderOptions& options, int frames) {
  InterpreterTiming timing;
  // As an application draws: one renderer, frame after frame, after a
  // first frame that sizes its buffers and starts its threads.
  Renderer renderer(options);
  renderer.draw(loaded.scene, *loaded.camera, loaded.programs);
  std::vector<double> samples;
  for (int frame = 0; frame < frames; ++frame) {
    const auto started = std::chrono::steady_clock::now();
    renderer.draw(loaded.scene, *loaded.camera, loaded.programs);
    samples.push_back(elapsed_ms(started));
  }
  timing.last = renderer.take_result();
  timing.frame_ms = median_of(samples);
  timing.samples = samples;
  return timing;
}

double time_reference_driver(const LoadedScene& loaded, const std::string& driver, int width, int height,
                             int threads, int frames) {
  ReferenceDriverOptions driver_options;
  driver_options.threads = threads;
  std::unique_ptr<ReferenceDriver> reference = make_reference_driver(driver, driver_options);
  std::vector<std::string> warnings;
  ReferenceInput input = make_reference_input(loaded, width, height, true, warnings);
  input.scene.capture_vertex_outputs = false;
  input.scene.warm_up = true;
  std::vector<double> samples;
  for (int frame = 0; frame < frames; ++frame) {
    samples.push_back(reference->draw(input.scene).draw_ms);
    input.scene.warm_up = false;  // the shaders are compiled now
  }
  return median_of(samples);
}

void pixel_to_trace(const Framebuffer& frame, int& x, int& top_row) {
  x = frame.width / 2;
  top_row = frame.height / 2;
  int64_t best = std::numeric_limits<int64_t>::max();
  for (int row = 0; row < frame.height; ++row) {
    for (int column = 0; column < frame.width; ++column) {
      if (!frame.covered[static_cast<size_t>(row) * frame.width + column]) continue;
      const int64_t dx = column - frame.width / 2, dy = row - frame.height / 2;
      if (dx * dx + dy * dy < best) {
        best = dx * dx + dy * dy;
        x = column;
        top_row = row;
      }
    }
  }
}

double time_pixel_trace(const LoadedScene& loaded, const RenderOptions& options, int x, int top_row) {
  const auto started = std::chrono::steady_clock::now();
  PixelProbe probe(x, options.height - 1 - top_row);
  RenderOptions probed = options;
  probed.probe = &probe;
  render(loaded.scene, *loaded.camera, loaded.programs, probed);
  const int visible = probe.visible();
  if (visible >= 0) {
    const ProbedFragment& fragment = probe.fragments()[static_cast<size_t>(visible)];
    const Program& program = *loaded.programs[fragment.mesh].fragment;
    if (!fragment.start_registers.empty()) {
      Executor executor(program);
      load_probed_quad(fragment, executor);
      auto recorder = std::make_unique<TraceRecorder>(executor, fragment.lane);
      executor.run(LaneMask{0xf}, fragment.execution, recorder.get());
    }
  }
  return elapsed_ms(started);
}

}  // namespace glint
