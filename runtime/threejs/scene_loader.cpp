// three.js Object Format 4 (r92's scene.toJSON()) read into a Scene: the
// object tree composed into world matrices as Object3D.updateMatrixWorld
// does, materials as MaterialLoader keeps them, and the meshes put in the
// order r92's WebGLRenderList sorts them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "runtime/threejs/frustum.h"
#include "runtime/threejs/geometry.h"
#include "runtime/scene.h"
#include "runtime/threejs/texture.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

using nlohmann::json;

const VertexAttribute* Geometry::find(const std::string& name) const {
  for (const VertexAttribute& attribute : attributes) {
    if (attribute.name == name) return &attribute;
  }
  return nullptr;
}

namespace {

// Deeper trees than this are refused rather than risking the stack.
constexpr int kMaxTreeDepth = 512;

glm::vec3 color_from_hex(double hex) {
  // Color.setHex: the integer's three bytes, each over 255.
  const int64_t value = static_cast<int64_t>(std::floor(hex));
  return glm::vec3(static_cast<float>(((value >> 16) & 255) / 255.0), static_cast<float>(((value >> 8) & 255) / 255.0),
                   static_cast<float>((value & 255) / 255.0));
}

// GLSL for the basic materials glint draws without shaders of their own,
// written after r92's points and meshbasic ShaderChunks: the colour is the
// material's `color` (times vertex colours), and PointsMaterial sizes its
// points as r92's points_vert does. They go through the ShaderMaterial
// prelude, which declares the matrices, `color` and linearToOutputTexel.
const char* const kBasicVertexShader = R"glsl(uniform float size;
uniform float scale;
#ifdef USE_COLOR
varying vec3 vColor;
#endif
void main() {
#ifdef USE_COLOR
  vColor.xyz = color.xyz;
#endif
  vec4 mvPosition = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mvPosition;
#ifdef DRAW_POINTS
#ifdef USE_SIZEATTENUATION
  gl_PointSize = size * (scale / -mvPosition.z);
#else
  gl_PointSize = size;
#endif
#endif
}
)glsl";

const char* const kBasicFragmentShader = R"glsl(uniform vec3 diffuse;
uniform float opacity;
#ifdef USE_COLOR
varying vec3 vColor;
#endif
void main() {
  vec4 diffuseColor = vec4(diffuse, opacity);
#ifdef USE_COLOR
  diffuseColor.rgb *= vColor;
#endif
  gl_FragColor = linearToOutputTexel(vec4(diffuseColor.rgb, diffuseColor.a));
}
)glsl";

// PointsMaterial and LineBasicMaterial: their shaders and uniforms as
// WebGLRenderer's refreshUniformsCommon/refreshUniformsPoints set them.
// `scale` (half the drawing buffer's height) is set by the draw.
void add_basic_material_shaders(const json& entry, Material& material, const std::string& what) {
  const bool points = material.type == "PointsMaterial";
  if (!points && material.type != "LineBasicMaterial") return;
  if (!material.vertex_shader.empty() || !material.fragment_shader.empty()) return;
  const double color = json_number(entry, "color", what);
  const double size = json_number(entry, "size", what);
  std::string defines;
  if (points) {
    defines = "#define DRAW_POINTS\n";
    if (json_bool(entry, "sizeAttenuation", true, what)) defines += "#define USE_SIZEATTENUATION\n";
  }
  material.vertex_shader = defines + kBasicVertexShader;
  material.fragment_shader = kBasicFragmentShader;
  material.uniforms = json::object();
  material.uniforms["diffuse"] = {{"value", is_absent(color) ? 0xffffff : color}};
  material.uniforms["opacity"] = {{"value", material.opacity}};
  material.uniforms["size"] = {{"value", is_absent(size) ? 1.0 : size}};
  material.uniforms["scale"] = {{"value", 1.0}};
}

