#include "tools/grade/child_spawner.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tools/grade/accepted_set.h"
#include "tools/grade/assignment.h"
#include "tools/grade/batch.h"
#include "tools/grade/frames.h"

namespace glint::grade {

namespace {

// Long enough for a spawner on a loaded machine to load and answer; a
// spawner that does not is given up for exec'd children.
constexpr int kAnswerMilliseconds = 30000;

bool write_all(int descriptor, const std::string& text) {
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t count = ::send(descriptor, text.data() + written, text.size() - written, MSG_NOSIGNAL);
    if (count < 0 && errno == EINTR) continue;
    if (count <= 0) return false;
    written += static_cast<size_t>(count);
  }
  return true;
}

// The lines complete in `pending`, which keeps the unfinished rest.
std::vector<std::string> whole_lines(std::string& pending) {
  std::vector<std::string> lines;
  size_t start = 0, end;
  while ((end = pending.find('\n', start)) != std::string::npos) {
    lines.push_back(pending.substr(start, end - start));
    start = end + 1;
  }
  pending.erase(0, start);
  return lines;
}

// Appends what `descriptor` has to `pending`; false at its end or on an error.
bool read_available(int descriptor, std::string& pending) {
  char buffer[4096];
  const ssize_t count = ::recv(descriptor, buffer, sizeof buffer, MSG_DONTWAIT);
  if (count > 0) {
    pending.append(buffer, static_cast<size_t>(count));
    return true;
  }
  return count < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR);
}

nlohmann::json request_to_json(const ChildRequest& request) {
  return {{"paths", request.paths},         {"progress", request.progress_file}, {"images", request.image_folder},
          {"cache", request.cache_folder},  {"start", request.start_index},      {"memory", request.memory_bytes},
          {"file_size", request.file_size_bytes}};
}

ChildRequest request_from_json(const nlohmann::json& json) {
  ChildRequest request;
  request.paths = json.at("paths").get<std::vector<std::string>>();
  request.progress_file = json.at("progress").get<std::string>();
  request.image_folder = json.at("images").get<std::string>();
  request.cache_folder = json.at("cache").get<std::string>();
  request.start_index = json.at("start").get<size_t>();
  request.memory_bytes = json.at("memory").get<uint64_t>();
  request.file_size_bytes = json.at("file_size").get<uint64_t>();
  return request;
}

// A command line and environment made ready before a fork: the forked
// child of a parent with threads may only make system calls.
class ExecLine {
 public:
  ExecLine(std::vector<std::string> arguments, std::vector<std::string> environment)
      : arguments_(std::move(arguments)), environment_(std::move(environment)) {
    for (std::string& argument : arguments_) argv_.push_back(argument.data());
    argv_.push_back(nullptr);
    for (std::string& variable : environment_) envp_.push_back(variable.data());
    envp_.push_back(nullptr);
  }

  [[noreturn]] void exec(const std::string& program) const {
    ::execve(program.c_str(), argv_.data(), envp_.data());
    ::_exit(127);
  }

 private:
  std::vector<std::string> arguments_, environment_;
  std::vector<char*> argv_, envp_;
};

// A grading child's own process group (so a stop reaches anything it
// started), its limits, and stdin and stdout on /dev/null. It also goes
// with `parent` (the batch, or the spawner that forked it) if that dies:
// no one else would stop it, and a student's endless loop would run on,
// unwatched, to its step budget. The signal comes when the forking thread
// ends; the spawner has one thread, and the batch's loop waits for every
// child it starts, so neither ends before its child. A parent that died
// before the child asked is seen at once.
void enter_child_limits(const ChildRequest& request, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(2);
  ::setpgid(0, 0);
  rlimit limit{request.memory_bytes, request.memory_bytes};
  ::setrlimit(RLIMIT_AS, &limit);
  rlimit file_limit{request.file_size_bytes, request.file_size_bytes};
  ::setrlimit(RLIMIT_FSIZE, &file_limit);
  rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  const int null = ::open("/dev/null", O_RDWR);
  if (null >= 0) {
    ::dup2(null, 0);
    ::dup2(null, 1);
  }
}

}  // namespace

int open_exit_descriptor(pid_t pid) { return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)); }

