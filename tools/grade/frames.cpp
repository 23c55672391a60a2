#include "tools/grade/frames.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <vector>

#include <unistd.h>

#include "runtime/threejs/geometry.h"
#include "runtime/scene.h"
#include "runtime/threejs/scene_loader.h"

namespace glint::grade {

namespace {

const char kFrameMagic[8] = {'G', 'L', 'G', 'R', 'F', 'R', 'M', '1'};

// The scene of `spec`, built once per process: building and merging the
// knot costs more than a 160x160 draw, and every check of every task draws
// the same few scenes again. Keyed by everything that builds it; a process
// grades one submission, so nothing of another student's is ever in it.
const Scene& built_scene(const SceneSpec& spec) {
  static std::mutex mutex;
  static std::vector<std::pair<SceneSpec, std::unique_ptr<Scene>>> built;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [key, scene] : built)
    if (key.name == spec.name && key.frame == spec.frame && key.lecture == spec.lecture) return *scene;
  auto scene = std::make_unique<Scene>(lecture_scene(spec.frame, "", ""));
  vary_lecture_scene(*scene, spec.lecture, "scene " + spec.name);
  built.emplace_back(spec, std::move(scene));
  return *built.back().second;
}

}  // namespace

void build_scenes(const Assignment& assignment) {
  for (const auto& [name, spec] : assignment.scenes) built_scene(spec);
}

namespace {

// A copy of the built scene whose materials (its own, not the cache's)
// carry the pair's shaders and the fitted uniforms; the geometry is shared.
Scene build_scene(const SceneSpec& spec, const ShaderPair& sources, const FloatUniforms& uniforms) {
  Scene scene = built_scene(spec);
  std::map<const Material*, std::shared_ptr<Material>> copies;
  for (auto& material : scene.materials) {
    auto copy = std::make_shared<Material>(*material);
    copy->vertex_shader = sources.vertex.text;
    copy->fragment_shader = sources.fragment.text;
    for (const auto& [name, value] : uniforms) copy->uniforms[name] = {{"type", "f"}, {"value", value}};
    copies[material.get()] = copy;
    material = copy;
  }
  for (Mesh& mesh : scene.meshes) {
    auto found = copies.find(mesh.material.get());
    if (found == copies.end()) throw std::logic_error("a mesh's material is not among the scene's");
    mesh.material = found->second;
  }
  return scene;
}

// The renderer of this process's grading draws, kept from draw to draw: a
// submission's checks draw some seventy small frames, and a fresh renderer's
// buffers, executors and vertex numbering cost more than a 160x160 draw.
// It keeps each pair's stages by program serial, and every draw clears the
// whole frame, so nothing of one draw reaches the next.
// A renderer is made from the limits alone, so the limits are its key.
ExecutionError draw_with_kept_renderer(const Scene& scene, const std::vector<MeshPrograms>& programs,
                                       const Limits& limits, const RenderObserverFactory& observers,
                                       Framebuffer& frame) {
  static std::mutex mutex;
  static std::unique_ptr<Renderer> renderer;
  static Limits kept;
  std::lock_guard<std::mutex> lock(mutex);
  if (!renderer || kept.width != limits.width || kept.height != limits.height ||
      kept.step_budget != limits.step_budget) {
    RenderOptions options;
    options.width = limits.width;
    options.height = limits.height;
    options.execution.step_budget = limits.step_budget;
    renderer.reset();
    renderer = std::make_unique<Renderer>(options);
    kept = limits;
  }
  renderer->set_observers(observers);
  try {
    const RenderResult& result = renderer->draw(scene, scene.cameras.front(), programs);
    // The observers are the caller's, and end with its draw.
    renderer->set_observers({});
    frame = result.frame;
    return result.error;
  } catch (...) {
    // A draw cut short (out of memory) leaves nothing for the next one.
    renderer.reset();
    throw;
  }
}

std::string stopped_message(const ExecutionError& error) {
  return error.file + ":" + std::to_string(error.where.line) + ": " + stage_name(error.stage) +
         " shader stopped: " + error.message;
}

}  // namespace

