#include "tools/grade/batch.h"

#include <chrono>
#include <ctime>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tools/grade/child_spawner.h"
#include "tools/grade/discovery.h"
#include "tools/grade/fingerprint.h"
#include "tools/grade/grader.h"

namespace glint::grade {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The exit code a child gives when memory runs out outside any one check.
constexpr int kOutOfMemoryExit = 3;

// What every result of this run is made from besides the submission: the
// assignment with its reference pages, and this very glint.
std::string grader_fingerprint(const Assignment& assignment) {
  uint64_t hash = kHashSeed;
  for (const auto& [file, file_hash] : assignment_fingerprints(assignment)) hash = hash_bytes(hash, file + '\0' + file_hash);
  return hex_hash(hash_bytes(hash, program_fingerprint()));
}

std::string now_utc() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

std::string safe_component(const std::string& name) {
  std::string safe;
  for (char c : name) safe += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  if (safe.empty() || safe[0] == '.') safe = "submission" + safe;
  // The batch's own files keep their names.
  if (safe == "index.html" || safe == "summary.csv" || safe == "images") safe += "_";
  return safe;
}

// The owner of the repository a submission folder was cloned from, from
// its .git/config ("github.com/alice/w06" or "git@github.com:alice/w06.git" give "alice").
std::string repository_owner(const std::string& folder) {
  const std::string config = read_file_bytes((fs::path(folder) / ".git" / "config").string());
  const size_t url = config.find("url = ");
  if (url == std::string::npos) return "";
  std::string address = config.substr(url + 6, config.find('\n', url) - url - 6);
  while (!address.empty() && (address.back() == '/' || std::isspace(static_cast<unsigned char>(address.back())))) address.pop_back();
  const size_t repository = address.find_last_of("/:");
  if (repository == std::string::npos || repository == 0) return "";
  const size_t owner = address.find_last_of("/:", repository - 1);
  return address.substr(owner == std::string::npos ? 0 : owner + 1, repository - (owner == std::string::npos ? 0 : owner + 1));
}

void append_line(int descriptor, const nlohmann::json& record) {
  // Student text may not be UTF-8 (Shift-JIS comments); such bytes are replaced, never thrown on.
  const std::string line = record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  size_t written = 0;
  while (written < line.size()) {
    const ssize_t count = ::write(descriptor, line.data() + written, line.size() - written);
    if (count <= 0) return;
    written += static_cast<size_t>(count);
  }
}

struct Progress {
  std::map<size_t, CheckOutcome> outcomes;
  std::vector<std::string> notes;
  long last_begin = -1;
  uint64_t bytes_read = 0;  // through the end of the last whole line read
};

// Reads the records a child appended since the last reading, which the
// parent does every 20 ms; a half-written last line is left for later.
void read_progress(const std::string& path, Progress& progress) {
  const std::string text = read_file_bytes(path, progress.bytes_read);
  const size_t whole = text.rfind('\n');
  if (whole == std::string::npos) return;
  progress.bytes_read += whole + 1;
  std::istringstream lines(text.substr(0, whole + 1));
  std::string line;
  while (std::getline(lines, line)) {
    try {
      nlohmann::json record = nlohmann::json::parse(line);
      if (record.contains("begin")) progress.last_begin = record["begin"].get<long>();
      else if (record.contains("note")) progress.notes.push_back(record["note"].get<std::string>());
      else progress.outcomes[record.at("index").get<size_t>()] = outcome_from_json(record);
    } catch (const std::exception&) {
      // A corrupt record counts as no record: the check is run again or marked.
    }
  }
}

struct Running {
  size_t job = 0;
  pid_t pid = -1;
  // Forked by the spawner, which reports its exit; else exec'd from here.
  bool spawned = false;
  // An exec'd child's open_exit_descriptor.
  int exit_descriptor = -1;
  size_t start_index = 0;
  Clock::time_point submission_started;
  Clock::time_point check_started;
  long watched_begin = -2;
  // Which wall-clock limit stopped it, if one did.
  enum class Stop { None, Check, Submission } stopped = Stop::None;
  Progress progress;
  std::string progress_file;
};

// The most bytes one file of a child may reach: twice its output budget, so
// the budget the child keeps acts first and this only stops a runaway.
uint64_t file_size_cap(const Limits& limits) { return 2 * limits.output_kilobytes * 1024 + 64 * 1024; }

// Waits until one of `running` exits or `timeout` passes, whichever is
// first: a child's end starts the next one at once, not at the next poll.
void wait_for_an_exit(const std::vector<Running>& running, const ChildSpawner* spawner,
                      std::chrono::milliseconds timeout) {
  const bool spawning = spawner != nullptr && spawner->ok();
  std::vector<pollfd> descriptors;
  bool all_watched = true;
  for (const Running& run : running) {
    if (run.exit_descriptor >= 0) descriptors.push_back({run.exit_descriptor, POLLIN, 0});
    all_watched = all_watched && (run.exit_descriptor >= 0 || (run.spawned && spawning));
  }
  if (spawning) descriptors.push_back({spawner->descriptor(), POLLIN, 0});
  if (!all_watched || descriptors.empty()) {
    std::this_thread::sleep_for(timeout);
    return;
  }
  ::poll(descriptors.data(), descriptors.size(), static_cast<int>(timeout.count()));
}

void close_exit_descriptor(Running& run) {
  if (run.exit_descriptor >= 0) ::close(run.exit_descriptor);
  run.exit_descriptor = -1;
}

}  // namespace

