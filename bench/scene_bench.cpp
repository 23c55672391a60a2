// Microbenchmarks of building scenes: the lecture's knot (a legacy Geometry
// whose vertices are merged, as r92's mergeVertices does) at the lecture's
// tessellation and finer.
#include <benchmark/benchmark.h>

#include "runtime/threejs/geometry.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

namespace {

void lecture_scene_build(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lecture_scene(0, "", "").meshes.size());
}
BENCHMARK(lecture_scene_build)->Unit(benchmark::kMillisecond);

// TorusKnotGeometry(1, 0.3, T, T / 5) merged: 2 T² / 5 triangles.
void torus_knot_merge(benchmark::State& state) {
  const double tubular = static_cast<double>(state.range(0));
  const GeneratedBuffers buffers = torus_knot_buffers({1, 0.3, tubular, tubular / 5, absent(), absent()}, "bench");
  for (auto _ : state) {
    LegacyGeometry legacy = legacy_from_buffers(buffers);
    benchmark::DoNotOptimize(merge_vertices(legacy));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(tubular * tubular / 5));
}
BENCHMARK(torus_knot_merge)->Arg(100)->Arg(400)->Arg(800)->Unit(benchmark::kMillisecond);

}  // namespace

}  // namespace glint
