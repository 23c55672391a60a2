// --light-position, --camera-position and --geometry: the lecture scene
// varied from the command line, as an assignment's [scenes] table varies it,
// so that a grader's scene can be opened in trace and debug.
#pragma once

#include <string>

#include "runtime/threejs/scene_loader.h"

namespace glint {

struct SceneOptions;

// Reads the three spellings of `options` into `options.lecture`. Throws
// UsageError naming the option and an example.
void parse_lecture_variation(SceneOptions& options);

// The spellings that give `variation` back: "" for what the lecture has.
std::string spell_vector(glm::vec3 value);
std::string spell_geometry(const LectureVariation& variation);

}  // namespace glint
