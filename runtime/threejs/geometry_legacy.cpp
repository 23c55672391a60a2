// r92's legacy Geometry path: Geometry.fromBufferGeometry and mergeVertices
// (what every legacy constructor such as TorusKnotGeometry runs), and what
// the renderer draws for such a Geometry (DirectGeometry, setFromObject).
#include <cmath>
#include <vector>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

// JavaScript's Math.round: the nearest integer, halves rounded up.
int64_t javascript_round(double value) {
  const double lower = std::floor(value);
  return static_cast<int64_t>(value - lower >= 0.5 ? lower + 1 : lower);
}

// mergeVertices' key: the coordinates rounded to 4 decimals.
struct RoundedPosition {
  int64_t x = 0, y = 0, z = 0;
  bool operator==(const RoundedPosition&) const = default;
};
// splitmix64's finalizer, which spreads every input bit over the low bits
// the table indexes by.
uint64_t mix(uint64_t value) {
  value += 0x9E3779B97F4A7C15ull;
  value = (value ^ (value >> 30)) * 0xBF58476D1CE4E5B9ull;
  value = (value ^ (value >> 27)) * 0x94D049BB133111EBull;
  return value ^ (value >> 31);
}

uint64_t hash_of(const RoundedPosition& key) {
  return mix(mix(mix(static_cast<uint64_t>(key.x)) ^ static_cast<uint64_t>(key.y)) ^ static_cast<uint64_t>(key.z));
}

// The first vertex of each key, in one open-addressed table sized once, so
// that merging allocates per geometry and not per vertex.
class FirstOfEachKey {
 public:
  explicit FirstOfEachKey(size_t most_keys) {
    size_t size = 16;
    while (size < most_keys * 2) size *= 2;
    slots_.assign(size, kEmpty);
    keys_.reserve(most_keys);
  }
  // The number of `key` among the keys seen, adding it when new.
  uint32_t number_of(const RoundedPosition& key) {
    const size_t mask = slots_.size() - 1;
    for (size_t slot = static_cast<size_t>(hash_of(key)) & mask;; slot = (slot + 1) & mask) {
      if (slots_[slot] == kEmpty) {
        slots_[slot] = static_cast<uint32_t>(keys_.size());
        keys_.push_back(key);
        return slots_[slot];
      }
      if (keys_[slots_[slot]] == key) return slots_[slot];
    }
  }
  size_t count() const { return keys_.size(); }

 private:
  static constexpr uint32_t kEmpty = UINT32_MAX;
  std::vector<uint32_t> slots_;
  std::vector<RoundedPosition> keys_;
};

VertexAttribute make_attribute(const std::string& name, int item_size, size_t count) {
  VertexAttribute attribute;
  attribute.name = name;
  attribute.item_size = item_size;
  attribute.data.reserve(count * item_size);
  return attribute;
}

void push(VertexAttribute& attribute, const glm::dvec3& value) {
  attribute.data.insert(attribute.data.end(), {static_cast<float>(value.x), static_cast<float>(value.y),
                                               static_cast<float>(value.z)});
}

}  // namespace

LegacyGeometry legacy_from_buffers(const GeneratedBuffers& buffers) {
  LegacyGeometry geometry;
  const size_t count = buffers.vertex_count();
  const bool has_normals = !buffers.normals.empty();
  const bool has_uvs = !buffers.uvs.empty();
  geometry.vertices.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    geometry.vertices.emplace_back(buffers.positions[3 * i], buffers.positions[3 * i + 1], buffers.positions[3 * i + 2]);
  }
  auto normal_at = [&](uint32_t i) {
    return glm::dvec3(buffers.normals[3 * i], buffers.normals[3 * i + 1], buffers.normals[3 * i + 2]);
  };
  auto uv_at = [&](uint32_t i) { return glm::dvec2(buffers.uvs[2 * i], buffers.uvs[2 * i + 1]); };
  auto add_face = [&](uint32_t a, uint32_t b, uint32_t c, int material_index) {
    LegacyFace face;
    face.a = a;
    face.b = b;
    face.c = c;
    face.material_index = material_index;
    if (has_normals) {
      face.vertex_normals = {normal_at(a), normal_at(b), normal_at(c)};
      face.has_vertex_normals = true;
    }
    geometry.faces.push_back(face);
    if (has_uvs) geometry.face_vertex_uvs.push_back({uv_at(a), uv_at(b), uv_at(c)});
  };
  size_t face_count = 0;
  for (const GeneratedBuffers::Group& group : buffers.groups) face_count += group.count / 3;
  if (buffers.groups.empty()) face_count = (!buffers.index.empty() ? buffers.index.size() : count) / 3;
  geometry.faces.reserve(face_count);
  if (has_uvs) geometry.face_vertex_uvs.reserve(face_count);

  const bool indexed = !buffers.index.empty();
  if (!buffers.groups.empty()) {
    for (const GeneratedBuffers::Group& group : buffers.groups) {
      for (uint32_t j = group.start; j + 2 < group.start + group.count; j += 3) {
        if (indexed) {
          add_face(buffers.index[j], buffers.index[j + 1], buffers.index[j + 2], group.material_index);
        } else {
          add_face(j, j + 1, j + 2, group.material_index);
        }
      }
    }
  } else if (indexed) {
    for (size_t i = 0; i + 2 < buffers.index.size(); i += 3) {
      add_face(buffers.index[i], buffers.index[i + 1], buffers.index[i + 2], 0);
    }
  } else {
    for (uint32_t i = 0; i + 2 < count; i += 3) add_face(i, i + 1, i + 2, 0);
  }

  // computeFaceNormals, on the vertices as they are before merging.
  for (LegacyFace& face : geometry.faces) {
    const glm::dvec3& a = geometry.vertices[face.a];
    const glm::dvec3& b = geometry.vertices[face.b];
    const glm::dvec3& c = geometry.vertices[face.c];
    face.normal = three_normalize(three_cross(c - b, a - b));
  }
  return geometry;
}