std::shared_ptr<Material> load_material(const json& entry) {
  if (!entry.is_object()) throw SceneError("a 'materials' entry is not an object");
  const std::string type = json_string(entry, "type", "", "material");
  const std::string what = describe_json_entry(entry, type.empty() ? "material" : type);
  if (type.empty()) throw SceneError(what + " has no 'type'");

  auto material = std::make_shared<Material>();
  material->uuid = json_string(entry, "uuid", "", what);
  material->name = json_string(entry, "name", "", what);
  material->type = type;
  material->raw = type == "RawShaderMaterial";

  // r92 writes THREE.FaceColors (1) or THREE.VertexColors (2); later files write a boolean.
  auto colors = entry.find("vertexColors");
  if (colors != entry.end() && !colors->is_null()) {
    if (colors->is_boolean()) {
      material->vertex_colors = colors->get<bool>();
    } else if (colors->is_number()) {
      material->vertex_colors = colors->get<double>() != 0;
    } else {
      throw SceneError(what + ": 'vertexColors' must be a number or true/false");
    }
  }
  const double side = json_number(entry, "side", what);
  if (!is_absent(side)) {
    if (side != 0 && side != 1 && side != 2) throw SceneError(what + ": 'side' must be 0, 1 or 2");
    material->side = static_cast<Side>(static_cast<int>(side));
  }
  material->depth_test = json_bool(entry, "depthTest", true, what);
  material->depth_write = json_bool(entry, "depthWrite", true, what);
  material->transparent = json_bool(entry, "transparent", false, what);
  material->color_write = json_bool(entry, "colorWrite", true, what);
  const double opacity = json_number(entry, "opacity", what);
  if (!is_absent(opacity)) material->opacity = static_cast<float>(opacity);
  material->vertex_shader = json_string(entry, "vertexShader", "", what);
  material->fragment_shader = json_string(entry, "fragmentShader", "", what);
  auto uniforms = entry.find("uniforms");
  if (uniforms != entry.end() && !uniforms->is_null()) {
    if (!uniforms->is_object()) throw SceneError(what + ": 'uniforms' must be an object");
    material->uniforms = *uniforms;
  }
  add_basic_material_shaders(entry, *material, what);
  return material;
}

glm::dvec3 vector_field(const json& node, const char* key, const glm::dvec3& fallback, const std::string& what) {
  auto found = node.find(key);
  if (found == node.end()) return fallback;
  if (!found->is_array() || found->size() < 3) throw SceneError(what + ": '" + key + "' must be 3 numbers");
  glm::dvec3 value;
  for (int i = 0; i < 3; ++i) {
    if (!(*found)[i].is_number()) throw SceneError(what + ": '" + key + "' must be 3 numbers");
    value[i] = (*found)[i].get<double>();
  }
  return value;
}

// Object3D.matrix: the JSON's `matrix`, or (older files) position, rotation
// or quaternion, and scale composed as Object3D.updateMatrix does.
glm::dmat4 local_matrix(const json& node, const std::string& what) {
  auto matrix = node.find("matrix");
  if (matrix != node.end()) {
    if (!matrix->is_array() || matrix->size() != 16) throw SceneError(what + ": 'matrix' must be 16 numbers");
    double elements[16];
    for (int i = 0; i < 16; ++i) {
      const json& value = (*matrix)[i];
      if (!value.is_number()) throw SceneError(what + ": 'matrix' must be 16 numbers");
      elements[i] = value.get<double>();
      if (!std::isfinite(elements[i])) throw SceneError(what + ": 'matrix' holds a value that is not finite");
    }
    return three_matrix_from_elements(elements);
  }
  const glm::dvec3 position = vector_field(node, "position", glm::dvec3(0.0), what);
  const glm::dvec3 scale = vector_field(node, "scale", glm::dvec3(1.0), what);
  glm::dvec4 quaternion(0, 0, 0, 1);
  auto stored_quaternion = node.find("quaternion");
  auto rotation = node.find("rotation");
  if (stored_quaternion != node.end()) {
    if (!stored_quaternion->is_array() || stored_quaternion->size() != 4) {
      throw SceneError(what + ": 'quaternion' must be 4 numbers");
    }
    for (int i = 0; i < 4; ++i) {
      if (!(*stored_quaternion)[i].is_number()) throw SceneError(what + ": 'quaternion' must be 4 numbers");
      quaternion[i] = (*stored_quaternion)[i].get<double>();
    }
  } else if (rotation != node.end()) {
    const glm::dvec3 angles = vector_field(node, "rotation", glm::dvec3(0.0), what);
    std::string order = "XYZ";
    if (rotation->size() > 3 && (*rotation)[3].is_string()) order = (*rotation)[3].get<std::string>();
    quaternion = three_quaternion_from_euler(angles, order);
  }
  return three_compose(position, quaternion, scale);
}

