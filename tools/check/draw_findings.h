// What the drawing commands (render, trace, diff) say about the shaders,
// taken from glint check so that check reports everything they warn about:
// the static findings and the draw's own warnings. The lecture's built-in
// shaders are left out: what glint check finds in them is not the student's
// business.
#pragma once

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

  void add_draw_warnings(const std::vector<std::string>& warnings);

  // For standard error: one line counting the findings with the command
  // that reports them; "" when there is nothing to say.
  std::string summary() const;

 private:
  const LoadedScene& loaded_;
  const SceneOptions& scene_;
  std::vector<CheckFinding> refusals_, others_;
};

}  // namespace glint
