// Microbenchmarks of triangle setup, the rasterizer's quad walk and a whole
// frame of the lecture scene, apart from the shaders' cost.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "frontend/frontend.h"
#include "runtime/pipeline/rasterizer.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "runtime/pipeline/triangle_setup.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

namespace {

// Counts quads, so the walk cannot be optimised away.
class CountingSink : public QuadSink {
 public:
  void quad(const Quad& quad) override { covered_ += quad.coverage; }
  uint64_t covered() const { return covered_; }

 private:
  uint64_t covered_ = 0;
};

// Random triangles of about `size` pixels a side, counter-clockwise in GL, over a 500×500 frame.
std::vector<WindowVertex> random_triangles(int count, float size, std::vector<float>& varyings) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> position(20.0f, 480.0f), offset(-size, size);
  std::vector<WindowVertex> vertices;
  varyings.assign(static_cast<size_t>(count) * 3 * 6, 0.5f);
  for (int t = 0; t < count; ++t) {
    const float x = position(random), y = position(random);
    for (int k = 0; k < 3; ++k) {
      WindowVertex vertex;
      vertex.x = x + offset(random);
      vertex.y = y + offset(random);
      vertex.z = 0.5f;
      vertex.inverse_w = 0.25f;
      vertex.varyings = &varyings[(static_cast<size_t>(t) * 3 + k) * 6];
      vertices.push_back(vertex);
    }
  }
  return vertices;
}

void setup_triangles(benchmark::State& state) {
  std::vector<float> varyings;
  const std::vector<WindowVertex> vertices = random_triangles(1024, 8.0f, varyings);
  const TriangleSetup setup(500, 500, 6);
  const FaceState faces{false, false};
  SetupTriangle triangle;
  for (auto _ : state) {
    for (size_t v = 0; v + 2 < vertices.size(); v += 3) {
      benchmark::DoNotOptimize(setup.setup(vertices[v], vertices[v + 1], vertices[v + 2], faces, triangle));
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 1024);
}
BENCHMARK(setup_triangles);

void rasterize_triangles(benchmark::State& state) {
  std::vector<float> varyings;
  const float size = static_cast<float>(state.range(0));
  const std::vector<WindowVertex> vertices = random_triangles(256, size, varyings);
  const TriangleSetup setup(500, 500, 6);
  const FaceState faces{false, false};
  std::vector<SetupTriangle> triangles;
  for (size_t v = 0; v + 2 < vertices.size(); v += 3) {
    SetupTriangle triangle;
    if (setup.setup(vertices[v], vertices[v + 1], vertices[v + 2], faces, triangle) == SetupOutcome::Drawn)
      triangles.push_back(triangle);
  }
  const PixelRegion whole{0, 499, 0, 499};
  CountingSink sink;
  uint64_t pixels = 0;
  for (auto _ : state) {
    for (const SetupTriangle& triangle : triangles) pixels += rasterize_triangle(triangle, 500, whole, sink);
  }
  benchmark::DoNotOptimize(sink.covered());
  state.SetItemsProcessed(static_cast<int64_t>(pixels));
  state.SetLabel("items = covered pixels");
}
BENCHMARK(rasterize_triangles)->Arg(2)->Arg(8)->Arg(32)->Arg(128);

constexpr const char* kFlatVertex = R"(varying vec3 point_color;
void main() { point_color = color; gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }
)";
constexpr const char* kFlatFragment = R"(varying vec3 point_color;
void main() { gl_FragColor = vec4(point_color, 1.0); }
)";

// The whole pipeline with the cheapest shaders: what a frame costs besides shading.
void lecture_frame(benchmark::State& state) {
  const Scene scene = lecture_scene(0, kFlatVertex, kFlatFragment);
  ShaderPair sources;
  sources.vertex.file = "flat.vert";
  sources.vertex.text = kFlatVertex;
  sources.fragment.file = "flat.frag";
  sources.fragment.text = kFlatFragment;
  MaterialOptions material;
  material.vertex_colors = true;
  const CompiledPair pair = compile_pair(sources, material);
  if (!pair.ok()) {
    state.SkipWithError("the flat shaders do not compile");
    return;
  }
  const std::vector<MeshPrograms> programs = {MeshPrograms{&pair.vertex, &pair.fragment}};
  RenderOptions options;
  options.width = options.height = static_cast<int>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  // Frame after frame, as an application draws: the renderer keeps its buffers and threads.
  Renderer renderer(options);
  for (auto _ : state) {
    const RenderResult& result = renderer.draw(scene, scene.cameras.front(), programs);
    benchmark::DoNotOptimize(result.frame.color.data());
  }
}
BENCHMARK(lecture_frame)->Args({500, 1})->Args({500, 2})->Unit(benchmark::kMillisecond);

}  // namespace

}  // namespace glint
