// What the interpreter sees while it draws a scene, for the checks that
// judge more than the image: the values a reflection function receives
// where main calls it (N, L, V at each pixel or vertex), and each fragment's
// varyings against its colour (a colour that is an affine function of the
// varyings was computed per vertex: Gouraud shading).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tools/grade/frames.h"

namespace glint::grade {

// Which call to watch: the first inlined call of `function` in `stage`,
// read when its body starts (parameters copied in, nothing changed yet).
// With no function, main's variables `main_locals` when main has run.
struct CaptureRequest {
  Stage stage = Stage::Fragment;
  std::string function;                 // the function's name, e.g. "PhongReflection"; "" for main's own variables
  std::vector<std::string> parameters;  // its parameters to read
  std::vector<std::string> main_locals;  // locals of main to read at the same moment
};

struct CallCapture {
  bool found = false;    // the program calls the function
  Stage stage = Stage::Fragment;
  uint32_t call_line = 0;              // the student's line of the call (of the last variable, for main's own)
  std::vector<std::string> names;      // what was read, in order
  std::vector<uint32_t> sizes;         // components of each
  // By invocation: the image pixel (y * width + x, top row first) of a
  // fragment, or the geometry vertex of a vertex; the first call's values.
  std::map<uint32_t, std::vector<float>> values;
  int width = 0;
  // The components of `name` in one invocation's values; nullptr when not read.
  const float* find(const std::vector<float>& values, const std::string& name) const;
};

// Each fragment's varyings (every component the fragment shader reads) and colour.
struct FragmentSamples {
  std::vector<std::vector<float>> inputs;
  std::vector<glm::dvec3> colors;
};

struct ProbedDraw {
  DrawnFrame drawn;
  CallCapture capture;
  FragmentSamples fragments;
};

// Draws and watches: the call of `request` when given, the fragments' varyings
// when `sample_fragments`.
ProbedDraw probed_draw(const CompiledPair& programs, const ShaderPair& sources, const SceneSpec& scene,
                       const Limits& limits, const FloatUniforms& uniforms, const CaptureRequest* request,
                       bool sample_fragments);

// How far the colour is from an affine function of the varyings: the RMS of
// the best affine fit's residual over the colour's own RMS deviation, the
// worst channel. Near 0 for Gouraud shading; negative when the colour does
// not vary enough to tell.
double colour_nonlinearity(const FragmentSamples& samples);

}  // namespace glint::grade
