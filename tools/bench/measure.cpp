// Timing the interpreter, the OSMesa drivers and a one-pixel trace.
#include "tools/bench/measure.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <memory>

#include "runtime/compare.h"
#include "tools/invocation/invocation.h"
#include "tools/scene/reference_input.h"
#include "tools/show/show_frame.h"
#include "interp/trace.h"
#include "runtime/threejs/geometry.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

namespace {

using Milliseconds = std::chrono::duration<double, std::milli>;

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return Milliseconds(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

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
  timing.frame_ms = median(samples);
  timing.samples = samples;
  return timing;
}

double time_reference_driver(const LoadedScene& loaded, const std::string& driver, int width, int height,
                             int threads, int frames) {
  ReferenceDriverOptions driver_options;
  driver_options.threads = threads;
  std::unique_ptr<ReferenceDriver> reference = make_reference_driver(driver, driver_options);
  std::vector<std::string> warnings;
  const ReferenceInput input = make_reference_input(loaded, width, height, true, warnings);
  return median(reference->time_application_frames(input.scene, frames).frame_ms);
}

ImagePixel pixel_to_trace(const Framebuffer& frame) {
  ImagePixel pixel{frame.width / 2, frame.height / 2};
  int64_t best = std::numeric_limits<int64_t>::max();
  for (int row = 0; row < frame.height; ++row) {
    for (int column = 0; column < frame.width; ++column) {
      if (!frame.covered[static_cast<size_t>(row) * frame.width + column]) continue;
      const int64_t dx = column - frame.width / 2, dy = row - frame.height / 2;
      if (dx * dx + dy * dy < best) {
        best = dx * dx + dy * dy;
        pixel = ImagePixel{column, row};
      }
    }
  }
  return pixel;
}

std::optional<double> time_show_frames(const LoadedScene& loaded, const RenderOptions& options, int frames) {
  std::unique_ptr<ShowRenderer> renderer;
  try {
    renderer = std::make_unique<ShowRenderer>(loaded, options, ShowRequest{"gl_FragColor", 0});
  } catch (const ShowExpressionError&) {
    return std::nullopt;
  }
  renderer->draw();
  std::vector<double> samples;
  for (int frame = 0; frame < frames; ++frame) {
    const auto started = std::chrono::steady_clock::now();
    renderer->draw();
    samples.push_back(elapsed_ms(started));
  }
  return median(samples);
}

double time_pixel_trace(const LoadedScene& loaded, const RenderOptions& options, ImagePixel pixel) {
  const auto started = std::chrono::steady_clock::now();
  const PixelFragments probed = probe_pixel(loaded, options, pixel);
  if (probed.visible >= 0) {
    const ProbedFragment& fragment = probed.fragments[static_cast<size_t>(probed.visible)];
    if (!fragment.start_registers.empty()) {
      FragmentReplay replay(fragment, *loaded.programs[fragment.mesh].fragment);
      TraceRecorder recorder(replay.executor(), fragment.lane);
      replay.run(&recorder);
    }
  }
  return elapsed_ms(started);
}

}  // namespace glint
