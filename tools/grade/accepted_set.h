// The accepted set of a task: every answer a teacher accepts (the models,
// per vertex or per fragment, V = normalize(-p) or from the camera, any
// coefficients) drawn by one reference pair whose uniforms choose the
// answer, and the coefficients fitted to a student's image when no function
// of theirs gives them.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "tools/grade/assignment.h"
#include "tools/grade/frames.h"
#include "tools/grade/reflection_models.h"
#include "tools/grade/scene_probes.h"

namespace glint::grade {

struct AcceptedAnswer {
  std::string model = "phong";  // lambert, phong, blinn_phong, cook_torrance, toon
  bool per_vertex = false;
  bool camera_view = false;     // V = normalize(cameraPosition - p), else normalize(-p)
  bool full_fresnel = false;    // Cook-Torrance: coefficients.f0 is a refractive index
  Coefficients coefficients;
  // "Phong reflection per fragment, V = normalize(-p), ka 0.3, kd 0.5, ks 0.8, n 50"
  std::string describe() const;
};

// Draws answers of the accepted set, each once per scene.
class AcceptedDrawer {
 public:
  explicit AcceptedDrawer(const Assignment& assignment);
  AcceptedDrawer(const AcceptedDrawer&) = delete;
  AcceptedDrawer& operator=(const AcceptedDrawer&) = delete;

  const Framebuffer& frame(const AcceptedAnswer& answer, const std::string& scene);
  // With the terms in place of the colour: (N·L, the specular factor, 0),
  // for Cook-Torrance (N·L, X - Y, Y) / 16; the specular factor is the
  // answer's n-th power (n = 1 gives the cosine itself).
  const Framebuffer& terms(const AcceptedAnswer& answer, const std::string& scene);
  // The answer drawn while watching its reflection call: C, L, N and both views' V (V_eye, V_camera).
  ProbedDraw vectors(const AcceptedAnswer& answer, const std::string& scene);

 private:
  void compile();
  FloatUniforms uniforms(const AcceptedAnswer& answer, bool terms) const;
  const Assignment& assignment_;
  ShaderPair sources_;
  std::unique_ptr<CompiledPair> programs_;
  std::map<std::string, Framebuffer> frames_;
};

// The coefficients of `answer`'s model, shading and view that make it
// closest to the student's image, by least squares over the pixels both
// cover (saturated pixels left out). False when the model cannot be fitted
// to an image (toon) or nothing is covered.
bool fit_to_image(AcceptedDrawer& drawer, const Framebuffer& student, const std::string& scene,
                  AcceptedAnswer& answer);

}  // namespace glint::grade
