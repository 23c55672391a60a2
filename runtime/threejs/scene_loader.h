// runtime/threejs/: reading three.js r92's Object Format 4 (what
// scene.toJSON() writes) into a Scene, as r92's ObjectLoader and renderer
// would: geometry generators, cameras, textures, and the uniforms the
// renderer hands a ShaderMaterial. Includes interp/ and runtime/'s root only.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "runtime/scene.h"

namespace glint {

// Thrown for any input the loader cannot make sense of; `what()` is one line.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads three.js Object Format 4 (r92's scene.toJSON()). Throws SceneError.
Scene load_scene_file(const std::string& path);
Scene load_scene_json(const nlohmann::json& root, const std::string& source_name);

// The lecture's scene (lecture/README.md): TorusKnotGeometry(1, 0.3, 100, 20)
// with white vertex colours, PerspectiveCamera(45, 1, 1, 1000) at (0,0,5), a
// PointLight at (5,5,5) passed as `light_position`, and the knot rotated by
// x = y = 0.01 * frame. The material holds the given shader sources.
Scene lecture_scene(int frame, const std::string& vertex_shader, const std::string& fragment_shader);

// The lecture scene as an assignment's [scenes] table, or the command line,
// varies it: another mesh, the light or the camera elsewhere.
struct LectureVariation {
  std::string geometry = "torus_knot";  // or "sphere"
  double tubular_segments = 100, radial_segments = 20;  // torus knot
  double width_segments = 32, height_segments = 16;     // sphere
  glm::vec3 light_position{5.0f, 5.0f, 5.0f};
  // Moves the camera and sets the uniforms camera_position and eye_position,
  // the names under which students hand the camera to their shaders.
  std::optional<glm::vec3> camera_position;
  bool operator==(const LectureVariation&) const = default;
};

// Applies `variation` to a scene lecture_scene() built; `source_name` names
// it in a SceneError (a segment count out of range).
void vary_lecture_scene(Scene& scene, const LectureVariation& variation, const std::string& source_name);

// Picks a camera by name or by index ("0", "1", …); throws SceneError listing the cameras.
const Camera& choose_camera(const Scene& scene, const std::string& name_or_index);

}  // namespace glint
