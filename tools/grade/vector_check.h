// The vectors check: what a reflection function receives where main calls
// it, pixel by pixel (or vertex by vertex), against what the accepted
// conventions give there: N the normalized interpolated normal, L towards
// the light, V = normalize(-p) or normalize(cameraPosition - p).
#pragma once

#include <string>
#include <vector>

#include "tools/grade/function_check.h"
#include "tools/grade/reflection_check.h"
#include "tools/grade/scene_probes.h"

namespace glint::grade {

// A pixel (image coordinates, origin top left) or vertex that feedback
// names, kept with the result so a `glint debug` command can open it.
struct PixelNote {
  std::string scene;
  Stage stage = Stage::Fragment;
  int x = -1, y = -1;  // fragments
  int vertex = -1;     // vertices
  std::string what;    // e.g. "V differs"
  // The glint debug command that opens it, run in the submission's folder;
  // "" when glint cannot load the pair (shaders in JavaScript strings).
  std::string command;
};

Verdict judge_vectors(const ReflectionFunction& function, const CallCapture& student, const CallCapture& reference,
                      const std::string& scene, std::vector<PixelNote>& pixels);

}  // namespace glint::grade
