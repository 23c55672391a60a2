// glint check --stress: the scene redrawn under generated, hostile inputs
// (the light on the surface or behind it, grazing view, extreme shininess,
// near-singular and mirrored model matrices, huge and tiny coordinates, a
// 1e6 near/far ratio, degenerate and sub-pixel triangles, denormals), each
// with the fp64 shadow on.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "runtime/pipeline/render.h"
#include "runtime/scene.h"

namespace glint {

struct StressCase {
  std::string name;         // e.g. "light-on-surface", "shininess=1e4"
  std::string description;  // what it sets up, for the report
  Scene scene;
  Camera camera;
  std::vector<MeshPrograms> programs;
};

// The cases for `scene` drawn with `programs` (one per mesh). A case that
// needs a uniform the shaders do not declare (no "light" uniform, no
// shininess-like float) is left out, and `notes` says so.
std::vector<StressCase> make_stress_cases(const Scene& scene, const Camera& camera,
                                          const std::vector<MeshPrograms>& programs, std::vector<std::string>& notes);

}  // namespace glint
