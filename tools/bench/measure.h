// The measurements of `glint bench`, each on an already loaded scene.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tools/invocation/invocation.h"
#include "tools/scene/scene_input.h"
#include "runtime/pipeline/render.h"

namespace glint {


// Replaces every TorusKnotGeometry of the scene with r92's
// TorusKnotGeometry(1, 0.3, tubular, radial), built as the lecture's is, so
// the triangle count can grow while the picture stays the same shape.
void retessellate_torus_knots(LoadedScene& loaded, int tubular_segments, int radial_segments);

// Triangles the scene submits (each mesh's index or vertex count / 3).
size_t submitted_triangles(const LoadedScene& loaded);

struct InterpreterTiming {
  double frame_ms = 0;  // median over the timed frames
  std::vector<double> samples;  // each timed frame
  RenderResult last;    // the last frame drawn, for its image and warnings
};

// Draws one untimed frame, then `frames` timed ones.
InterpreterTiming time_interpreter(const LoadedScene& loaded, const RenderOptions& options, int frames);

// Median frame time of `frames` frames through an OSMesa driver, timed as an
// application draws (ReferenceDriver::time_application_frames): clear, draw
// calls and glFinish, after the shaders are compiled, linked and the buffers
// uploaded and one untimed frame is drawn. Only one driver name and thread
// count may be used per process. Throws ReferenceError or std::runtime_error.
double time_reference_driver(const LoadedScene& loaded, const std::string& driver, int width, int height,
                             int threads, int frames);

// Median draw time of `frames` frames of `glint render --show gl_FragColor`
// (the probe at the end of main, read back per fragment) in one renderer,
// after one untimed frame; the probes are compiled before any timing.
// nullopt when the scene's shaders do not write gl_FragColor.
std::optional<double> time_show_frames(const LoadedScene& loaded, const RenderOptions& options, int frames);

// A covered pixel nearest the image centre, in image coordinates (origin at
// the top left); the centre when nothing is covered.
ImagePixel pixel_to_trace(const Framebuffer& frame);

// What `glint trace --pixel` computes in process: the frame drawn with a
// pixel probe, then the visible fragment's quad run again under a trace
// recorder. Returns milliseconds.
double time_pixel_trace(const LoadedScene& loaded, const RenderOptions& options, ImagePixel pixel);

}  // namespace glint
