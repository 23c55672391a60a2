// The inputs an invocation may read but its Program holds no register for,
// because the shader as written does not read them (glint computes only what
// is read): built-ins, uniforms, varyings and attributes. A debugger shows
// them with the values the driver would have given, or says it does not
// know them.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "interp/program.h"
#include "tools/invocation/invocation.h"

namespace glint {

struct UnreadInput {
  enum class Role : uint8_t { BuiltIn, Uniform, Varying, Attribute };
  std::string name;
  Type type;
  Role role = Role::Uniform;  // where a listing puts it
  // One register file's worth per lane (four for a fragment's quad, one for
  // a vertex), in the type's register layout; empty when not known.
  std::vector<std::vector<Scalar>> lanes;
  std::vector<ScalarKind> kinds;
  // Why the value is what it is, when that is not plain: e.g. "interpolated
  // by glint for display: the fragment shader does not read it", or, for an
  // unknown value, why it is unknown.
  std::string note;
  bool known() const { return !lanes.empty(); }
};

// GL ES 2.0 §3.5.1: perspective-correct weights of the triangle's corners
// (clip-space positions) at a pixel centre given in normalized device
// coordinates, and the screen-space weights, solved in double.
void barycentrics(const glm::vec4 corners[3], double ndc_x, double ndc_y, float screen[3], float perspective[3]);

// What the fragment's shader may read and does not hold: gl_FragCoord and
// gl_FrontFacing from the draw, the material's uniforms, and varyings the
// vertex shader writes interpolated at each lane of the quad.
std::vector<UnreadInput> unread_fragment_inputs(const LoadedScene& loaded, const SceneOptions& scene,
                                                const ProbedFragment& fragment);

// What the vertex's shader may read and does not hold: the material's
// uniforms and the geometry's attributes.
std::vector<UnreadInput> unread_vertex_inputs(const LoadedScene& loaded, size_t mesh, uint32_t vertex);

}  // namespace glint
