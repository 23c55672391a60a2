// Runs a shell command, as the CLI tests run the real glint binary, and
// collects what it printed on standard output and how it exited.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace glint::testing_support {

struct Outcome {
  int exit_code = -1;  // -1 when the command could not start or did not exit normally
  std::string output;
  std::string errors;  // filled only by callers that capture stderr apart
};

inline Outcome run_command(const std::string& command) {
  Outcome run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t count;
  while ((count = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), count);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

inline std::string glint_command(const std::string& arguments) {
  return std::string(GLINT_BINARY_DIR) + "/glint " + arguments;
}

}  // namespace glint::testing_support
