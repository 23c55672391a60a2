// glint diff --modes: the interpreter in each float model and each Mesa
// driver on one scene, their frame times and their errors against the fp64
// image and against llvmpipe, as a table, JSON or a PNG chart.
#pragma once

#include <string>

#include "tools/scene/scene_input.h"

namespace glint {

struct DiffModesOptions {
  bool enabled = false;      // --modes
  std::string plot;          // --plot OUT.png
  // Hidden: set in the child glint starts for the driver its own process
  // cannot load; the child draws only that driver and writes its frame and
  // times to this file.
  std::string driver_frame_file;
};


// Runs the comparison; `driver` is the one this process loads, the other
// runs in a child process. Returns the exit code (0, 1 on a shader or
// driver failure; bad usage throws UsageError).
int run_diff_modes(SceneOptions& scene, const std::string& driver, int frames, bool json,
                   const DiffModesOptions& options);

}  // namespace glint