std::vector<std::string> child_environment(const char* const* parent) {
  // Huge pages, and a heap that is neither given back nor bypassed for
  // frames (mmap'd chunks would be zeroed afresh, 2 MiB at a time, each draw).
  constexpr const char* kHugePages =
      "glibc.malloc.hugetlb=1:glibc.malloc.trim_threshold=1073741824:glibc.malloc.mmap_threshold=33554432";
  std::vector<std::string> environment;
  bool tuned = false;
  for (const char* const* variable = parent; *variable != nullptr; ++variable) {
    std::string entry = *variable;
    if (entry.rfind("GLIBC_TUNABLES=", 0) == 0) {
      // The user's own tunables stay, and win where they name the same one.
      entry = std::string("GLIBC_TUNABLES=") + kHugePages + ":" + entry.substr(15);
      tuned = true;
    }
    environment.push_back(std::move(entry));
  }
  if (!tuned) environment.push_back(std::string("GLIBC_TUNABLES=") + kHugePages);
  return environment;
}

namespace {

ChildRequest child_request(const Assignment& assignment, const SubmissionJob& job, size_t start_index,
                           const std::string& progress_file, const std::string& cache_folder) {
  ChildRequest request;
  request.paths = job.paths;
  request.progress_file = progress_file;
  request.image_folder = (fs::path(job.folder) / "images").string();
  request.cache_folder = cache_folder;
  request.start_index = start_index;
  request.memory_bytes = assignment.limits.memory_megabytes * 1024ull * 1024ull;
  request.file_size_bytes = file_size_cap(assignment.limits);
  return request;
}

struct StopReason {
  std::string status, text;
};

StopReason stop_reason(int status, Running::Stop stopped, const Limits& limits) {
  char text[240];
  if (stopped == Running::Stop::Check) {
    std::snprintf(text, sizeof text,
                  "stopped after %.0f s: a check may take at most %.0f s (limits.check_seconds; an endless loop, or far "
                  "too much work)",
                  limits.check_seconds, limits.check_seconds);
    return {"timed out", text};
  }
  if (stopped == Running::Stop::Submission) {
    std::snprintf(text, sizeof text,
                  "not graded: the submission's checks took more than %.0f s in all (limits.submission_seconds)",
                  limits.submission_seconds);
    return {"timed out", text};
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ) {
    std::snprintf(text, sizeof text,
                  "stopped: its results grew past %llu KiB in one file (limits.output_kb is %llu KiB)",
                  static_cast<unsigned long long>(file_size_cap(limits) / 1024),
                  static_cast<unsigned long long>(limits.output_kilobytes));
    return {"output limit", text};
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemoryExit) {
    std::snprintf(text, sizeof text, "the grader ran out of memory: it may use at most %llu MiB (limits.memory_mb)",
                  static_cast<unsigned long long>(limits.memory_megabytes));
    return {"out of memory", text};
  }
  if (WIFSIGNALED(status)) {
    std::snprintf(text, sizeof text,
                  "the grader crashed on this submission (signal %d: %s); it may use at most %llu MiB (limits.memory_mb)",
                  WTERMSIG(status), strsignal(WTERMSIG(status)),
                  static_cast<unsigned long long>(limits.memory_megabytes));
    return {"crashed", text};
  }
  std::snprintf(text, sizeof text, "the grader stopped on this submission (exit code %d)",
                WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  return {"crashed", text};
}

void write_outputs(const Assignment& assignment, const SubmissionJob& job, const SubmissionResult& result,
                   const std::string& key) {
  write_text_file((fs::path(job.folder) / "results.json").string(), results_json(assignment, result).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  write_text_file((fs::path(job.folder) / "report.html").string(), report_html(assignment, result));
  nlohmann::json state = {{"key", key},           {"identity", job.identity}, {"name", result.name},
                          {"graded_at", result.graded_at}, {"notes", result.notes},
                          {"outcomes", nlohmann::json::array()}};
  for (const CheckOutcome& outcome : result.outcomes) state["outcomes"].push_back(outcome_to_json(outcome));
  // Written last: its presence says the submission is finished.
  write_text_file((fs::path(job.folder) / ".grade_state.json").string(), state.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

// The result in the job's folder, when it is this submission's (the same
// student's files, unchanged) graded by this assignment and this glint.
bool load_finished(const SubmissionJob& job, const std::string& key, SubmissionResult& result) {
  SubmissionResult loaded;
  std::string loaded_key, identity;
  if (!read_finished(job.folder, loaded, loaded_key, identity) || loaded_key != key || identity != job.identity)
    return false;
  loaded.name = job.name;
  loaded.reused = true;
  result = std::move(loaded);
  return true;
}

void draw_progress(size_t done, size_t total, size_t running) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::cerr << "\rgrading [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/"
            << total << " done, " << running << " running " << std::flush;
}

// The class's identity: every student's name in the order given.
std::string class_hash(const std::vector<SubmissionJob>& jobs) {
  uint64_t hash = kHashSeed;
  for (const SubmissionJob& job : jobs) hash = hash_bytes(hash, job.name + '\n');
  return hex_hash(hash);
}

}  // namespace

std::vector<SubmissionJob> plan_jobs(const std::vector<std::vector<std::string>>& submissions, const std::string& out) {
  std::vector<SubmissionJob> jobs;
  std::vector<fs::path> roots;
  for (const std::vector<std::string>& paths : submissions) {
    SubmissionJob job;
    job.index = jobs.size();
    job.paths = paths;
    for (const std::string& path : paths) {
      std::error_code error;
      fs::path absolute = fs::weakly_canonical(fs::absolute(path), error);
      job.identity += (job.identity.empty() ? "" : "\n") + (error ? fs::absolute(path).lexically_normal() : absolute).string();
    }
    roots.push_back(fs::path(job.identity.substr(0, job.identity.find('\n'))));
    jobs.push_back(job);
  }
  // The folder all submissions are in: a student is their path below it.
  fs::path common = roots.empty() ? fs::path() : roots.front().parent_path();
  for (const fs::path& root : roots) {
    while (!common.empty() && std::mismatch(common.begin(), common.end(), root.begin(), root.end()).first != common.end())
      common = common.parent_path();
  }
  std::map<std::string, int> owners;
  std::vector<std::string> owner_of(jobs.size());
  for (size_t j = 0; j < jobs.size(); ++j) {
    owner_of[j] = repository_owner(roots[j].string());
    if (!owner_of[j].empty()) ++owners[owner_of[j]];
  }
  std::set<std::string> folders;
  for (size_t j = 0; j < jobs.size(); ++j) {
    SubmissionJob& job = jobs[j];
    const std::string relative = roots[j].lexically_relative(common).string();
    job.name = !owner_of[j].empty() && owners[owner_of[j]] == 1 ? owner_of[j] : relative.empty() ? roots[j].filename().string() : relative;
    fs::path folder;
    for (const fs::path& part : fs::path(job.name)) folder /= safe_component(part.string());
    // Two names that differ only in characters a folder cannot hold keep apart by their name's hash,
    // which every machine computes alike; the same submission given twice, by its place.
    if (!folders.insert(folder.string()).second) {
      folder += "_" + hex_hash(hash_bytes(kHashSeed, job.name)).substr(0, 8);
      if (!folders.insert(folder.string()).second) folder += "_" + std::to_string(j + 1);
    }
    folders.insert(folder.string());
    job.relative_folder = submissions.size() == 1 ? "" : folder.string();
    job.folder = submissions.size() == 1 ? out : (fs::path(out) / folder).string();
  }
  return jobs;
}

const std::vector<std::string>& submission_output_entries() {
  static const std::vector<std::string> entries = {"results.json", "report.html", "images", ".grade_state.json"};
  return entries;
}

bool read_finished(const std::string& folder, SubmissionResult& result, std::string& key, std::string& identity) {
  const std::string path = (fs::path(folder) / ".grade_state.json").string();
  std::error_code error;
  if (!fs::exists(path, error)) return false;
  try {
    nlohmann::json state = nlohmann::json::parse(read_file_bytes(path));
    SubmissionResult loaded;
    key = state.at("key").get<std::string>();
    identity = state.at("identity").get<std::string>();
    loaded.name = state.at("name").get<std::string>();
    loaded.notes = state.at("notes").get<std::vector<std::string>>();
    loaded.graded_at = state.at("graded_at").get<std::string>();
    for (const nlohmann::json& record : state.at("outcomes")) loaded.outcomes.push_back(outcome_from_json(record));
    result = std::move(loaded);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void write_class_files(const Assignment& assignment, const std::string& out,
                       const std::vector<SubmissionResult>& results, const RunRecord& record) {
  write_text_file((fs::path(out) / "summary.csv").string(), summary_csv(assignment, results));
  write_text_file((fs::path(out) / "index.html").string(), class_index_html(assignment, results));
  write_run_record(out, record);
}

std::vector<SubmissionResult> grade_jobs(const Assignment& assignment, const std::vector<SubmissionJob>& all_jobs,
                                         const BatchOptions& options) {
  std::vector<SubmissionJob> jobs;
  for (const SubmissionJob& job : all_jobs)
    if (shard_holds(options.shard, job.name)) jobs.push_back(job);
  const std::string grader = grader_fingerprint(assignment);
  const size_t total_checks = assignment.check_count();
  const std::string cache_folder = (fs::path(options.out) / ".reference_frames").string();
  fs::create_directories(cache_folder);
  // Started first, so that it loads while the references are drawn.
  // GLINT_GRADE_CHILDREN=exec execs every child, as where no spawner starts.
  std::optional<ChildSpawner> spawner;
  const char* children_mode = std::getenv("GLINT_GRADE_CHILDREN");
  const bool exec_only = children_mode != nullptr && std::string(children_mode) == "exec";
  if (!jobs.empty() && !exec_only) spawner.emplace(assignment.path, child_environment(environ));
  if (!jobs.empty()) {
    // References are drawn once here, so every child only reads them.
    ReferenceFrames references(assignment, cache_folder, false);
    references.prepare_all();
  }

  std::vector<SubmissionResult> results(jobs.size());
  std::vector<std::string> keys(jobs.size());
  std::vector<size_t> waiting;
  size_t done = 0;
  for (size_t j = 0; j < jobs.size(); ++j) {
    keys[j] = grader + "-" + submission_fingerprint(jobs[j].paths);
    const bool reused = !options.force && load_finished(jobs[j], keys[j], results[j]);
    results[j].folder = jobs[j].relative_folder;
    if (reused) {
      ++done;
      continue;
    }
    waiting.push_back(j);
  }
  std::vector<Running> running;
  size_t next = 0;
  const auto check_limit = std::chrono::duration<double>(assignment.limits.check_seconds);
  const auto submission_limit = std::chrono::duration<double>(assignment.limits.submission_seconds);
  auto launch = [&](Running& run) {
    close_exit_descriptor(run);
    const ChildRequest request = child_request(assignment, jobs[run.job], run.start_index, run.progress_file, cache_folder);
    run.pid = spawner && spawner->ok() ? spawner->start(request) : -1;
    run.spawned = run.pid > 0;
    if (!run.spawned) {
      run.pid = exec_child(assignment.path, request, child_environment(environ));
      if (run.pid > 0) run.exit_descriptor = open_exit_descriptor(run.pid);
    }
    run.check_started = Clock::now();
    run.watched_begin = -2;
  };
  // A finished submission's files are written after the next child starts, so no core waits for them.
  std::vector<size_t> finished;
  auto write_finished = [&] {
    for (size_t job : finished) write_outputs(assignment, jobs[job], results[job], keys[job]);
    finished.clear();
  };
  while (next < waiting.size() || !running.empty()) {
    while (next < waiting.size() && running.size() < static_cast<size_t>(std::max(options.jobs, 1))) {
      Running run;
      run.job = waiting[next++];
      fs::create_directories(jobs[run.job].folder);
      run.progress_file = (fs::path(jobs[run.job].folder) / ".progress.jsonl").string();
      std::error_code ignored;
      fs::remove(run.progress_file, ignored);
      fs::remove_all(fs::path(jobs[run.job].folder) / "images", ignored);
      run.submission_started = Clock::now();
      launch(run);
      running.push_back(std::move(run));
    }
    write_finished();
    if (options.progress) draw_progress(done, jobs.size(), running.size());
    wait_for_an_exit(running, spawner ? &*spawner : nullptr, std::chrono::milliseconds(20));
    for (size_t r = 0; r < running.size();) {
      Running& run = running[r];
      read_progress(run.progress_file, run.progress);
      if (run.progress.last_begin != run.watched_begin) {
        run.watched_begin = run.progress.last_begin;
        run.check_started = Clock::now();
      }
      if (run.stopped == Running::Stop::None) {
        const Clock::time_point now = Clock::now();
        if (now - run.submission_started > submission_limit) run.stopped = Running::Stop::Submission;
        else if (now - run.check_started > check_limit) run.stopped = Running::Stop::Check;
        if (run.stopped != Running::Stop::None) {
          ::kill(-run.pid, SIGKILL);
          ::kill(run.pid, SIGKILL);
        }
      }
      int status = 0;
      const bool ended = run.spawned ? spawner->exited(run.pid, status) : ::waitpid(run.pid, &status, WNOHANG) == run.pid;
      if (!ended) {
        ++r;
        continue;
      }
      read_progress(run.progress_file, run.progress);
      // The first check without an outcome is the one it stopped in.
      size_t missing = run.start_index;
      while (missing < total_checks && run.progress.outcomes.count(missing)) ++missing;
      if (missing < total_checks && run.spawned && run.stopped == Running::Stop::None && spawner->lost(run.pid)) {
        // The spawner went away, not the submission: the check it was in runs again, in an exec'd child.
        run.start_index = missing;
        launch(run);
        ++r;
        continue;
      }
      if (missing < total_checks) {
        const bool clean_exit = WIFEXITED(status) && WEXITSTATUS(status) == 0 && run.stopped == Running::Stop::None;
        const StopReason reason = clean_exit ? StopReason{"crashed", "the grader ended before this check"}
                                             : stop_reason(status, run.stopped, assignment.limits);
        CheckOutcome& stopped = run.progress.outcomes[missing] = unrun_outcome(assignment, missing, reason.status, reason.text);
        stopped.usage.seconds = std::chrono::duration<double>(Clock::now() - run.check_started).count();
        if (run.stopped == Running::Stop::Submission) {
          // No time is left for the checks after it either.
          for (size_t index = missing + 1; index < total_checks; ++index)
            if (!run.progress.outcomes.count(index))
              run.progress.outcomes[index] = unrun_outcome(assignment, index, reason.status, reason.text);
        } else if (missing + 1 < total_checks) {
          run.stopped = Running::Stop::None;
          run.start_index = missing + 1;
          launch(run);
          ++r;
          continue;
        }
      }
      SubmissionResult& result = results[run.job];
      result.name = jobs[run.job].name;
      result.notes = run.progress.notes;
      result.graded_at = now_utc();
      for (size_t index = 0; index < total_checks; ++index)
        result.outcomes.push_back(run.progress.outcomes.count(index)
                                      ? run.progress.outcomes[index]
                                      : unrun_outcome(assignment, index, "crashed", "this check never ran"));
      finished.push_back(run.job);
      std::error_code ignored;
      fs::remove(run.progress_file, ignored);
      ++done;
      close_exit_descriptor(run);
      running.erase(running.begin() + static_cast<long>(r));
    }
  }
  write_finished();
  if (options.progress) {
    draw_progress(done, jobs.size(), 0);
    std::cerr << "\n";
  }
  RunRecord record = record_of_assignment(assignment);
  record.shard = options.shard;
  record.class_size = all_jobs.size();
  record.class_hash = class_hash(all_jobs);
  for (size_t j = 0; j < jobs.size(); ++j)
    record.graded.push_back({jobs[j].index, jobs[j].name, jobs[j].relative_folder, results[j].reused});
  write_class_files(assignment, options.out, results, record);
  return results;
}

namespace {

// The child's peak address space, which RLIMIT_AS caps, in MiB; -1 when /proc cannot tell.
double peak_address_space_megabytes() {
  std::istringstream status(read_file_bytes("/proc/self/status"));
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmPeak:", 0) == 0) return std::atof(line.c_str() + 7) / 1024.0;
  return -1;
}

uint64_t size_of(const fs::path& path) {
  std::error_code error;
  if (fs::is_regular_file(path, error)) return fs::file_size(path, error);
  uint64_t total = 0;
  if (fs::is_directory(path, error))
    for (fs::recursive_directory_iterator it(path, error), end; !error && it != end; it.increment(error))
      if (it->is_regular_file(error)) total += it->file_size(error);
  return total;
}

// The bytes a submission's results may still take (limits.output_kb): what
// the records and images written so far, by this child or one before it, left.
class OutputBudget {
 public:
  OutputBudget(const Limits& limits, const std::string& progress_file, const std::string& image_folder)
      : limit_(limits.output_kilobytes * 1024), limit_kilobytes_(limits.output_kilobytes), image_folder_(image_folder) {
    used_ = size_of(progress_file) + size_of(image_folder);
  }

  // Notes go in while they fit in half the budget, so the checks keep room for theirs.
  bool take_note(const std::string& note) {
    if (used_ + note.size() > limit_ / 2) return false;
    used_ += note.size() + 12;
    return true;
  }

  // Keeps the outcome within what is left: its images go first, then the end of its feedback.
  void fit(CheckOutcome& outcome) {
    const fs::path folder = fs::path(image_folder_).parent_path();
    uint64_t images = 0;
    for (const CheckImage& image : outcome.images) images += size_of(folder / image.path);
    const std::string limit = "a submission's results may hold at most " + std::to_string(limit_kilobytes_) +
                              " KiB (limits.output_kb)";
    uint64_t record = outcome_to_json(outcome).dump().size() + 160;
    if (used_ + record + images > limit_ && !outcome.images.empty()) {
      std::error_code ignored;
      for (const CheckImage& image : outcome.images) fs::remove(folder / image.path, ignored);
      outcome.images.clear();
      images = 0;
      outcome.output += "\n[pictures left out: " + limit + "]";
      outcome.usage.output_cut = true;
      record = outcome_to_json(outcome).dump().size() + 160;
    }
    const std::string note = "\n[feedback cut: " + limit + "]";
    if (used_ + record > limit_) {
      const uint64_t room = limit_ > used_ + 400 + note.size() ? limit_ - used_ - 400 - note.size() : 0;
      outcome.output = outcome.output.substr(0, std::min<uint64_t>(room, outcome.output.size())) + note;
      outcome.pixels.clear();
      outcome.usage.output_cut = true;
    }
    const uint64_t taken = outcome_to_json(outcome).dump().size() + images;
    used_ += taken;
    outcome.usage.output_kilobytes = double(taken) / 1024.0;
  }

 private:
  uint64_t limit_, limit_kilobytes_;
  std::string image_folder_;
  uint64_t used_ = 0;
};

}  // namespace

int grade_in_child(const std::string& assignment_path, const std::vector<std::string>& paths,
                   const std::string& progress_file, size_t first_index, const std::string& image_folder,
                   const std::string& cache_folder) {
  Assignment assignment;
  try {
    assignment = load_assignment(assignment_path);
  } catch (const std::bad_alloc&) {
    std::cerr << "glint grade: out of memory\n";
    return kOutOfMemoryExit;
  } catch (const std::exception& error) {
    std::cerr << "glint grade: " << error.what() << "\n";
    return 2;
  }
  return grade_in_child(assignment, paths, progress_file, first_index, image_folder, cache_folder);
}

int grade_in_child(const Assignment& assignment, const std::vector<std::string>& paths,
                   const std::string& progress_file, size_t first_index, const std::string& image_folder,
                   const std::string& cache_folder) {
  const int descriptor = ::open(progress_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (descriptor < 0) {
    std::cerr << "glint grade: cannot write '" << progress_file << "'\n";
    return 2;
  }
  try {
    OutputBudget budget(assignment.limits, progress_file, image_folder);
    const Submission submission = discover_submission(paths);
    std::vector<PairChoice> choices = choose_pairs(submission, assignment.tasks);
    if (first_index == 0) {
      std::vector<std::string> notes = submission.notes;
      for (size_t t = 0; t < assignment.tasks.size(); ++t)
        notes.push_back(assignment.tasks[t].name + ": " + choices[t].explanation);
      size_t left_out = 0;
      for (const std::string& note : notes) {
        if (budget.take_note(note)) append_line(descriptor, {{"note", note}});
        else ++left_out;
      }
      if (left_out)
        append_line(descriptor, {{"note", std::to_string(left_out) + " more notes left out: a submission's results may hold at most " +
                                              std::to_string(assignment.limits.output_kilobytes) + " KiB (limits.output_kb)"}});
    }
    ReferenceFrames references(assignment, cache_folder, true);
    SubmissionGrader grader(assignment, submission, std::move(choices), references, image_folder);
    Clock::time_point started = Clock::now();
    grader.run(
        first_index,
        [&](size_t index) {
          started = Clock::now();
          append_line(descriptor, {{"begin", index}});
        },
        [&](const CheckOutcome& graded) {
          CheckOutcome outcome = graded;
          outcome.usage.seconds = std::chrono::duration<double>(Clock::now() - started).count();
          outcome.usage.memory_megabytes = peak_address_space_megabytes();
          budget.fit(outcome);
          append_line(descriptor, outcome_to_json(outcome));
        });
  } catch (const std::bad_alloc&) {
    std::cerr << "glint grade: out of memory\n";
    ::close(descriptor);
    return kOutOfMemoryExit;
  } catch (const std::exception& error) {
    std::cerr << "glint grade: " << error.what() << "\n";
    ::close(descriptor);
    return 2;
  }
  ::close(descriptor);
  return 0;
}

}  // namespace glint::grade
