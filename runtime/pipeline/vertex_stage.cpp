// Vertex stage: attribute binding, batched execution, output capture.
#include "runtime/pipeline/vertex_stage.h"

#include <algorithm>
#include <cstring>
#include <exception>

#include "runtime/pipeline/worker_pool.h"

namespace glint {

namespace {

// GLSL ES 1.00 §7.3 / GL ES 2.0 §2.7: components an attribute array does not
// supply, and a disabled attribute array, read from (0,0,0,1).
constexpr float kAttributeDefault[4] = {0.0f, 0.0f, 0.0f, 1.0f};

void bind_attributes(const Program& vertex, const Geometry& geometry,
                     std::vector<std::string>& warnings, std::vector<AttributeBinding>& bindings) {
  bindings.clear();
  for (const Variable& attribute : vertex.attributes) {
    if (attribute.first_register == kNoRegister) continue;  // pruned: the shader never reads it
    const VertexAttribute* source = geometry.find(attribute.name);
    if (source == nullptr) {
      warnings.push_back("attribute '" + attribute.name + "' is not in the geometry; it reads (0,0,0,1)");
    } else if (source->item_size < 1 || source->item_size > std::max<int>(4, attribute.type.register_count())) {
      warnings.push_back("attribute '" + attribute.name + "' has item size " + std::to_string(source->item_size) +
                         "; it reads (0,0,0,1)");
      source = nullptr;
    } else if (source->data.size() < static_cast<size_t>(geometry.vertex_count) * source->item_size) {
      warnings.push_back("attribute '" + attribute.name + "' holds fewer values than the geometry's " +
                         std::to_string(geometry.vertex_count) + " vertices; missing ones read 0");
    }
    // A matrix attribute takes one attribute slot per column (GLSL ES 1.00
    // §4.3.3); the geometry holds its columns one after another in each item,
    // and a column it lacks reads the default (0,0,0,1).
    const uint32_t registers = attribute.type.register_count();
    const uint32_t rows = std::max<uint32_t>(1, attribute.type.vector_size);
    for (uint32_t r = 0; r < registers; ++r) {
      AttributeBinding binding;
      binding.reg = attribute.first_register + r;
      binding.component = static_cast<int>(r);
      binding.constant = kAttributeDefault[(r % rows) % 4];
      if (source != nullptr && binding.component < source->item_size) binding.source = source;
      bindings.push_back(binding);
    }
  }
}

float attribute_value(const AttributeBinding& binding, uint32_t vertex) {
  if (binding.source == nullptr) return binding.constant;
  const size_t at = static_cast<size_t>(vertex) * binding.source->item_size + binding.component;
  return at < binding.source->data.size() ? binding.source->data[at] : 0.0f;
}

}  // namespace

void load_vertex_attributes(const Program& vertex, const Geometry& geometry, const std::vector<uint32_t>& vertices,
                            uint32_t first, int count, Executor& executor) {
  std::vector<std::string> warnings;  // render() reports them; a single invocation does not repeat them
  std::vector<AttributeBinding> bindings;
  bind_attributes(vertex, geometry, warnings, bindings);
  for (const AttributeBinding& binding : bindings) {
    Scalar* lanes = executor.lanes(binding.reg);
    for (int lane = 0; lane < count; ++lane) lanes[lane].f = attribute_value(binding, vertices[first + lane]);
  }
}

VaryingLayout link_varyings(const Program& vertex, const Program& fragment, std::vector<std::string>& warnings) {
  VaryingLayout layout;
  for (const Variable& input : fragment.varyings) {
    // A varying the fragment Program never reads is neither copied nor interpolated.
    if (input.first_register == kNoRegister) continue;
    VaryingLink link;
    link.name = input.name;
    link.fragment_register = input.first_register;
    link.components = input.type.register_count();
    link.offset = layout.components;
    const Variable* output = vertex.find_varying(input.name);
    if (output == nullptr || output->first_register == kNoRegister) {
      warnings.push_back("varying '" + input.name + "' is read by the fragment shader but never written by the "
                         "vertex shader; it reads 0");
    } else {
      link.vertex_register = output->first_register;
      link.components = std::min(link.components, output->type.register_count());
    }
    layout.components += link.components;
    layout.links.push_back(link);
  }
  return layout;
}

VaryingLayout vertex_output_layout(const Program& vertex) {
  VaryingLayout layout;
  for (const Variable& output : vertex.varyings) {
    if (output.first_register == kNoRegister) continue;
    VaryingLink link;
    link.name = output.name;
    link.vertex_register = output.first_register;
    link.components = output.type.register_count();
    link.offset = layout.components;
    layout.components += link.components;
    layout.links.push_back(link);
  }
  return layout;
}

VertexStage::VertexStage(const Program& vertex, WorkerPool* pool, VertexNumberings* numberings)
    : program_(vertex), pool_(pool), numberings_(numberings != nullptr ? numberings : &own_numberings_) {}

VertexStage::~VertexStage() = default;

ExecutionError VertexStage::run(const Geometry& geometry, const std::vector<UniformAssignment>& uniforms,
                                const VaryingLayout& layout, const ExecutionOptions& options, ShadedVertices& shaded,
                                std::vector<std::string>& warnings, RenderObserver* observer, size_t mesh) {
  shaded.components = layout.components;
  shaded.positions.clear();
  shaded.varyings.clear();

  std::vector<std::string> binding_warnings;
  bind_attributes(program_, geometry, binding_warnings, bindings_);

  // Non-indexed geometry, which three.js r92 makes of every Geometry,
  // repeats a shared vertex in each of its triangles; a vertex shader's
  // outputs depend only on its attributes and uniforms (GLSL ES 1.00 has no
  // gl_VertexID), so each distinct set of attribute values is shaded once.
  // An observer sees every vertex shaded.
  if (geometry.index.empty() && observer == nullptr) {
    number_distinct_vertices(geometry, shaded.slot_of_vertex);
  } else {
    number_used_vertices(geometry, shaded.slot_of_vertex, warnings);
  }

  shaded.positions.assign(vertices_.size(), glm::vec4(0.0f));
  shaded.varyings.assign(vertices_.size() * layout.components, 0.0f);
  shaded.clip_codes.resize(viewport_ ? vertices_.size() : 0);
  shaded.windows.resize(viewport_ ? vertices_.size() : 0);
  if (vertices_.empty()) return {};

  if (program_.builtins.position == kNoRegister) {
    warnings.push_back("the vertex shader never writes gl_Position; nothing is drawn");
  }

  warnings.insert(warnings.end(), binding_warnings.begin(), binding_warnings.end());
  const size_t batch_count = (vertices_.size() + kBatchLanes - 1) / kBatchLanes;
  // An observer sees the batches one at a time, in order.
  const size_t threads = pool_ != nullptr ? pool_->size() : 1;
  const size_t workers = observer != nullptr ? 1 : std::clamp<size_t>(threads, 1, batch_count);
  while (executors_.size() < workers) executors_.push_back(std::make_unique<Executor>(program_));
  errors_.assign(workers, ExecutionError{});
  failed_batch_.assign(workers, batch_count);
  auto task = [&](size_t worker) { shade(worker, workers, uniforms, layout, options, shaded, observer, mesh); };
  if (workers == 1) {
    task(0);
  } else {
    pool_->run(workers, task);
  }
  // The error of the earliest batch that stopped, as one thread would report it.
  const size_t first_failure = static_cast<size_t>(
      std::min_element(failed_batch_.begin(), failed_batch_.end()) - failed_batch_.begin());
  if (failed_batch_[first_failure] < batch_count) return errors_[first_failure];
  return {};
}

namespace {

// The 32 bits of the value a binding gives a vertex, so that equal means
// bit for bit equal (0.0 and -0.0 differ, as they may in a shader).
uint32_t attribute_bits(const AttributeBinding& binding, uint32_t vertex) {
  const float value = attribute_value(binding, vertex);
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// The same values for every vertex, whichever register they go to.
bool same_values(const AttributeBinding& a, const AttributeBinding& b) {
  return a.source == b.source && a.component == b.component && a.constant == b.constant;
}

const float* storage_of(const AttributeBinding& binding) {
  return binding.source != nullptr ? binding.source->data.data() : nullptr;
}

}  // namespace

// Indexed geometry shades each vertex its indices name once, as a
// post-transform cache would, in vertex order; with an observer,
// non-indexed geometry shades every vertex.
void VertexStage::number_used_vertices(const Geometry& geometry, std::vector<uint32_t>& slot_of_vertex,
                                       std::vector<std::string>& warnings) {
  distinct_ = nullptr;
  vertices_.clear();
  slot_of_vertex.assign(geometry.vertex_count, kNotShaded);
  if (geometry.index.empty()) {
    vertices_.resize(geometry.vertex_count);
    for (uint32_t v = 0; v < geometry.vertex_count; ++v) vertices_[v] = v;
  } else {
    bool out_of_range = false;
    for (uint32_t index : geometry.index) {
      if (index >= geometry.vertex_count) {
        out_of_range = true;
        continue;
      }
      slot_of_vertex[index] = 0;  // marked; numbered below in vertex order
    }
    if (out_of_range) warnings.push_back("geometry index refers past its " + std::to_string(geometry.vertex_count) +
                                         " vertices; those triangles are skipped");
    for (uint32_t v = 0; v < geometry.vertex_count; ++v) {
      if (slot_of_vertex[v] != kNotShaded) vertices_.push_back(v);
    }
  }
  for (uint32_t slot = 0; slot < vertices_.size(); ++slot) slot_of_vertex[vertices_[slot]] = slot;
}

bool VertexNumberings::Key::operator==(const Key& other) const {
  if (geometry != other.geometry || serial != other.serial || vertex_count != other.vertex_count ||
      storage != other.storage || bindings.size() != other.bindings.size())
    return false;
  for (size_t b = 0; b < bindings.size(); ++b)
    if (!same_values(bindings[b], other.bindings[b])) return false;
  return true;
}

VertexNumberings::Numbering VertexNumberings::number(const Geometry& geometry,
                                                     const std::vector<AttributeBinding>& bindings) {
  Numbering numbering;
  numbering.slots.assign(geometry.vertex_count, kNotShaded);
  // An open-addressing table of first vertices, keyed by a hash of the
  // attribute bits and checked value by value.
  size_t capacity = 16;
  while (capacity < 2 * static_cast<size_t>(geometry.vertex_count)) capacity *= 2;
  std::vector<uint32_t> table(capacity, kNotShaded);
  for (uint32_t v = 0; v < geometry.vertex_count; ++v) {
    uint64_t hash = 0x9e3779b97f4a7c15ull;
    for (const AttributeBinding& binding : bindings) {
      hash = (hash ^ attribute_bits(binding, v)) * 0xff51afd7ed558ccdull;
      hash ^= hash >> 29;
    }
    for (size_t at = hash & (capacity - 1);; at = (at + 1) & (capacity - 1)) {
      const uint32_t first = table[at];
      if (first == kNotShaded) {
        table[at] = v;
        numbering.slots[v] = static_cast<uint32_t>(numbering.vertices.size());
        numbering.vertices.push_back(v);
        break;
      }
      const bool equal = std::all_of(bindings.begin(), bindings.end(), [&](const AttributeBinding& binding) {
        return attribute_bits(binding, v) == attribute_bits(binding, first);
      });
      if (equal) {
        numbering.slots[v] = numbering.slots[first];
        break;
      }
    }
  }
  const size_t distinct = numbering.vertices.size();
  numbering.attribute_values.resize(bindings.size() * distinct);
  for (size_t b = 0; b < bindings.size(); ++b) {
    for (size_t slot = 0; slot < distinct; ++slot) {
      numbering.attribute_values[b * distinct + slot] = attribute_value(bindings[b], numbering.vertices[slot]);
    }
  }
  return numbering;
}

const VertexNumberings::Numbering& VertexNumberings::of(const Geometry& geometry,
                                                        const std::vector<AttributeBinding>& bindings) {
  Key key{&geometry, geometry.serial.value(), geometry.vertex_count, bindings, {}};
  for (const AttributeBinding& binding : bindings) key.storage.push_back(storage_of(binding));
  if (const Numbering* numbering = kept_.find(key)) return *numbering;
  const Numbering& numbering = kept_.keep(std::move(key), number(geometry, bindings));
  kept_.trim(kKeptEntries, [](const Numbering& kept) {
    return kept.vertices.size() + kept.slots.size() + kept.attribute_values.size();
  });
  return numbering;
}

void VertexStage::number_distinct_vertices(const Geometry& geometry, std::vector<uint32_t>& slot_of_vertex) {
  const VertexNumberings::Numbering& numbering = numberings_->of(geometry, bindings_);
  distinct_ = &numbering;
  vertices_ = numbering.vertices;
  slot_of_vertex = numbering.slots;
}

// Worker w shades batches w, w + workers, …; each batch writes only its own
// slots, so the results do not depend on the number of workers.
void VertexStage::shade(size_t worker, size_t workers, const std::vector<UniformAssignment>& uniforms,
                        const VaryingLayout& layout, const ExecutionOptions& options, ShadedVertices& shaded,
                        RenderObserver* observer, size_t mesh) {
  Executor& executor = *executors_[worker];
  for (const UniformAssignment& uniform : uniforms) {
    if (uniform.reg != kNoRegister) executor.broadcast(uniform.reg, uniform.value);
  }
  const size_t batch_count = (vertices_.size() + kBatchLanes - 1) / kBatchLanes;
  for (size_t batch_index = worker; batch_index < batch_count; batch_index += workers) {
    const size_t first = batch_index * kBatchLanes;
    const int count = static_cast<int>(std::min<size_t>(kBatchLanes, vertices_.size() - first));
    for (size_t b = 0; b < bindings_.size(); ++b) {
      Scalar* lanes = executor.lanes(bindings_[b].reg);
      if (distinct_ != nullptr) {
        const float* values = distinct_->values_of(b, first);
        for (int lane = 0; lane < count; ++lane) lanes[lane].f = values[lane];
      } else {
        for (int lane = 0; lane < count; ++lane) lanes[lane].f = attribute_value(bindings_[b], vertices_[first + lane]);
      }
    }
    const LaneMask present = first_lanes(count);
    InvocationBatch batch;
    if (observer != nullptr) {
      batch.executor = &executor;
      batch.stage = Stage::Vertex;
      batch.mesh = mesh;
      batch.real_lanes = present;
      for (int lane = 0; lane < count; ++lane) batch.vertex[lane] = vertices_[first + lane];
      observer->begin_batch(batch);
    }
    // Only gl_Position and the varyings are read afterwards.
    ExecutionError error = executor.run_for_outputs(present, options, observer);
    if (observer != nullptr) observer->end_batch(batch, error.failed() ? 0 : present);
    if (error.failed()) {
      errors_[worker] = error;
      failed_batch_[worker] = batch_index;
      return;
    }

    if (program_.builtins.position != kNoRegister) {
      for (int c = 0; c < 4; ++c) {
        const Scalar* lanes = executor.lanes(program_.builtins.position + c);
        for (int lane = 0; lane < count; ++lane) shaded.positions[first + lane][c] = lanes[lane].f;
      }
    }
    for (const VaryingLink& link : layout.links) {
      if (link.vertex_register == kNoRegister) continue;
      for (uint32_t c = 0; c < link.components; ++c) {
        const Scalar* lanes = executor.lanes(link.vertex_register + c);
        float* destination = shaded.varyings.data() + first * layout.components + link.offset + c;
        for (int lane = 0; lane < count; ++lane) destination[static_cast<size_t>(lane) * layout.components] = lanes[lane].f;
      }
    }
    if (viewport_) {
      viewport_->project(&shaded.positions[first], shaded.varyings_of(static_cast<uint32_t>(first)), layout.components,
                         static_cast<size_t>(count), &shaded.clip_codes[first], &shaded.windows[first]);
    }
  }
}

ExecutionError run_vertex_stage(const Program& vertex, const Geometry& geometry,
                                const std::vector<UniformAssignment>& uniforms, const VaryingLayout& layout,
                                const ExecutionOptions& options, ShadedVertices& shaded,
                                std::vector<std::string>& warnings, RenderObserver* observer, size_t mesh,
                                int threads) {
  WorkerPool pool(observer != nullptr ? 1 : threads);
  VertexStage stage(vertex, &pool);
  return stage.run(geometry, uniforms, layout, options, shaded, warnings, observer, mesh);
}

}  // namespace glint
