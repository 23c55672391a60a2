// Geometry entries of three.js Object Format 4, read the way r92's
// ObjectLoader.parseGeometries and BufferGeometryLoader read them.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "runtime/threejs/frustum.h"
#include "runtime/threejs/geometry.h"

namespace glint {

using nlohmann::json;

std::string describe_json_entry(const json& object, const std::string& kind) {
  std::string text = kind;
  if (object.is_object()) {
    auto name = object.find("name");
    if (name != object.end() && name->is_string() && !name->get<std::string>().empty()) {
      text += " '" + name->get<std::string>() + "'";
    }
    auto uuid = object.find("uuid");
    if (uuid != object.end() && uuid->is_string()) text += " (" + uuid->get<std::string>() + ")";
  }
  return text;
}

double json_number(const json& object, const char* key, const std::string& what) {
  auto found = object.find(key);
  if (found == object.end() || found->is_null()) return absent();
  if (!found->is_number()) throw SceneError(what + ": '" + key + "' must be a number");
  const double value = found->get<double>();
  if (!std::isfinite(value)) throw SceneError(what + ": '" + key + "' is not a finite number");
  return value;
}

bool json_bool(const json& object, const char* key, bool fallback, const std::string& what) {
  auto found = object.find(key);
  if (found == object.end() || found->is_null()) return fallback;
  if (!found->is_boolean()) throw SceneError(what + ": '" + key + "' must be true or false");
  return found->get<bool>();
}

std::string json_string(const json& object, const char* key, const std::string& fallback, const std::string& what) {
  auto found = object.find(key);
  if (found == object.end() || found->is_null()) return fallback;
  if (!found->is_string()) throw SceneError(what + ": '" + key + "' must be a string");
  return found->get<std::string>();
}

namespace {

std::vector<double> number_array(const json& object, const char* key, const std::string& what) {
  auto found = object.find(key);
  if (found == object.end() || found->is_null()) return {};
  if (!found->is_array()) throw SceneError(what + ": '" + key + "' must be an array of numbers");
  std::vector<double> values;
  values.reserve(found->size());
  for (const json& item : *found) {
    if (!item.is_number()) throw SceneError(what + ": '" + key + "' must hold only numbers");
    values.push_back(item.get<double>());
  }
  return values;
}

// The typed arrays BufferGeometryLoader builds: how a JSON number is stored.
enum class ArrayKind { Float32, Float64, Int8, Uint8, Uint8Clamped, Int16, Uint16, Int32, Uint32 };

bool array_kind_from_name(const std::string& name, ArrayKind& kind, int& bits, bool& is_signed) {
  struct Entry {
    const char* name;
    ArrayKind kind;
    int bits;
    bool is_signed;
  };
  static const Entry entries[] = {
      {"Float32Array", ArrayKind::Float32, 32, true}, {"Float64Array", ArrayKind::Float64, 64, true},
      {"Int8Array", ArrayKind::Int8, 8, true},        {"Uint8Array", ArrayKind::Uint8, 8, false},
      {"Uint8ClampedArray", ArrayKind::Uint8Clamped, 8, false},
      {"Int16Array", ArrayKind::Int16, 16, true},     {"Uint16Array", ArrayKind::Uint16, 16, false},
      {"Int32Array", ArrayKind::Int32, 32, true},     {"Uint32Array", ArrayKind::Uint32, 32, false},
  };
  for (const Entry& entry : entries) {
    if (name == entry.name) {
      kind = entry.kind;
      bits = entry.bits;
      is_signed = entry.is_signed;
      return true;
    }
  }
  return false;
}

// ECMAScript ToIntN / ToUintN: truncate toward zero, then wrap modulo 2^bits.
double to_integer(double value, int bits, bool is_signed) {
  if (!std::isfinite(value)) return 0;
  const double modulus = std::ldexp(1.0, bits);
  double wrapped = std::fmod(std::trunc(value), modulus);
  if (wrapped < 0) wrapped += modulus;
  if (is_signed && wrapped >= modulus / 2) wrapped -= modulus;
  return wrapped;
}

// The value a typed array of `kind` holds for `value`.
double stored_value(double value, ArrayKind kind, int bits, bool is_signed) {
  switch (kind) {
    case ArrayKind::Float32: return static_cast<float>(value);
    case ArrayKind::Float64: return value;
    case ArrayKind::Uint8Clamped:
      if (!(value > 0)) return 0;
      if (value >= 255) return 255;
      return std::nearbyint(value);  // ties to even, as ToUint8Clamp
    default: return to_integer(value, bits, is_signed);
  }
}

// WebGL's conversion of a normalized integer attribute to float
// (GLES 2.0 §2.1.2, Table 2.7: unsigned c / (2^b - 1), signed (2c + 1) / (2^b - 1)).
float normalized_to_float(double stored, int bits, bool is_signed) {
  const double range = std::ldexp(1.0, bits) - 1;
  return static_cast<float>(is_signed ? (2 * stored + 1) / range : stored / range);
}

// BufferGeometry.drawRange, when a file carries one: the renderer draws only
// indices (or, without an index, vertices) start .. start + count.
void apply_draw_range(Geometry& geometry, const json& entry, const json& data, const std::string& what) {
  const json* range = nullptr;
  if (entry.contains("drawRange")) range = &entry["drawRange"];
  if (data.contains("drawRange")) range = &data["drawRange"];
  if (range == nullptr || range->is_null()) return;
  if (!range->is_object()) throw SceneError(what + ": 'drawRange' must be {start, count}");
  const double start = defined_or(json_number(*range, "start", what + ": drawRange"), 0);
  const double count = json_number(*range, "count", what + ": drawRange");
  if (start < 0 || (!is_absent(count) && count < 0)) throw SceneError(what + ": 'drawRange' must not be negative");
  const size_t total = geometry.index.empty() ? geometry.vertex_count : geometry.index.size();
  const size_t first = static_cast<size_t>(std::min<double>(start, total));
  const size_t end = is_absent(count) ? total : static_cast<size_t>(std::min<double>(start + count, total));
  if (!geometry.index.empty()) {
    geometry.index = std::vector<uint32_t>(geometry.index.begin() + first, geometry.index.begin() + std::max(first, end));
    return;
  }
  for (VertexAttribute& attribute : geometry.attributes) {
    const size_t size = attribute.data.size();
    const size_t from = std::min(size, first * attribute.item_size);
    const size_t to = std::min(size, std::max(first, end) * attribute.item_size);
    attribute.data = std::vector<float>(attribute.data.begin() + from, attribute.data.begin() + to);
  }
  geometry.vertex_count = static_cast<uint32_t>(std::max(first, end) - first);
}

// BufferGeometryLoader takes the file's data.boundingSphere as it is:
// new Sphere( center (or the origin), radius (or 0) ).
void read_bounding_sphere(Geometry& geometry, const json& data, const std::string& what) {
  auto given = data.find("boundingSphere");
  if (given == data.end() || given->is_null()) return;
  const std::string where = what + ": boundingSphere";
  if (!given->is_object()) throw SceneError(where + " must be {center, radius}");
  BoundingSphere sphere;
  const std::vector<double> center = number_array(*given, "center", where);
  if (given->contains("center") && center.size() != 3) throw SceneError(where + ": 'center' must hold 3 numbers");
  if (center.size() == 3) sphere.center = glm::dvec3(center[0], center[1], center[2]);
  sphere.radius = defined_or(json_number(*given, "radius", where), 0);
  geometry.bounding_sphere = sphere;
}

std::shared_ptr<Geometry> load_buffer_geometry(const json& entry, const std::string& what) {
  auto data = entry.find("data");
  if (data == entry.end() || !data->is_object()) throw SceneError(what + ": 'data' must be an object");
  auto attributes = data->find("attributes");
  if (attributes == data->end() || !attributes->is_object()) {
    throw SceneError(what + ": 'data.attributes' must be an object");
  }

  auto geometry = std::make_shared<Geometry>();
  // 'position' as its typed array holds it (getX of a normalized attribute is the stored integer).
  std::vector<double> stored_positions;
  int position_item_size = 0;
  size_t most_vertices = 0;
  for (auto item = attributes->begin(); item != attributes->end(); ++item) {
    const std::string where = what + ": attribute '" + item.key() + "'";
    const json& attribute = item.value();
    if (!attribute.is_object()) throw SceneError(where + " must be an object");
    const double item_size = json_number(attribute, "itemSize", where);
    if (!(item_size >= 1 && item_size <= 4 && item_size == std::floor(item_size))) {
      throw SceneError(where + ": 'itemSize' must be 1, 2, 3 or 4");
    }
    ArrayKind kind;
    int bits = 32;
    bool is_signed = true;
    const std::string type = json_string(attribute, "type", "Float32Array", where);
    if (!array_kind_from_name(type, kind, bits, is_signed)) {
      throw SceneError(where + ": unknown array type '" + type + "'");
    }
    const bool normalized = json_bool(attribute, "normalized", false, where);
    const std::vector<double> values = number_array(attribute, "array", where);

    VertexAttribute result;
    result.name = item.key();
    result.item_size = static_cast<int>(item_size);
    // A trailing partial item is never drawn (count = length / itemSize, truncated).
    const size_t count = values.size() / result.item_size;
    result.data.reserve(count * result.item_size);
    const bool integer = kind != ArrayKind::Float32 && kind != ArrayKind::Float64;
    const bool position = result.name == "position";
    for (size_t i = 0; i < count * result.item_size; ++i) {
      const double stored = stored_value(values[i], kind, bits, is_signed);
      if (position) stored_positions.push_back(stored);
      result.data.push_back(integer && normalized ? normalized_to_float(stored, bits, is_signed)
                                                  : static_cast<float>(stored));
    }
    if (position) {
      geometry->vertex_count = static_cast<uint32_t>(count);
      position_item_size = result.item_size;
    }
    most_vertices = std::max(most_vertices, count);
    geometry->attributes.push_back(std::move(result));
  }
  const bool has_position = position_item_size != 0;

  auto index = data->find("index");
  if (index != data->end() && !index->is_null()) {
    const std::string where = what + ": index";
    if (!index->is_object()) throw SceneError(where + " must be an object");
    ArrayKind kind;
    int bits = 16;
    bool is_signed = false;
    const std::string type = json_string(*index, "type", "Uint16Array", where);
    if (!array_kind_from_name(type, kind, bits, is_signed) || kind == ArrayKind::Float32 ||
        kind == ArrayKind::Float64 || is_signed) {
      throw SceneError(where + ": type '" + type + "' cannot be an index (use Uint8Array, Uint16Array or Uint32Array)");
    }
    for (double value : number_array(*index, "array", where)) {
      geometry->index.push_back(static_cast<uint32_t>(stored_value(value, kind, bits, is_signed)));
    }
  }
  // r92's renderBufferDirect counts an indexed draw by its index and any
  // other by 'position' (Infinity without one, which WebGL takes as 0), so
  // without 'position' the vertices are all that the attributes hold.
  if (!has_position) geometry->vertex_count = geometry->index.empty() ? 0 : static_cast<uint32_t>(most_vertices);
  geometry->bounding_sphere = has_position ? three_attribute_bounding_sphere(stored_positions, position_item_size)
                                           : BoundingSphere{};
  read_bounding_sphere(*geometry, *data, what);
  apply_draw_range(*geometry, entry, *data, what);
  return geometry;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

LoadedGeometry load_geometry_json(const json& entry) {
  if (!entry.is_object()) throw SceneError("a 'geometries' entry is not an object");
  const std::string type = json_string(entry, "type", "", "geometry");
  const std::string what = describe_json_entry(entry, type.empty() ? "geometry" : type);
  if (type.empty()) throw SceneError(what + " has no 'type'");

  LoadedGeometry loaded;
  if (type == "BufferGeometry") {
    loaded.triangles = load_buffer_geometry(entry, what);
    loaded.vertex_list = loaded.triangles;
  } else {
    auto number = [&](const char* key) { return json_number(entry, key, what); };
    const bool buffer = ends_with(type, "BufferGeometry");
    const std::string shape = type.substr(0, type.size() - (buffer ? std::string("BufferGeometry").size()
                                                                    : std::string("Geometry").size()));
    GeneratedBuffers buffers;
    if (!buffer && !ends_with(type, "Geometry")) {
      throw SceneError(what + ": geometry type '" + type + "' is not supported");
    } else if (shape == "TorusKnot") {
      buffers = torus_knot_buffers({number("radius"), number("tube"), number("tubularSegments"),
                                    number("radialSegments"), number("p"), number("q")},
                                   what);
    } else if (shape == "Sphere") {
      buffers = sphere_buffers({number("radius"), number("widthSegments"), number("heightSegments"),
                                number("phiStart"), number("phiLength"), number("thetaStart"), number("thetaLength")},
                               what);
    } else if (shape == "Box" || shape == "Cube") {
      buffers = box_buffers({number("width"), number("height"), number("depth"), number("widthSegments"),
                             number("heightSegments"), number("depthSegments")},
                            what);
    } else if (shape == "Plane") {
      buffers = plane_buffers({number("width"), number("height"), number("widthSegments"), number("heightSegments")},
                              what);
    } else if (shape == "Cylinder" || shape == "Cone") {
      const bool cone = shape == "Cone";
      auto open = entry.find("openEnded");
      int open_ended = -1;
      if (open != entry.end() && !open->is_null()) {
        if (!open->is_boolean()) throw SceneError(what + ": 'openEnded' must be true or false");
        open_ended = open->get<bool>() ? 1 : 0;
      }
      buffers = cylinder_buffers({cone ? 0.0 : number("radiusTop"), cone ? number("radius") : number("radiusBottom"),
                                  number("height"), number("radialSegments"), number("heightSegments"), open_ended,
                                  number("thetaStart"), number("thetaLength")},
                                 what);
    } else if (shape == "Torus") {
      buffers = torus_buffers(
          {number("radius"), number("tube"), number("radialSegments"), number("tubularSegments"), number("arc")}, what);
    } else if (shape == "Icosahedron") {
      buffers = polyhedron_buffers(icosahedron_parameters(number("radius"), number("detail")), what);
    } else if (shape == "Octahedron") {
      buffers = polyhedron_buffers(octahedron_parameters(number("radius"), number("detail")), what);
    } else if (shape == "Tetrahedron") {
      buffers = polyhedron_buffers(tetrahedron_parameters(number("radius"), number("detail")), what);
    } else if (shape == "Polyhedron") {
      PolyhedronParameters parameters;
      parameters.vertices = number_array(entry, "vertices", what);
      parameters.indices = number_array(entry, "indices", what);
      parameters.radius = number("radius");
      // r92's ObjectLoader reads 'details' (a typo) while toJSON writes 'detail'; the page drew with 'detail'.
      parameters.detail = is_absent(number("detail")) ? number("details") : number("detail");
      buffers = polyhedron_buffers(parameters, what);
    } else {
      throw SceneError(what + ": geometry type '" + type + "' is not supported");
    }

    BoundingSphere sphere;
    if (buffer) {
      loaded.triangles = std::make_shared<Geometry>(buffer_geometry(buffers));
      loaded.vertex_list = loaded.triangles;
      sphere = three_attribute_bounding_sphere(std::vector<double>(buffers.positions.begin(), buffers.positions.end()), 3);
    } else {
      loaded.legacy = true;
      LegacyGeometry legacy = legacy_from_buffers(buffers);
      merge_vertices(legacy);
      loaded.triangles = std::make_shared<Geometry>(legacy_triangle_geometry(legacy));
      loaded.vertex_list = std::make_shared<Geometry>(legacy_vertex_list_geometry(legacy));
      sphere = three_points_bounding_sphere(legacy.vertices);
    }
    loaded.triangles->bounding_sphere = sphere;
    loaded.vertex_list->bounding_sphere = sphere;
  }
  for (const auto& geometry : {loaded.triangles, loaded.vertex_list}) {
    geometry->uuid = json_string(entry, "uuid", "", what);
    geometry->type = type;
  }
  return loaded;
}

}  // namespace glint
