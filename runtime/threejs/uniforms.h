// Uniform values for one draw: the three.js built-ins computed from the
// scene as r92 computes them, and the material's own uniforms read by the
// GLSL type the program declares.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "interp/executor.h"
#include "interp/program.h"
#include "runtime/scene.h"

namespace glint {

struct UniformAssignment {
  uint32_t reg = kNoRegister;
  Scalar value{};
};

// The matrices three.js hands a ShaderMaterial for one mesh.
struct MeshTransforms {
  glm::mat4 model{1.0f};       // modelMatrix = object.matrixWorld
  glm::mat4 view{1.0f};        // viewMatrix = camera.matrixWorldInverse
  glm::mat4 projection{1.0f};  // projectionMatrix
  glm::mat4 model_view{1.0f};  // modelViewMatrix = view * model
  glm::mat3 normal{1.0f};      // normalMatrix = inverse transpose of model_view's upper 3×3
  glm::vec3 camera_position{0.0f};  // cameraPosition = camera's world position
};

MeshTransforms mesh_transforms(const Mesh& mesh, const Camera& camera);

// Reads one material uniform's JSON value (r92's forms: numbers, {x,y,z},
// {r,g,b}, colour numbers, {elements:[…]}, flat arrays, struct {value:{…}})
// as the scalarized registers of `type`. Returns false, with `reason` set,
// when the value cannot be read as that type; `out` then holds zeros.
bool read_uniform_value(const nlohmann::json& value, const Type& type, std::vector<Scalar>& out,
                        std::string& reason);

// The registers' values of one uniform, as three.js would set it for this
// mesh: a built-in from `transforms`, else the material's value; a sampler
// holds its unit. What cannot be read is 0, with a warning appended.
std::vector<Scalar> uniform_value(const Variable& uniform, const Material& material, const MeshTransforms& transforms,
                                  const std::map<std::string, int>& sampler_units, std::vector<std::string>& warnings);

// Every register of every uniform the program reads, with its value. A
// uniform the material lacks reads zero, with a warning appended.
std::vector<UniformAssignment> resolve_uniforms(const Program& program, const Material& material,
                                                const MeshTransforms& transforms,
                                                std::vector<std::string>& warnings);

// three.js r92's refreshUniformsPoints sets a PointsMaterial's `scale` to
// half the drawing buffer's height, which only a draw knows: this sets the
// register of `scale` among `uniforms` when the material is one.
void set_points_scale(const Program& vertex, const Material& material, int height,
                      std::vector<UniformAssignment>& uniforms);

}  // namespace glint