// One drawable object waiting to be sorted, with r92's render-list keys.
struct RenderItem {
  Mesh mesh;
  double render_order = 0;
  size_t material_id = 0;
  size_t object_id = 0;
  double z = 0;
  int program_id = -1;
};

class SceneLoader {
 public:
  explicit SceneLoader(Scene& scene) : scene_(scene) {}

  void load(const json& root) {
    if (!root.is_object()) throw SceneError("the file is not a JSON object");
    auto metadata = root.find("metadata");
    if (metadata != root.end() && metadata->is_object()) {
      const std::string type = json_string(*metadata, "type", "", "metadata");
      if (type == "Geometry" || type == "BufferGeometry") {
        throw SceneError("this is a " + type + " file, not a scene (Object) file");
      }
    }
    load_geometries(root);
    load_materials(root);
    const std::string directory = std::filesystem::path(scene_.source).parent_path().string();
    scene_.textures = load_textures_json(root, directory, scene_.warnings);
    attach_textures(scene_.textures, scene_.materials);
    auto object = root.find("object");
    if (object == root.end() || !object->is_object()) throw SceneError("the file has no 'object' (the scene tree)");
    visit(*object, nullptr, true, 0);
    order_meshes();
  }

 private:
  void load_geometries(const json& root) {
    auto geometries = root.find("geometries");
    if (geometries == root.end() || geometries->is_null()) return;
    if (!geometries->is_array()) throw SceneError("'geometries' must be an array");
    for (const json& entry : *geometries) {
      LoadedGeometry loaded = load_geometry_json(entry);
      scene_.geometries.push_back(loaded.triangles);
      if (loaded.vertex_list != loaded.triangles) scene_.geometries.push_back(loaded.vertex_list);
      geometries_[loaded.triangles->uuid] = std::move(loaded);
    }
  }

  void load_materials(const json& root) {
    auto materials = root.find("materials");
    if (materials == root.end() || materials->is_null()) return;
    if (!materials->is_array()) throw SceneError("'materials' must be an array");
    for (const json& entry : *materials) {
      // The deprecated MultiMaterial holds its materials inline.
      if (entry.is_object() && entry.value("type", "") == "MultiMaterial") {
        const std::string what = describe_json_entry(entry, "MultiMaterial");
        auto members = entry.find("materials");
        if (members == entry.end() || !members->is_array() || members->empty()) {
          throw SceneError(what + ": 'materials' must be a non-empty array");
        }
        std::vector<MaterialEntry> list;
        for (const json& member : *members) list.push_back(add_material(member));
        materials_[json_string(entry, "uuid", "", what)] = std::move(list);
        continue;
      }
      MaterialEntry added = add_material(entry);
      materials_[added.material->uuid] = {added};
    }
  }

  struct MaterialEntry {
    std::shared_ptr<Material> material;
    size_t id = 0;
    bool visible = true;
  };

  MaterialEntry add_material(const json& entry) {
    MaterialEntry added;
    added.material = load_material(entry);
    added.visible = json_bool(entry, "visible", true, describe_json_entry(entry, added.material->type));
    added.id = scene_.materials.size();
    scene_.materials.push_back(added.material);
    return added;
  }