pid_t exec_child(const std::string& assignment_path, const ChildRequest& request,
                 const std::vector<std::string>& environment) {
  std::vector<std::string> arguments = {"glint", "grade", assignment_path};
  arguments.insert(arguments.end(), request.paths.begin(), request.paths.end());
  arguments.insert(arguments.end(), {"--child-progress", request.progress_file, "--child-start",
                                     std::to_string(request.start_index), "--child-images", request.image_folder,
                                     "--child-cache", request.cache_folder});
  const ExecLine line(std::move(arguments), environment);
  const pid_t batch = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    enter_child_limits(request, batch);
    line.exec("/proc/self/exe");
  }
  // Set on both sides, so the group exists before a limit may stop it.
  if (pid > 0) ::setpgid(pid, pid);
  return pid;
}

ChildSpawner::ChildSpawner(const std::string& assignment_path, const std::vector<std::string>& environment,
                           const std::string& program) {
  int ends[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) return;
  const ExecLine line({"glint", "grade", assignment_path, "--child-spawner", std::to_string(ends[1])}, environment);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The spawner keeps its end across the exec, and nothing of the parent's.
    ::fcntl(ends[1], F_SETFD, 0);
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, 0);
      ::dup2(null, 1);
    }
    line.exec(program);
  }
  ::close(ends[1]);
  if (pid < 0) {
    ::close(ends[0]);
    return;
  }
  socket_ = ends[0];
  spawner_ = pid;
}

namespace {

void stop_group(pid_t pid) {
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
}

}  // namespace

ChildSpawner::~ChildSpawner() {
  for (pid_t pid : live_) stop_group(pid);
  if (socket_ >= 0) ::close(socket_);
  // The spawner exits once its last child has; it is this process's child, so it is waited for here.
  if (spawner_ > 0) ::waitpid(spawner_, nullptr, 0);
}

void ChildSpawner::fail() {
  if (socket_ >= 0) ::close(socket_);
  socket_ = -1;
  if (spawner_ > 0) {
    ::kill(spawner_, SIGKILL);
    ::waitpid(spawner_, nullptr, 0);
  }
  spawner_ = -1;
  // No one can tell how its running children end now, so they are stopped and count as killed.
  for (pid_t pid : live_) {
    stop_group(pid);
    exits_[pid] = W_EXITCODE(0, SIGKILL);
    lost_.insert(pid);
  }
  live_.clear();
}

bool ChildSpawner::read_reports(int timeout_ms) {
  pollfd readable{socket_, POLLIN, 0};
  if (::poll(&readable, 1, timeout_ms) <= 0) return true;
  if (!read_available(socket_, pending_)) return false;
  for (const std::string& line : whole_lines(pending_)) {
    try {
      const nlohmann::json report = nlohmann::json::parse(line);
      if (report.contains("exited")) {
        const pid_t pid = report["exited"].get<pid_t>();
        exits_[pid] = report.at("status").get<int>();
        live_.erase(pid);
      } else if (report.contains("started")) {
        answer_ = report["started"].get<pid_t>();
        if (*answer_ > 0) live_.insert(*answer_);
      }
    } catch (const std::exception&) {
      return false;
    }
  }
  return true;
}

pid_t ChildSpawner::start(const ChildRequest& request) {
  if (socket_ < 0) return -1;
  const std::string message = request_to_json(request).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (!write_all(socket_, message + "\n")) {
    fail();
    return -1;
  }
  answer_.reset();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kAnswerMilliseconds);
  while (!answer_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !read_reports(static_cast<int>(left.count()))) {
      fail();
      return -1;
    }
  }
  return *answer_;
}

bool ChildSpawner::exited(pid_t pid, int& status) {
  if (socket_ >= 0 && !read_reports(0)) fail();
  auto found = exits_.find(pid);
  if (found == exits_.end()) return false;
  status = found->second;
  exits_.erase(found);
  return true;
}

