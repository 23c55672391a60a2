// tools/check/: glint check as a library. Static checks (WebGL rules,
// interface, flow), then the scene drawn with the dynamic checker on every
// invocation, with what the draw itself warns about; stress cases with an
// fp64 shadow, the precision report and the pruning explanation on request.
// The drawing commands take their warnings from here too (draw_findings.h). Every finding whose example is an
// invocation of the scene as given carries the `glint debug` command that
// opens that very invocation. May include tools/invocation/, tools/scene/
// and below.
#pragma once

#include <string>
#include <vector>

#include "tools/check/check_report.h"
#include "tools/scene/scene_input.h"

namespace glint {

struct CheckOptions {
  bool stress = false;
  bool precision = false;
  bool explain = false;
  bool static_only = false;
  double threshold = 2.0;             // fp32-vs-fp64 departure to report, in 8-bit levels
  uint32_t ulps = 16;
  std::string precision_plot;         // --precision-plot OUT.png: the report's error against run time                 // --ulps: departure that names the line fp32 first leaves fp64 at
  std::string stress_size = "160x160";
  int threads = 1;
};

struct CheckResult {
  std::vector<CheckFinding> findings;  // merged, ordered by case, file and line
  CheckExtras extras;
};

// Throws UsageError for a bad --stress-size.
CheckResult run_check(const LoadedScene& loaded, const SceneOptions& scene, const CheckOptions& options);

// Sets `command` on every finding whose example invocation belongs to the
// scene as given: the fragment's pixel, with --layer when the image shows
// another fragment there, or the vertex. Each distinct pixel is probed once.
void attach_debug_commands(std::vector<CheckFinding>& findings, const LoadedScene& loaded, const SceneOptions& scene);

}  // namespace glint