  // The material a drawable refers to. Multi-material objects draw every
  // group with its own material in three.js; glint draws the whole geometry
  // with the first.
  MaterialEntry material_for(const json& node, const std::string& what) {
    auto reference = node.find("material");
    if (reference == node.end() || reference->is_null()) {
      // three.js gives a Mesh without a material a default MeshBasicMaterial.
      if (!default_material_.material) {
        auto material = std::make_shared<Material>();
        material->type = "MeshBasicMaterial";
        default_material_.material = material;
        default_material_.id = scene_.materials.size();
        scene_.materials.push_back(material);
      }
      return default_material_;
    }
    std::string uuid;
    if (reference->is_string()) {
      uuid = reference->get<std::string>();
    } else if (reference->is_array() && !reference->empty() && (*reference)[0].is_string()) {
      uuid = (*reference)[0].get<std::string>();
    } else {
      throw SceneError(what + ": 'material' must be a material uuid or an array of them");
    }
    auto found = materials_.find(uuid);
    if (found == materials_.end()) {
      throw SceneError(what + " refers to material " + uuid + ", which the file does not define");
    }
    return found->second.front();
  }

  void visit(const json& node, const glm::dmat4* parent_world, bool shown, int depth) {
    if (!node.is_object()) throw SceneError("a 'children' entry is not an object");
    if (depth > kMaxTreeDepth) throw SceneError("the scene tree is nested deeper than " + std::to_string(kMaxTreeDepth));
    const std::string type = json_string(node, "type", "Object3D", "object");
    const std::string what = describe_json_entry(node, type);
    const size_t object_id = next_object_id_++;

    // Object3D.updateMatrixWorld: a root keeps its matrix as it is.
    const glm::dmat4 local = local_matrix(node, what);
    const glm::dmat4 world = parent_world ? three_multiply(*parent_world, local) : local;
    // r92's projectObject skips an invisible object and everything below it.
    shown = shown && json_bool(node, "visible", true, what);

    if (type == "Scene") {
      load_background(node, what);
    } else if (type == "PerspectiveCamera" || type == "OrthographicCamera") {
      add_camera(node, type, what, world);
    } else if (type == "PointLight" || type == "DirectionalLight" || type == "AmbientLight" || type == "SpotLight" ||
               type == "HemisphereLight" || type == "RectAreaLight") {
      if (shown) add_light(node, type, what, world);
    } else if (type == "Mesh" || type == "SkinnedMesh" || type == "Points" || type == "PointCloud" || type == "Line" ||
               type == "LineSegments" || type == "LineLoop") {
      add_drawable(node, type, what, world, shown, object_id);
    }
    // Group, Object3D, LOD, Bone and types glint does not know only carry their children.

    auto children = node.find("children");
    if (children == node.end() || children->is_null()) return;
    if (!children->is_array()) throw SceneError(what + ": 'children' must be an array");
    for (const json& child : *children) visit(child, &world, shown, depth + 1);
  }

  void load_background(const json& node, const std::string& what) {
    auto background = node.find("background");
    if (background_set_ || background == node.end()) return;
    // ObjectLoader takes only an integer colour; a texture background stays black here.
    if (background->is_number_integer() || background->is_number_unsigned() ||
        (background->is_number() && std::floor(background->get<double>()) == background->get<double>())) {
      scene_.background = color_from_hex(background->get<double>());
      background_set_ = true;
    } else if (!background->is_null() && !background->is_string() && !background->is_object()) {
      throw SceneError(what + ": 'background' must be a colour number");
    }
  }

  void add_camera(const json& node, const std::string& type, const std::string& what, const glm::dmat4& world) {
    CameraParameters parameters;
    parameters.perspective = type == "PerspectiveCamera";
    auto take = [&](const char* key, double& field) {
      const double value = json_number(node, key, what);
      if (!is_absent(value)) field = value;
    };
    take("near", parameters.near);
    take("far", parameters.far);
    take("zoom", parameters.zoom);
    if (parameters.perspective) {
      take("fov", parameters.fov);
      take("aspect", parameters.aspect);
    } else {
      take("left", parameters.left);
      take("right", parameters.right);
      take("top", parameters.top);
      take("bottom", parameters.bottom);
    }
    if (parameters.zoom == 0) throw SceneError(what + ": 'zoom' must not be 0");
    Camera camera;
    camera.uuid = json_string(node, "uuid", "", what);
    camera.name = json_string(node, "name", "", what);
    set_camera_projection(camera, parameters);
    camera.world_exact = world;
    camera.world = glm::mat4(world);
    scene_.cameras.push_back(camera);
  }

