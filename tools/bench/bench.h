// tools/bench/: glint bench as a library. The interpreter's frame time
// against Mesa's llvmpipe and softpipe at the same size and thread count,
// with parse, trace and memory costs. Each driver runs in a child glint
// process (a hidden mode of the bench command), since Mesa fixes the driver
// and its threads once per process. May include tools/invocation/,
// tools/scene/ and below.
#pragma once

#include <string>
#include <thread>
#include <vector>

#include "tools/bench/report.h"
#include "tools/scene/scene_input.h"

namespace glint {

struct BenchOptions {
  SceneOptions scene;               // the shared options; `input` is set per scene
  std::vector<std::string> inputs;  // the scenes; none: the lecture's Phong sample
  int frames = 5;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool scaling = false;             // also against resolution and tessellation
};

struct BenchResult {
  std::vector<SceneBenchmark> scenes;
  std::vector<ScalingSeries> series;
  std::vector<std::string> warnings;  // drivers that could not be timed
};

// Throws ShaderFailure when a scene does not compile or a shader stops.
BenchResult run_bench(const BenchOptions& bench);

// The child's side: the median frame time of `driver` on the one scene, its
// torus knots re-tessellated as "TUBULARxRADIAL" when not empty. Throws
// ShaderFailure when the driver cannot draw it.
double time_driver_here(const BenchOptions& bench, const std::string& driver, const std::string& tessellation);

}  // namespace glint