size_t merge_vertices(LegacyGeometry& geometry) {
  // Vertices whose coordinates agree to 4 decimals become one; the first keeps its position.
  constexpr double precision = 1e4;
  FirstOfEachKey unique_keys(geometry.vertices.size());
  std::vector<glm::dvec3> unique;
  unique.reserve(geometry.vertices.size());
  std::vector<uint32_t> changes(geometry.vertices.size());
  for (uint32_t i = 0; i < geometry.vertices.size(); ++i) {
    const glm::dvec3& v = geometry.vertices[i];
    const RoundedPosition key{javascript_round(v.x * precision), javascript_round(v.y * precision),
                              javascript_round(v.z * precision)};
    changes[i] = unique_keys.number_of(key);
    if (changes[i] == unique.size()) unique.push_back(v);
  }

  // A face left with two equal corners is dropped, and its uvs with it.
  // Kept faces move down in place, in order.
  size_t kept = 0, kept_uvs = 0;
  for (size_t i = 0; i < geometry.faces.size(); ++i) {
    LegacyFace face = geometry.faces[i];
    face.a = changes[face.a];
    face.b = changes[face.b];
    face.c = changes[face.c];
    if (face.a == face.b || face.b == face.c || face.c == face.a) continue;
    geometry.faces[kept++] = face;
    if (i < geometry.face_vertex_uvs.size()) geometry.face_vertex_uvs[kept_uvs++] = geometry.face_vertex_uvs[i];
  }
  geometry.faces.resize(kept);
  geometry.face_vertex_uvs.resize(kept_uvs);

  const size_t removed = geometry.vertices.size() - unique.size();
  geometry.vertices = std::move(unique);
  return removed;
}

Geometry legacy_triangle_geometry(const LegacyGeometry& geometry) {
  const size_t count = geometry.faces.size() * 3;
  VertexAttribute positions = make_attribute("position", 3, count);
  VertexAttribute normals = make_attribute("normal", 3, count);
  VertexAttribute colors = make_attribute("color", 3, count);
  VertexAttribute uvs = make_attribute("uv", 2, count);
  const bool has_uvs = !geometry.face_vertex_uvs.empty();

  for (size_t f = 0; f < geometry.faces.size(); ++f) {
    const LegacyFace& face = geometry.faces[f];
    push(positions, geometry.vertices[face.a]);
    push(positions, geometry.vertices[face.b]);
    push(positions, geometry.vertices[face.c]);
    for (int corner = 0; corner < 3; ++corner) {
      push(normals, face.has_vertex_normals ? face.vertex_normals[corner] : face.normal);
      // No face has vertex colours, so every vertex takes face.color, which is white.
      push(colors, glm::dvec3(1.0));
    }
    if (has_uvs) {
      for (int corner = 0; corner < 3; ++corner) {
        // DirectGeometry substitutes (0, 0) for a face without uvs.
        const glm::dvec2 uv = f < geometry.face_vertex_uvs.size() ? geometry.face_vertex_uvs[f][corner] : glm::dvec2(0.0);
        uvs.data.push_back(static_cast<float>(uv.x));
        uvs.data.push_back(static_cast<float>(uv.y));
      }
    }
  }

  Geometry result;
  result.vertex_count = static_cast<uint32_t>(count);
  result.attributes.push_back(std::move(positions));
  result.attributes.push_back(std::move(normals));
  result.attributes.push_back(std::move(colors));
  if (has_uvs) result.attributes.push_back(std::move(uvs));
  return result;
}

Geometry legacy_vertex_list_geometry(const LegacyGeometry& geometry) {
  VertexAttribute positions = make_attribute("position", 3, geometry.vertices.size());
  for (const glm::dvec3& vertex : geometry.vertices) push(positions, vertex);
  Geometry result;
  result.vertex_count = static_cast<uint32_t>(geometry.vertices.size());
  result.attributes.push_back(std::move(positions));
  return result;
}

Geometry buffer_geometry(const GeneratedBuffers& buffers) {
  Geometry result;
  result.vertex_count = buffers.vertex_count();
  auto add = [&](const char* name, int item_size, const std::vector<float>& data) {
    if (data.empty()) return;
    VertexAttribute attribute;
    attribute.name = name;
    attribute.item_size = item_size;
    attribute.data = data;
    result.attributes.push_back(std::move(attribute));
  };
  add("position", 3, buffers.positions);
  add("normal", 3, buffers.normals);
  add("uv", 2, buffers.uvs);
  result.index = buffers.index;
  return result;
}

}  // namespace glint