  void add_light(const json& node, const std::string& type, const std::string& what, const glm::dmat4& world) {
    Light light;
    light.uuid = json_string(node, "uuid", "", what);
    light.name = json_string(node, "name", "", what);
    light.type = type;
    const double color = json_number(node, "color", what);
    if (!is_absent(color)) light.color = color_from_hex(color);
    const double intensity = json_number(node, "intensity", what);
    if (!is_absent(intensity)) light.intensity = static_cast<float>(intensity);
    light.world = glm::mat4(world);
    scene_.lights.push_back(light);
  }

  void add_drawable(const json& node, const std::string& type, const std::string& what, const glm::dmat4& world,
                    bool shown, size_t object_id) {
    RenderItem item;
    Mesh& mesh = item.mesh;
    mesh.uuid = json_string(node, "uuid", "", what);
    mesh.name = json_string(node, "name", "", what);
    mesh.type = type == "PointCloud" ? "Points" : type == "SkinnedMesh" ? "Mesh" : type;
    if (mesh.type == "Points") {
      mesh.primitive = PrimitiveKind::Points;
    } else if (mesh.type == "Line") {
      // The deprecated Line mode 1 (THREE.LinePieces) means LineSegments.
      mesh.primitive = json_number(node, "mode", what) == 1 ? PrimitiveKind::Lines : PrimitiveKind::LineStrip;
    } else if (mesh.type == "LineSegments") {
      mesh.primitive = PrimitiveKind::Lines;
    } else if (mesh.type == "LineLoop") {
      mesh.primitive = PrimitiveKind::LineLoop;
    }

    auto reference = node.find("geometry");
    if (reference == node.end() || !reference->is_string()) throw SceneError(what + " has no 'geometry' uuid");
    auto geometry = geometries_.find(reference->get<std::string>());
    if (geometry == geometries_.end()) {
      throw SceneError(what + " refers to geometry " + reference->get<std::string>() +
                       ", which the file does not define");
    }
    mesh.geometry = mesh.primitive == PrimitiveKind::Triangles ? geometry->second.triangles
                                                               : geometry->second.vertex_list;
    const MaterialEntry material = material_for(node, what);
    mesh.material = material.material;
    mesh.world_exact = world;
    mesh.world = glm::mat4(world);
    mesh.visible = shown && material.visible;
    mesh.frustum_culled = json_bool(node, "frustumCulled", true, what);
    if (!mesh.visible) return;

    const double render_order = json_number(node, "renderOrder", what);
    item.render_order = is_absent(render_order) ? 0 : render_order;
    item.material_id = material.id;
    item.object_id = object_id;
    items_.push_back(std::move(item));
  }

