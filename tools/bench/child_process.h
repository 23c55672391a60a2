// Runs glint itself again as a child process: each reference driver is
// fixed per process (runtime/reference/reference_driver.h), so every driver
// is measured in a process of its own.
#pragma once

#include <string>
#include <vector>

namespace glint {

struct ChildOutcome {
  int exit_code = -1;   // -1 when it could not start or did not exit normally
  std::string output;   // what it printed on standard output
  double wall_ms = 0;   // from start to exit
};

// The running glint executable, for starting it again.
std::string own_executable_path();

// Runs `arguments` (arguments[0] is the program) with no shell in between.
// Standard output is collected unless `discard_output`; standard error is
// passed through when `show_errors`, else dropped.
ChildOutcome run_child(const std::vector<std::string>& arguments, bool discard_output, bool show_errors);

}  // namespace glint
