// Drawing a shader pair on one of an assignment's scenes, and the image
// measures the checks use (PSNR, SSIM, colour counts), plus a small on-disk
// cache of reference frames shared by every submission of a batch.
#pragma once

#include <map>
#include <string>

#include "tools/grade/assignment.h"
#include "frontend/frontend.h"
#include "runtime/pipeline/render.h"

namespace glint::grade {

struct DrawnFrame {
  bool ok = false;
  Framebuffer frame;
  std::string failure;  // compile errors or where a shader stopped, in the student's lines
};

// Float uniforms a draw sets besides the scene's own (the accepted pair's grade_* parameters).
using FloatUniforms = std::map<std::string, float>;

// The material options every grading compile uses: a ShaderMaterial with vertex colours.
MaterialOptions grading_material();

// Builds every scene of `assignment` into this process's kept scenes, so
// that children forked afterwards find them built.
void build_scenes(const Assignment& assignment);

// Compiles `pair` and draws it.
DrawnFrame draw_pair(const ShaderPair& pair, const SceneSpec& scene, const Limits& limits);
// Draws already compiled programs, watched by `observers` when given.
DrawnFrame draw_programs(const CompiledPair& programs, const ShaderPair& sources, const SceneSpec& scene,
                         const Limits& limits, const FloatUniforms& uniforms = {},
                         const RenderObserverFactory& observers = {});

// The reference's shaders as the assignment names them; throws AssignmentError.
ShaderPair load_reference(const ReferenceShaders& reference);

// Whole-image measures on the 8-bit images; pixels neither side covers count as equal.
double psnr(const Framebuffer& a, const Framebuffer& b);
// Mean SSIM of the luminance over 8x8 windows (step 4), constants of Wang et al. 2004.
double ssim(const Framebuffer& a, const Framebuffer& b);
// Mean absolute RGB difference in levels over the pixels either side covers.
double mean_difference(const Framebuffer& a, const Framebuffer& b);
// Distinct RGB colours that each cover at least 0.5% of the covered pixels,
// and the fraction of covered pixels those colours cover.
int major_colors(const Framebuffer& frame, double& covered_fraction);

// Saves / loads a frame's 8-bit colour and coverage (not depth). load returns
// false when the file is missing or not such a file.
void save_frame(const std::string& path, const Framebuffer& frame);
bool load_frame(const std::string& path, Framebuffer& frame);

}  // namespace glint::grade
