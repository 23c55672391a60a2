// What the interpreter sees while it draws a scene, for the checks that
// judge more than the image: the values a reflection function receives
// where main calls it (N, L, V at each pixel or vertex), and each fragment's
// varyings against its colour (a colour that is an affine function of the
// varyings was computed per vertex: Gouraud shading).
#pragma once

#include <cstdint>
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

// The values read at each invocation, `stride` floats apiece, in one array
// and found by key. A map of vectors cost two allocations per fragment,
// a tenth of a submission's grading.
class CapturedValues {
 public:
  void set_stride(uint32_t stride) { stride_ = stride; }
  // Room for keys below `keys`, made at once: growing by doubling moved the
  // values and touched fresh pages at each step.
  void reserve(size_t keys);
  uint32_t stride() const { return stride_; }
  bool empty() const { return keys_.empty(); }
  size_t size() const { return keys_.size(); }
  bool contains(uint32_t key) const { return key < slot_of_.size() && slot_of_[key] >= 0; }
  // The invocation's values; nullptr when it was not read.
  const float* find(uint32_t key) const {
    return contains(key) ? data_.data() + size_t(slot_of_[key]) * stride_ : nullptr;
  }
  // Room for a new invocation's values, which the caller fills.
  float* add(uint32_t key);
  // The keys read, in ascending order.
  std::vector<uint32_t> keys() const;

 private:
  uint32_t stride_ = 0;
  std::vector<int32_t> slot_of_;  // by key: its place in keys_, or -1
  std::vector<uint32_t> keys_;    // in the order read
  std::vector<float> data_;
};

struct CallCapture {
  bool found = false;    // the program calls the function
  Stage stage = Stage::Fragment;
  uint32_t call_line = 0;              // the student's line of the call (of the last variable, for main's own)
  std::vector<std::string> names;      // what was read, in order
  std::vector<uint32_t> sizes;         // components of each; 0 when the program has no such variable there
  // By invocation: the image pixel (y * width + x, top row first) of a
  // fragment, or the geometry vertex of a vertex; the first call's values.
  CapturedValues values;
  int width = 0;
  // Where `name`'s components start in every invocation's values; kNotRead
  // when the program has no such variable there.
  static constexpr uint32_t kNotRead = UINT32_MAX;
  uint32_t offset_of(const std::string& name) const;
  // The components of `name` in one invocation's values; nullptr when not read.
  const float* find(const float* values, const std::string& name) const;
};

// Each fragment's varyings (every component the fragment shader reads) and colour.
struct FragmentSamples {
  size_t input_count = 0;     // varying components per fragment
  std::vector<float> inputs;  // input_count per fragment, in the order of `colors`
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
