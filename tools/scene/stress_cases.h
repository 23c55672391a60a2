// The stress cases of glint check --stress, and the same case for glint
// debug and trace (--stress CASE), so that a stress finding's invocation can
// be opened: the scene redrawn under generated, hostile inputs
// (the light on the surface, at the eye, behind it and at grazing
// incidence; the camera orbited to grazing views and a square seen edge-on,
// dark and under a bright specular lobe; shininess and roughness at 0, 1e-3
// and 1e3 and beyond; near-singular and mirrored model matrices, huge and
// tiny coordinates; near and far planes 1e6 and 1e14 apart; a coarsely
// tessellated mesh; degenerate and sub-pixel triangles, denormals), each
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

struct LoadedScene;
// Replaces the loaded scene, its camera and its programs with stress case
// `name`'s. Throws UsageError, listing the cases, when there is none of that name.
void apply_stress_case(LoadedScene& loaded, const std::string& name);

}  // namespace glint