MaterialOptions grading_material() {
  MaterialOptions options;
  options.vertex_colors = true;
  return options;
}

DrawnFrame draw_programs(const CompiledPair& programs, const ShaderPair& sources, const SceneSpec& spec,
                         const Limits& limits, const FloatUniforms& uniforms, const RenderObserverFactory& observers) {
  DrawnFrame drawn;
  try {
    Scene scene = build_scene(spec, sources, uniforms);
    std::vector<MeshPrograms> mesh_programs(scene.meshes.size(), MeshPrograms{&programs.vertex, &programs.fragment});
    const ExecutionError error = draw_with_kept_renderer(scene, mesh_programs, limits, observers, drawn.frame);
    if (error.failed()) {
      drawn.failure = stopped_message(error);
      return drawn;
    }
    drawn.ok = true;
  } catch (const std::bad_alloc&) {
    throw;  // the grader reports the memory limit, not a broken scene
  } catch (const std::exception& error) {
    drawn.failure = std::string("cannot draw scene '") + spec.name + "': " + error.what();
  }
  return drawn;
}

DrawnFrame draw_pair(const ShaderPair& pair, const SceneSpec& spec, const Limits& limits) {
  CompiledPair compiled = compile_pair(pair, grading_material());
  if (!compiled.ok()) {
    DrawnFrame drawn;
    for (const Diagnostic& diagnostic : compiled.diagnostics)
      if (diagnostic.severity == Diagnostic::Severity::Error) drawn.failure += format_diagnostic(diagnostic) + "\n";
    return drawn;
  }
  return draw_programs(compiled, pair, spec, limits);
}

ShaderPair load_reference(const ReferenceShaders& reference) {
  try {
    if (!reference.page.empty()) {
      ShaderPair pair = load_page(reference.page + "#" + reference.vertex_id + "," + reference.fragment_id);
      if (!reference.shared_id.empty()) {
        const std::string shared = load_page_block(reference.page, reference.shared_id).text + "\n";
        pair.vertex.text = shared + pair.vertex.text;
        pair.fragment.text = shared + pair.fragment.text;
        pair.vertex.first_line = pair.fragment.first_line = 1;
        pair.vertex.first_column = pair.fragment.first_column = 1;
      }
      return pair;
    }
    return ShaderPair{load_shader_file(reference.vertex_file), load_shader_file(reference.fragment_file)};
  } catch (const SourceError& error) {
    throw AssignmentError("reference '" + reference.name + "': " + error.what());
  }
}

double psnr(const Framebuffer& a, const Framebuffer& b) {
  const std::vector<uint8_t> first = a.rgba8(), second = b.rgba8();
  double squares = 0;
  size_t count = 0;
  for (size_t pixel = 0; pixel < a.covered.size(); ++pixel) {
    for (int channel = 0; channel < 3; ++channel) {
      const double difference = double(first[pixel * 4 + channel]) - double(second[pixel * 4 + channel]);
      squares += difference * difference;
      ++count;
    }
  }
  if (count == 0 || squares == 0) return 99.0;
  return 20.0 * std::log10(255.0 / std::sqrt(squares / double(count)));
}

namespace {

std::vector<double> luminance(const Framebuffer& frame) {
  const std::vector<uint8_t> bytes = frame.rgba8();
  std::vector<double> values(frame.covered.size());
  for (size_t pixel = 0; pixel < values.size(); ++pixel)
    values[pixel] = 0.299 * bytes[pixel * 4] + 0.587 * bytes[pixel * 4 + 1] + 0.114 * bytes[pixel * 4 + 2];
  return values;
}

}  // namespace

