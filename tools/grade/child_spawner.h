// Grading children forked from a process that has glint, glslang and the
// assignment loaded already. An exec'd child spent a tenth of its time
// before its first check: loading fifteen libraries, glslang's built-in
// tables and the assignment. The spawner is exec'd once per batch with the
// children's environment and forks each child from that clean state, which
// holds no student's work; the child runs grade_in_child and exits.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <sys/types.h>

namespace glint::grade {

// One submission's child, as `glint grade --child-progress …` takes it.
struct ChildRequest {
  std::vector<std::string> paths;
  std::string progress_file, image_folder, cache_folder;
  size_t start_index = 0;
  uint64_t memory_bytes = 0, file_size_bytes = 0;  // its RLIMIT_AS and RLIMIT_FSIZE
};

// A child exec'd from here as `glint grade ASSIGNMENT SUBMISSION --child-progress …`
// with `environment`, for when there is no spawner; -1 when fork fails.
pid_t exec_child(const std::string& assignment_path, const ChildRequest& request,
                 const std::vector<std::string>& environment);

// A descriptor that polls readable once `pid` has exited (a pidfd); -1 where the kernel has none (before Linux 5.3).
int open_exit_descriptor(pid_t pid);

class ChildSpawner {
 public:
  // Starts the spawner: `program` (this glint) exec'd as `grade ASSIGNMENT --child-spawner FD`.
  ChildSpawner(const std::string& assignment_path, const std::vector<std::string>& environment,
               const std::string& program = "/proc/self/exe");
  // Closes the connection and stops the children still running, which no
  // one will read; the spawner then exits.
  ~ChildSpawner();
  ChildSpawner(const ChildSpawner&) = delete;
  ChildSpawner& operator=(const ChildSpawner&) = delete;

  // False once the spawner could not be started or has stopped answering;
  // the caller then execs its children itself.
  bool ok() const { return socket_ >= 0; }
  // The child's pid (its own process group), or -1 when the spawner failed.
  pid_t start(const ChildRequest& request);
  // Readable when the spawner has reported an exit.
  int descriptor() const { return socket_; }
  // Whether `pid` has exited, with its wait status, as waitpid(WNOHANG) says.
  bool exited(pid_t pid, int& status);
  // Whether `pid` was stopped because the spawner went away, not by its own doing.
  bool lost(pid_t pid) const { return lost_.count(pid) != 0; }
  // The spawner's own pid; -1 once it is gone.
  pid_t spawner_pid() const { return spawner_; }

 private:
  // Reads what the spawner has written, waiting at most `timeout_ms`; false when it is gone.
  bool read_reports(int timeout_ms);
  void fail();

  int socket_ = -1;
  pid_t spawner_ = -1;
  std::string pending_;
  std::optional<pid_t> answer_;  // the pid the spawner gave for the last request
  std::set<pid_t> live_;  // started, and no exit reported yet
  std::set<pid_t> lost_;  // stopped here when the spawner went away
  std::map<pid_t, int> exits_;
};

// The spawner's side: forks a child per request read from `socket` until
// the parent closes it, and reports each child's start and exit. Returns
// its exit code.
int serve_children(const std::string& assignment_path, int socket);

}  // namespace glint::grade
