// Glue between the cli's LoadedScene and the reference drivers: the same
// meshes, shader text and programs handed to OSMesa, and glint's own vertex
// outputs laid out the way transform feedback captures the driver's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/scene/scene_input.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

// The whole text a driver compiles: the three.js prelude, then the student's
// text. A leading #version line stays first (GLSL ES §3.4), and for 300 es
// attribute/varying are mapped as r92 does for WebGL 2, as the frontend does.
std::string reference_shader_text(const std::string& prelude, const std::string& student, Stage stage);

struct ReferenceInput {
  ReferenceScene scene;
  std::vector<size_t> mesh_indices;  // scene.meshes[i] is loaded.scene.meshes[mesh_indices[i]]
};

// Every visible mesh with compiled programs, in draw order. With
// `triangles_only`, meshes glint does not rasterize yet (points, lines) are
// left out, so both sides draw the same; each one left out adds a warning.
ReferenceInput make_reference_input(const LoadedScene& loaded, int width, int height, bool triangles_only,
                                    std::vector<std::string>& warnings);

// Draws the scene once through the named driver ("llvmpipe" or "softpipe"),
// as `glint render --driver` does. Throws ReferenceError.
// What glint runs with, a line each: "glslang 12.0.0", and "Mesa 22.3.6
// (OSMesa llvmpipe, GL_VERSION 4.5 (Compatibility Profile) Mesa 22.3.6)" as
// a context made through OSMesa reports it, or what is missing when glint
// was built without OSMesa or Mesa cannot make one.
std::string library_versions();

ReferenceFrame draw_with_driver(const LoadedScene& loaded, const std::string& driver, int width, int height,
                                std::vector<std::string>& warnings);

}  // namespace glint
