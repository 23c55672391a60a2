// runtime/: a three.js scene drawn the way a GL driver draws it. This header is
// the model every part of runtime/ shares: what r92's scene.toJSON() describes,
// after the renderer's own conversions (legacy Geometry drawn non-indexed, world
// matrices composed). runtime/ includes interp/ and never frontend/ or tools/;
// its root headers (scene, framebuffer, observer, image, compare) include no
// subfolder, threejs/ includes the root, pipeline/ includes both, and
// reference/ (its own library) may include all of runtime/.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "interp/serial.h"

namespace glint {

// One vertex attribute, as a flat float array of item_size components.
struct VertexAttribute {
  std::string name;      // "position", "normal", "uv", "color", or a BufferGeometry's own
  int item_size = 3;     // 1..4
  std::vector<float> data;  // count * item_size floats (normalized integer types already converted)
};

enum class PrimitiveKind : uint8_t { Triangles, Lines, LineStrip, LineLoop, Points };

// three.js's Sphere, in double as JavaScript computes it.
struct BoundingSphere {
  glm::dvec3 center{0.0};
  double radius = 0.0;
};

struct Geometry {
  std::string uuid;
  std::string type;          // "TorusKnotGeometry", "BufferGeometry", …
  std::vector<VertexAttribute> attributes;
  std::vector<uint32_t> index;  // empty: vertices are drawn in order
  uint32_t vertex_count = 0;    // vertices per attribute
  // geometry.boundingSphere in object space, as r92's computeBoundingSphere
  // leaves it or the file gives it: what frustum culling tests. Unset for
  // geometry built by hand, which is never culled.
  std::optional<BoundingSphere> bounding_sphere;

  // Which geometry this is (the vertex stage keeps its numbering of equal
  // vertices by it); a Geometry is not changed once it has been drawn.
  Serial serial;

  const VertexAttribute* find(const std::string& name) const;
};

enum class Side : uint8_t { Front = 0, Back = 1, Double = 2 };

struct Texture;  // runtime/texture.h

struct Material {
  std::string uuid;
  std::string name;
  std::string type;       // "ShaderMaterial", "RawShaderMaterial", or another three.js material
  bool raw = false;       // RawShaderMaterial: no prelude
  bool vertex_colors = false;
  std::string vertex_shader;    // as the JSON holds it
  std::string fragment_shader;
  nlohmann::json uniforms = nlohmann::json::object();  // r92's form; read by declared GLSL type
  Side side = Side::Front;
  bool depth_test = true;
  bool depth_write = true;
  bool transparent = false;
  float opacity = 1.0f;
  bool color_write = true;
  // Textures its sampler uniforms name (uniform name -> texture), set by the loader.
  std::map<std::string, std::shared_ptr<Texture>> textures;
};

struct Camera {
  std::string uuid;
  std::string name;
  bool perspective = true;
  // PerspectiveCamera
  float fov = 50.0f, aspect = 1.0f;
  // OrthographicCamera
  float left = -1, right = 1, top = 1, bottom = -1;
  float near = 0.1f, far = 2000.0f, zoom = 1.0f;
  glm::mat4 world{1.0f};        // matrixWorld
  glm::mat4 projection{1.0f};   // projectionMatrix as three.js computes it
  // The same two in float64, as three.js holds them on JS numbers; uniforms
  // are computed from these when they agree with the float32 fields.
  glm::dmat4 world_exact{1.0};
  glm::dmat4 projection_exact{1.0};
};

struct Light {
  std::string uuid;
  std::string name;
  std::string type;             // "PointLight", "DirectionalLight", …
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  glm::mat4 world{1.0f};
  glm::vec3 position() const { return glm::vec3(world[3]); }
};

struct Mesh {
  std::string uuid;
  std::string name;
  std::string type = "Mesh";    // "Mesh", "Points", "Line", "LineSegments", "LineLoop"
  PrimitiveKind primitive = PrimitiveKind::Triangles;
  glm::mat4 world{1.0f};        // matrixWorld
  glm::dmat4 world_exact{1.0};  // matrixWorld in float64 (see Camera::world_exact)
  std::shared_ptr<const Geometry> geometry;
  std::shared_ptr<const Material> material;
  bool visible = true;
  bool frustum_culled = true;   // Object3D.frustumCulled: left out when its bounding sphere is out of view
};

struct Scene {
  std::vector<std::shared_ptr<Geometry>> geometries;
  std::vector<std::shared_ptr<Material>> materials;
  std::vector<Mesh> meshes;     // in three.js's draw order (opaque before transparent)
  std::vector<Camera> cameras;  // in tree order; the first is the default
  std::vector<Light> lights;
  std::vector<std::shared_ptr<Texture>> textures;  // the file's `textures`, decoded
  std::vector<std::string> warnings;               // what loading could not do as three.js does
  glm::vec3 background{0.0f};   // clear colour
  std::string source;           // file it came from, for messages
};

}  // namespace glint
