// Drawing a scene with a DynamicChecker on every vertex and fragment.
#pragma once

#include <string>
#include <vector>

#include "tools/check/check_report.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"

namespace glint {

struct DynamicRunOptions {
  bool shadow_fp64 = false;      // also measure fp32 against fp64 (stress cases)
  double level_threshold = 2.0;  // departure to report, in 8-bit levels
  std::string scenario;          // stress case name, "" for the scene as given
  uint32_t ulps_threshold = 16;  // shadow mode: fp32-vs-fp64 departure that names a line first to depart
  bool measure_statements = false;  // shadow mode: each line's amplification and first departure
};

struct DynamicRunResult {
  std::vector<CheckFinding> findings;
  RenderResult render;
};

// Renders `scene` with `options` and a checker per mesh, stage and band,
// and gathers their findings (one list per Program, merged).
DynamicRunResult run_dynamic_checks(const Scene& scene, const Camera& camera, const std::vector<MeshPrograms>& programs,
                                    RenderOptions options, const DynamicRunOptions& run);

}  // namespace glint