double ssim(const Framebuffer& a, const Framebuffer& b) {
  const std::vector<double> x = luminance(a), y = luminance(b);
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  const int window = 8, step = 4;
  double total = 0;
  int windows = 0;
  for (int top = 0; top + window <= a.height; top += step)
    for (int left = 0; left + window <= a.width; left += step) {
      double mean_x = 0, mean_y = 0;
      for (int row = top; row < top + window; ++row)
        for (int column = left; column < left + window; ++column) {
          mean_x += x[size_t(row) * a.width + column];
          mean_y += y[size_t(row) * a.width + column];
        }
      const double n = window * window;
      mean_x /= n;
      mean_y /= n;
      double var_x = 0, var_y = 0, covariance = 0;
      for (int row = top; row < top + window; ++row)
        for (int column = left; column < left + window; ++column) {
          const double dx = x[size_t(row) * a.width + column] - mean_x, dy = y[size_t(row) * a.width + column] - mean_y;
          var_x += dx * dx;
          var_y += dy * dy;
          covariance += dx * dy;
        }
      var_x /= n - 1;
      var_y /= n - 1;
      covariance /= n - 1;
      total += ((2 * mean_x * mean_y + c1) * (2 * covariance + c2)) /
               ((mean_x * mean_x + mean_y * mean_y + c1) * (var_x + var_y + c2));
      ++windows;
    }
  return windows ? total / windows : 1.0;
}

double mean_difference(const Framebuffer& a, const Framebuffer& b) {
  const std::vector<uint8_t> first = a.rgba8(), second = b.rgba8();
  double sum = 0;
  size_t count = 0;
  for (size_t pixel = 0; pixel < a.covered.size(); ++pixel) {
    if (!a.covered[pixel] && !b.covered[pixel]) continue;
    for (int channel = 0; channel < 3; ++channel)
      sum += std::abs(int(first[pixel * 4 + channel]) - int(second[pixel * 4 + channel]));
    ++count;
  }
  return count ? sum / (3.0 * double(count)) : 0.0;
}

int major_colors(const Framebuffer& frame, double& covered_fraction) {
  const std::vector<uint8_t> bytes = frame.rgba8();
  std::map<uint32_t, size_t> counts;
  size_t covered = 0;
  for (size_t pixel = 0; pixel < frame.covered.size(); ++pixel) {
    if (!frame.covered[pixel]) continue;
    ++covered;
    ++counts[uint32_t(bytes[pixel * 4]) << 16 | uint32_t(bytes[pixel * 4 + 1]) << 8 | bytes[pixel * 4 + 2]];
  }
  int major = 0;
  size_t in_major = 0;
  for (const auto& [color, count] : counts)
    if (count * 200 >= covered) {
      ++major;
      in_major += count;
    }
  covered_fraction = covered ? double(in_major) / double(covered) : 0.0;
  return major;
}

void save_frame(const std::string& path, const Framebuffer& frame) {
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    const std::vector<uint8_t> bytes = frame.rgba8();
    const int32_t size[2] = {frame.width, frame.height};
    stream.write(kFrameMagic, sizeof kFrameMagic);
    stream.write(reinterpret_cast<const char*>(size), sizeof size);
    stream.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    stream.write(reinterpret_cast<const char*>(frame.covered.data()), static_cast<std::streamsize>(frame.covered.size()));
    if (!stream) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  std::filesystem::rename(temporary, path);
}

bool load_frame(const std::string& path, Framebuffer& frame) {
  std::ifstream stream(path, std::ios::binary);
  char magic[8];
  int32_t size[2];
  if (!stream.read(magic, sizeof magic) || std::memcmp(magic, kFrameMagic, sizeof magic) != 0) return false;
  if (!stream.read(reinterpret_cast<char*>(size), sizeof size)) return false;
  if (size[0] < 1 || size[1] < 1 || size[0] > 4096 || size[1] > 4096) return false;
  const size_t pixels = size_t(size[0]) * size_t(size[1]);
  std::vector<uint8_t> bytes(pixels * 4);
  frame.covered.assign(pixels, 0);
  if (!stream.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) return false;
  if (!stream.read(reinterpret_cast<char*>(frame.covered.data()), static_cast<std::streamsize>(pixels))) return false;
  frame.width = size[0];
  frame.height = size[1];
  frame.color.resize(pixels * 4);
  // byte / 255 quantizes back to the same byte.
  for (size_t i = 0; i < bytes.size(); ++i) frame.color[i] = float(bytes[i]) / 255.0f;
  frame.depth.assign(pixels, 1.0f);
  return true;
}

}  // namespace glint::grade
