// What the drawing commands (render, trace, diff) say about the shaders,
// taken from glint check so that check reports everything they warn about:
// the static findings, the draw's own warnings, and fragments that wrote NaN
// or Inf to gl_FragColor. The lecture's built-in shaders are left out: what
// glint check finds in them is not the student's business.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/check/check_report.h"
#include "tools/scene/scene_input.h"

namespace glint {

// Every material's static findings, what glint check reports before it runs
// anything, each with its source line.
std::vector<CheckFinding> static_findings(const LoadedScene& loaded);

// Whether a browser refuses to compile the shaders for this finding, so that
// the page draws nothing: WebGL 1 enforces GLSL ES 1.00 Appendix A (loop
// forms, constant indexing) and §7.2 (gl_FragColor or gl_FragData, not both).
bool browser_refuses(const CheckFinding& finding);

// One warning of the draw itself (a uniform the material does not set, a
// mesh that is not drawn, …) as a finding of kind "draw".
CheckFinding draw_finding(const std::string& warning);

// "glint check SCENE …": the command that reports everything about the scene.
std::string check_command(const SceneOptions& scene);

// Counts the fragments of a draw that wrote NaN or Inf to their colour
// output and were not discarded, as the framebuffer cannot show them (it
// stores NaN as 0, GL ES 2.0 §2.1.2), and keeps the first in reading order.
class NonFiniteColourWatch {
 public:
  explicit NonFiniteColourWatch(const std::vector<MeshPrograms>& programs);
  ~NonFiniteColourWatch();
  // Watches the fragment stages of a draw with `options`.
  void watch(RenderOptions& options);
  // A "nan-inf" finding naming the first such fragment, or none.
  std::optional<CheckFinding> finding() const;

 private:
  class Observer;
  std::vector<MeshPrograms> programs_;
  std::vector<std::unique_ptr<Observer>> observers_;
};

// What a drawing command prints about the shaders, gathered before and
// while it draws.
class DrawFindings {
 public:
  DrawFindings(const LoadedScene& loaded, const SceneOptions& scene);

  // Errors for which a browser refuses the shaders: the page draws nothing.
  const std::vector<CheckFinding>& refusals() const { return refusals_; }
  // The refusals in full, each with its line and caret, and what to do.
  std::string refusals_text(const std::string& draw_anyway_flag) const;
  // Counts the refusals with the other findings instead (the user draws anyway).
  void count_refusals();

  // After a draw with `options` that counted NaN or Inf colours, draws
  // again watching the fragment stages to find the first; a draw that
  // counted none costs nothing more.
  void find_non_finite_colours(const RenderResult& drawn, const RenderOptions& options);
  void add_draw_warnings(const std::vector<std::string>& warnings);

  // For standard error: the NaN fragments with the command that opens the
  // first, then one line counting the rest with the command that reports
  // them; "" when there is nothing to say.
  std::string summary() const;

 private:
  const LoadedScene& loaded_;
  const SceneOptions& scene_;
  std::vector<CheckFinding> refusals_, others_;
  std::unique_ptr<NonFiniteColourWatch> colours_;
};

}  // namespace glint
