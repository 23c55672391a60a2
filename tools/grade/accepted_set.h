// The accepted set of a task: every answer a teacher accepts (the models,
// per vertex or per fragment, V = normalize(-p) or from the camera, any
// coefficients) drawn by one reference pair whose uniforms choose the
// answer, and the coefficients fitted to a student's image when no function
// of theirs gives them.
#pragma once

#include <memory>
#include <string>

#include "tools/grade/assignment.h"
#include "tools/grade/frames.h"
#include "interp/kept_list.h"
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

// Draws answers of the accepted set, keeping the last few frames drawn. A
// submission's checks draw some fifty answers and ask again only for one of
// the last four, so keeping them all cost a fresh 0.5 MB of memory (a page
// fault per 4 KiB) each. A frame handed out stays valid while it is held.
// The accepted pair of `assignment` compiled into the process's kept
// compile, which AcceptedDrawer takes it from, so that children forked
// afterwards find it compiled. Throws AssignmentError when it does not compile.
void compile_accepted(const Assignment& assignment);

class AcceptedDrawer {
 public:
  using SharedFrame = std::shared_ptr<const Framebuffer>;
  static constexpr size_t kKeptFrames = 8;

  explicit AcceptedDrawer(const Assignment& assignment);
  AcceptedDrawer(const AcceptedDrawer&) = delete;
  AcceptedDrawer& operator=(const AcceptedDrawer&) = delete;

  SharedFrame frame(const AcceptedAnswer& answer, const std::string& scene);
  // With the terms in place of the colour: (N·L, the specular factor, 0),
  // for Cook-Torrance (N·L, X - Y, Y) / 16; the specular factor is the
  // answer's n-th power (n = 1 gives the cosine itself).
  SharedFrame terms(const AcceptedAnswer& answer, const std::string& scene);
  // The answer drawn while watching its reflection call: C, L, N and both
  // views' V (V_eye, V_camera). Every task's check of N, L and V asks for
  // the same few, so the last kKeptVectors are kept.
  static constexpr size_t kKeptVectors = 4;
  std::shared_ptr<const ProbedDraw> vectors(const AcceptedAnswer& answer, const std::string& scene);
  // How many frames were drawn, and how many were found kept.
  size_t drawn_frames() const { return drawn_frames_; }
  size_t kept_frames_found() const { return kept_frames_found_; }

 private:
  void compile();
  FloatUniforms uniforms(const AcceptedAnswer& answer, bool terms) const;
  SharedFrame kept_or_drawn(const std::string& key, const AcceptedAnswer& answer, const std::string& scene,
                            bool terms);
  const Assignment& assignment_;
  ShaderPair sources_;
  std::shared_ptr<const CompiledPair> programs_;
  KeptList<std::string, SharedFrame> kept_{kKeptFrames};
  KeptList<std::string, std::shared_ptr<const ProbedDraw>> kept_vectors_{kKeptVectors};
  size_t drawn_frames_ = 0, kept_frames_found_ = 0;
};

// The coefficients of `answer`'s model, shading and view that make it
// closest to the student's image, by least squares over the pixels both
// cover (saturated pixels left out). False when the model cannot be fitted
// to an image (toon) or nothing is covered.
bool fit_to_image(AcceptedDrawer& drawer, const Framebuffer& student, const std::string& scene,
                  AcceptedAnswer& answer);

}  // namespace glint::grade
