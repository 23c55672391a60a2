// fork/exec with a pipe for standard output.
#include "tools/bench/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <stdexcept>

extern char** environ;

namespace glint {

std::string own_executable_path() {
  char path[PATH_MAX];
  const ssize_t length = readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) throw std::runtime_error("cannot find the glint executable to run the drivers in");
  return std::string(path, static_cast<size_t>(length));
}

ChildOutcome run_child(const std::vector<std::string>& arguments, bool discard_output, bool show_errors) {
  ChildOutcome outcome;
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);

  int pipe_ends[2] = {-1, -1};
  if (!discard_output && pipe(pipe_ends) != 0) return outcome;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (discard_output) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_adddup2(&actions, pipe_ends[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipe_ends[0]);
    posix_spawn_file_actions_addclose(&actions, pipe_ends[1]);
  }
  if (!show_errors) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);

  const auto started = std::chrono::steady_clock::now();
  pid_t child = -1;
  const int spawned = posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (!discard_output) close(pipe_ends[1]);
  if (spawned != 0) {
    if (!discard_output) close(pipe_ends[0]);
    return outcome;
  }
  if (!discard_output) {
    char buffer[4096];
    for (;;) {
      const ssize_t count = read(pipe_ends[0], buffer, sizeof buffer);
      if (count > 0) {
        outcome.output.append(buffer, static_cast<size_t>(count));
      } else if (count == 0 || errno != EINTR) {
        break;
      }
    }
    close(pipe_ends[0]);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  outcome.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

}  // namespace glint