namespace {

struct LiveChild {
  pid_t pid;
  int exit_descriptor;
};

// The forked child: limits and descriptors as an exec'd child has them, then the grading.
[[noreturn]] void run_child(const Assignment& assignment, const ChildRequest& request, int socket,
                            const std::vector<LiveChild>& others, pid_t spawner) {
  ::close(socket);
  for (const LiveChild& other : others) ::close(other.exit_descriptor);
  enter_child_limits(request, spawner);
  int code = 2;
  try {
    code = grade_in_child(assignment, request.paths, request.progress_file, request.start_index, request.image_folder,
                          request.cache_folder);
  } catch (const std::exception& error) {
    std::cerr << "glint grade: " << error.what() << "\n";
  }
  std::cout.flush();
  std::cerr.flush();
  // No destructors: they would free what the spawner made, which the exit frees anyway.
  ::_exit(code);
}

// What every child would otherwise make for itself, made here once: glslang's
// built-in tables (at the first parse), the assignment's scenes and its
// accepted pair. None of it depends on a submission.
void warm_up(const Assignment& assignment) {
  ShaderPair pair;
  pair.vertex.text = "void main() { gl_Position = vec4(position, 1.0); }\n";
  pair.fragment.text = "precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); }\n";
  compile_pair(pair, grading_material());
  // A scene or an accepted pair that fails is each child's to report, in the check that needs it.
  try {
    build_scenes(assignment);
    if (!assignment.accepted.page.empty() || !assignment.accepted.vertex_file.empty()) compile_accepted(assignment);
  } catch (const std::exception&) {
  }
}

}  // namespace

int serve_children(const std::string& assignment_path, int socket) {
  Assignment assignment;
  try {
    assignment = load_assignment(assignment_path);
    warm_up(assignment);
  } catch (const std::exception& error) {
    std::cerr << "glint grade: " << error.what() << "\n";
    return 2;
  }
  std::vector<LiveChild> children;
  std::string pending;
  bool open = true;
  while (open || !children.empty()) {
    std::vector<pollfd> descriptors;
    if (open) descriptors.push_back({socket, POLLIN, 0});
    for (const LiveChild& child : children) descriptors.push_back({child.exit_descriptor, POLLIN, 0});
    // Without pidfds (before Linux 5.3) exits are looked for every 20 ms.
    bool all_watched = true;
    for (const LiveChild& child : children) all_watched = all_watched && child.exit_descriptor >= 0;
    const int timeout = children.empty() ? -1 : all_watched ? 1000 : 20;
    if (::poll(descriptors.data(), descriptors.size(), timeout) < 0 && errno != EINTR) break;
    std::vector<std::string> reports;
    if (open && (descriptors[0].revents & (POLLIN | POLLHUP | POLLERR))) {
      open = read_available(socket, pending);
      // The batch is gone (it closed the connection, or died): no one will
      // read the children's results, so they are stopped, and reaped below.
      if (!open) {
        for (const LiveChild& child : children) stop_group(child.pid);
      }
      for (const std::string& line : whole_lines(pending)) {
        ChildRequest request;
        try {
          request = request_from_json(nlohmann::json::parse(line));
        } catch (const std::exception&) {
          open = false;
          break;
        }
        const pid_t spawner = ::getpid();
        const pid_t pid = ::fork();
        if (pid == 0) run_child(assignment, request, socket, children, spawner);
        if (pid < 0) {
          reports.push_back(nlohmann::json{{"started", -1}}.dump());
          continue;
        }
        // Set on both sides, so the group exists before the batch may stop it.
        ::setpgid(pid, pid);
        const int exit_descriptor = open_exit_descriptor(pid);
        children.push_back({pid, exit_descriptor});
        reports.push_back(nlohmann::json{{"started", pid}}.dump());
      }
    }
    for (size_t c = 0; c < children.size();) {
      int status = 0;
      const pid_t reaped = ::waitpid(children[c].pid, &status, WNOHANG);
      if (reaped != children[c].pid) {
        ++c;
        continue;
      }
      reports.push_back(nlohmann::json{{"exited", reaped}, {"status", status}}.dump());
      if (children[c].exit_descriptor >= 0) ::close(children[c].exit_descriptor);
      children.erase(children.begin() + static_cast<long>(c));
    }
    for (const std::string& report : reports)
      if (open && !write_all(socket, report + "\n")) open = false;
  }
  return 0;
}

}  // namespace glint::grade