  // r92's WebGLRenderList: opaque objects by renderOrder, program, material
  // and depth front to back; transparent ones by renderOrder and depth back
  // to front; the object id breaks ties. Depth is measured from the default
  // (first) camera.
  void order_meshes() {
    const glm::dmat4 screen = scene_.cameras.empty() ? glm::dmat4(1.0) : three_screen_matrix(scene_.cameras.front());
    for (RenderItem& item : items_) {
      const glm::dvec3 p(item.mesh.world_exact[3]);
      // Vector3.applyMatrix4, with its divide by w.
      const double w = 1 / (screen[0][3] * p.x + screen[1][3] * p.y + screen[2][3] * p.z + screen[3][3]);
      item.z = (screen[0][2] * p.x + screen[1][2] * p.y + screen[2][2] * p.z + screen[3][2]) * w;
    }
    std::vector<RenderItem> opaque, transparent;
    for (RenderItem& item : items_) (item.mesh.material->transparent ? transparent : opaque).push_back(std::move(item));

    // Programs are numbered in the order the first frame compiles them; that
    // frame sorts without them (material.program is not set yet).
    std::sort(opaque.begin(), opaque.end(), [](const RenderItem& a, const RenderItem& b) {
      if (a.render_order != b.render_order) return a.render_order < b.render_order;
      if (a.material_id != b.material_id) return a.material_id < b.material_id;
      if (a.z != b.z) return a.z < b.z;
      return a.object_id < b.object_id;
    });
    std::sort(transparent.begin(), transparent.end(), [](const RenderItem& a, const RenderItem& b) {
      if (a.render_order != b.render_order) return a.render_order < b.render_order;
      if (a.z != b.z) return a.z > b.z;
      return a.object_id < b.object_id;
    });
    std::map<std::tuple<bool, bool, std::string, std::string, std::string>, int> programs;
    for (std::vector<RenderItem>* list : {&opaque, &transparent}) {
      for (RenderItem& item : *list) {
        const Material& m = *item.mesh.material;
        auto key = std::make_tuple(m.raw, m.vertex_colors, m.type, m.vertex_shader, m.fragment_shader);
        auto found = programs.emplace(key, static_cast<int>(programs.size())).first;
        item.program_id = found->second;
      }
    }
    std::sort(opaque.begin(), opaque.end(), [](const RenderItem& a, const RenderItem& b) {
      if (a.render_order != b.render_order) return a.render_order < b.render_order;
      if (a.program_id != b.program_id) return a.program_id < b.program_id;
      if (a.material_id != b.material_id) return a.material_id < b.material_id;
      if (a.z != b.z) return a.z < b.z;
      return a.object_id < b.object_id;
    });
    for (std::vector<RenderItem>* list : {&opaque, &transparent}) {
      for (RenderItem& item : *list) scene_.meshes.push_back(std::move(item.mesh));
    }
  }

  Scene& scene_;
  std::map<std::string, LoadedGeometry> geometries_;
  std::map<std::string, std::vector<MaterialEntry>> materials_;
  MaterialEntry default_material_;
  std::vector<RenderItem> items_;
  size_t next_object_id_ = 0;
  bool background_set_ = false;
};

}  // namespace

Scene load_scene_json(const json& root, const std::string& source_name) {
  Scene scene;
  scene.source = source_name;
  try {
    SceneLoader(scene).load(root);
  } catch (const SceneError& error) {
    throw SceneError(source_name + ": " + error.what());
  } catch (const json::exception& error) {
    throw SceneError(source_name + ": unexpected JSON content (" + std::string(error.what()) + ")");
  } catch (const std::bad_alloc&) {
    throw SceneError(source_name + ": the scene is too large to load");
  }
  return scene;
}

Scene load_scene_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw SceneError(path + ": cannot open the file");
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw SceneError(path + ": cannot read the file");
  json root;
  try {
    root = json::parse(text.str());
  } catch (const json::parse_error& error) {
    throw SceneError(path + ": not valid JSON (" + std::string(error.what()) + ")");
  } catch (const json::exception& error) {
    throw SceneError(path + ": not valid JSON (" + std::string(error.what()) + ")");
  }
  return load_scene_json(root, path);
}

const Camera& choose_camera(const Scene& scene, const std::string& name_or_index) {
  for (const Camera& camera : scene.cameras) {
    if (!camera.name.empty() && camera.name == name_or_index) return camera;
  }
  for (const Camera& camera : scene.cameras) {
    if (camera.uuid == name_or_index) return camera;
  }
  const bool digits = !name_or_index.empty() && name_or_index.size() < 9 &&
                      std::all_of(name_or_index.begin(), name_or_index.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits) {
    const size_t index = std::stoul(name_or_index);
    if (index < scene.cameras.size()) return scene.cameras[index];
  }
  std::string list;
  for (size_t i = 0; i < scene.cameras.size(); ++i) {
    const Camera& camera = scene.cameras[i];
    list += (i ? ", " : "") + std::to_string(i) + " '" + (camera.name.empty() ? camera.uuid : camera.name) + "' (" +
            (camera.perspective ? "PerspectiveCamera" : "OrthographicCamera") + ")";
  }
  throw SceneError(scene.source + ": no camera '" + name_or_index + "'; the scene has " +
                   (scene.cameras.empty() ? std::string("no cameras") : list));
}

}  // namespace glint
