// glint grade beyond one run: shards that are the same share of the class
// on every machine, merged into what one unsharded run writes; merges that
// refuse shards of another assignment, another glint, another class, or
// shards missing, given twice or incomplete; the limits per submission
// (memory, output, time) enforced in the child and reported per check.
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/glint_process.h"
#include "tests/grade_files.h"
#include "tools/grade/batch.h"
#include "tools/grade/child_spawner.h"
#include "tools/grade/shard.h"

namespace fs = std::filesystem;
using namespace glint::testing_support;

namespace {

std::string fresh_folder(const std::string& name) { return fresh_test_folder("grade_scale_test_output", name); }

// A class of six: pages, folders, a submission with failed image checks (so images), a broken page.
const std::vector<std::string> kClass = {
    kFixtures + "/labelled/t2_phong_eye",    kFixtures + "/labelled/t1_lambert_hint",
    kFixtures + "/mistakes",                 kFixtures + "/labelled/t5_toon_floor",
    kFixtures + "/malformed/broken.html",    kFixtures + "/labelled/t3_blinn_hint"};

std::string joined(const std::vector<std::string>& paths) {
  std::string text;
  for (const std::string& path : paths) text += " " + path;
  return text;
}

glint::testing_support::Outcome grade(const std::string& arguments, const std::string& program = "") {
  const std::string command = program.empty() ? glint_command(arguments) : program + " " + arguments;
  return run_command(command + " 2>&1");
}

// The files below `folder` but its reference-frame cache, each with its bytes as a grader could
// compare them: what a run measures (times, memory, when) is blanked.
std::map<std::string, std::string> comparable_tree(const std::string& folder) {
  static const std::regex when(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)");
  static const std::regex used(R"("used": ?\{[^}]*\})");
  static const std::regex usage_html(R"(<br><small>[^<]*</small>)");
  std::map<std::string, std::string> files;
  for (fs::recursive_directory_iterator it(folder), end; it != end; ++it) {
    const std::string relative = fs::relative(it->path(), folder).string();
    if (relative.rfind(".reference_frames", 0) == 0 || !it->is_regular_file()) continue;
    std::string text = read_text(it->path());
    if (it->path().extension() != ".png") {
      text = std::regex_replace(text, when, "WHEN");
      text = std::regex_replace(text, used, "USED");
      text = std::regex_replace(text, usage_html, "");
    }
    files[relative] = text;
  }
  return files;
}

std::set<std::string> graded_names(const std::string& out) {
  std::set<std::string> names;
  const nlohmann::json record = read_json(fs::path(out) / ".grade_run.json");
  for (const nlohmann::json& entry : record.at("graded"))
    names.insert(entry.at("name").get<std::string>());
  return names;
}

}  // namespace

TEST(Shards, TheShareIsTheStudentsNotTheOrderNorTheMachine) {
  EXPECT_EQ(glint::grade::parse_shard("3/8").index, 3);
  EXPECT_EQ(glint::grade::parse_shard("3/8").count, 8);
  for (const char* bad : {"0/4", "5/4", "4", "a/b", "1/0", "/4", "2/"}) {
    try {
      glint::grade::parse_shard(bad);
      ADD_FAILURE() << bad << " was taken";
    } catch (const std::invalid_argument& error) {
      EXPECT_TRUE(contains(error.what(), "K/N")) << error.what();
    }
  }
  // One class in two places (two machines' checkouts), given in two orders: the same students,
  // each in the same one of four shares.
  const std::string folder = fresh_folder("two_machines");
  std::vector<std::vector<std::string>> here, there;
  for (int section = 1; section <= 2; ++section)
    for (int student = 1; student <= 40; ++student) {
      const std::string name = "section" + std::to_string(section) + "/student" + std::to_string(student);
      for (const char* machine : {"machine_a/class", "machine_b/checkout/class"}) {
        write_text(fs::path(folder) / machine / name / "task2.html", "<script></script>\n");
        (std::string(machine) == "machine_a/class" ? here : there)
            .push_back({(fs::path(folder) / machine / name).string()});
      }
    }
  std::reverse(there.begin(), there.end());
  std::map<std::string, int> share_here, share_there;
  std::vector<int> sizes(4, 0);
  for (const auto& [plan, shares] : {std::pair{&here, &share_here}, std::pair{&there, &share_there}})
    for (const glint::grade::SubmissionJob& job : glint::grade::plan_jobs(*plan, folder + "/out")) {
      int holders = 0;
      for (int k = 1; k <= 4; ++k)
        if (glint::grade::shard_holds({k, 4}, job.name)) {
          (*shares)[job.name] = k;
          ++holders;
          if (plan == &here) ++sizes[k - 1];
        }
      EXPECT_EQ(holders, 1) << job.name;
    }
  EXPECT_EQ(share_here.size(), 80u);
  EXPECT_EQ(share_here, share_there);
  // A deterministic quarter each, not one shard with most of the class.
  for (int size : sizes) EXPECT_GE(size, 10) << "of 80";
}

class ShardedClass : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    whole_ = fresh_folder("whole");
    auto run = grade("grade " + kAssignment + joined(kClass) + " -j 2 -q --out " + whole_);
    ASSERT_EQ(run.exit_code, 1) << run.output;
    for (int k = 1; k <= 3; ++k) {
      shards_.push_back(fresh_folder("shard" + std::to_string(k)));
      run = grade("grade " + kAssignment + joined(kClass) + " -j 2 -q --shard " + std::to_string(k) + "/3 --out " +
                  shards_.back());
      ASSERT_LE(run.exit_code, 1) << run.output;
    }
  }

  static std::string shard_list() {
    std::string list;
    for (const std::string& shard : shards_) list += " " + shard;
    return list;
  }

  static std::string whole_;
  static std::vector<std::string> shards_;
};

std::string ShardedClass::whole_;
std::vector<std::string> ShardedClass::shards_;

TEST_F(ShardedClass, EachShardGradesItsShareAndTheMergeIsTheUnshardedRun) {
  // Every student in exactly one shard, the one their name hashes to.
  std::set<std::string> seen;
  for (int k = 1; k <= 3; ++k)
    for (const std::string& name : graded_names(shards_[k - 1])) {
      EXPECT_TRUE(glint::grade::shard_holds({k, 3}, name)) << name << " in shard " << k;
      EXPECT_TRUE(seen.insert(name).second) << name << " graded twice";
    }
  EXPECT_EQ(seen, graded_names(whole_));
  EXPECT_EQ(seen.size(), kClass.size());

  const std::string merged = fresh_folder("merged");
  auto run = grade("grade merge" + shard_list() + " --out " + merged);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "merged 3 shards: 6 submissions")) << run.output;
  const std::map<std::string, std::string> expected = comparable_tree(whole_), got = comparable_tree(merged);
  // summary.csv, index.html, the record, and every student's results.json, report.html, state and images.
  EXPECT_GT(expected.size(), 20u);
  EXPECT_TRUE(expected.count("mistakes/images/task1_2_difference.png"));
  for (const auto& [file, bytes] : expected) {
    auto found = got.find(file);
    if (found == got.end()) ADD_FAILURE() << "the merge lacks " << file;
    else EXPECT_TRUE(found->second == bytes) << file << " differs";
  }
  for (const auto& [file, bytes] : got) EXPECT_TRUE(expected.count(file)) << "the merge adds " << file;
  // Byte for byte, as the teacher opens them.
  EXPECT_EQ(read_text(fs::path(merged) / "summary.csv"), read_text(fs::path(whole_) / "summary.csv"));
  EXPECT_EQ(read_text(fs::path(merged) / "index.html"), read_text(fs::path(whole_) / "index.html"));
}

TEST_F(ShardedClass, MergeRefusesWhatIsNotOneClass) {
  const std::string folder = fresh_folder("refusals");
  auto refused = [&](const std::string& shards, const std::string& why) {
    auto run = grade("grade merge" + shards + " --out " + folder + "/out");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_TRUE(contains(run.output, why)) << run.output;
    EXPECT_EQ(run.output.find('\n'), run.output.size() - 1) << "one line: " << run.output;
  };
  refused(" " + shards_[0] + " " + shards_[2], "shard 2/3 is missing: grade it with glint grade --shard 2/3");
  refused(shard_list() + " " + shards_[1], "shard 2/3 is given twice");
  refused(" " + kFixtures, "holds no record of a glint grade run");
  refused(shard_list() + " " + whole_, "splits the class in 1");
  auto run = grade("grade merge" + shard_list() + " --out " + shards_[0]);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(contains(run.output, "is also a shard's folder")) << run.output;

  // Shard 2/3 again against a copy of the assignment with one check worth another point.
  const fs::path changed = fs::path(folder) / "changed_assignment";
  fs::copy(fs::path(kAssignment).parent_path(), changed);
  std::string toml = read_text(changed / "assignment.toml");
  toml.replace(toml.find("points = 2"), 10, "points = 3");
  write_text(changed / "assignment.toml", toml);
  const std::string other_assignment = folder + "/other_assignment";
  run = grade("grade " + (changed / "assignment.toml").string() + joined(kClass) + " -q --shard 2/3 --out " +
              other_assignment);
  ASSERT_LE(run.exit_code, 1) << run.output;
  refused(" " + shards_[0] + " " + other_assignment + " " + shards_[2],
          "was graded against another assignment than shard 1/3 ('" + shards_[0] + "'): assignment.toml differs");

  // Another build of glint: the same program with another build ID (a byte of its GNU build-ID note
  // changed), which runs the same and fingerprints apart.
  const std::string program = folder + "/glint_other_build";
  std::string bytes = read_text(std::string(GLINT_BINARY_DIR) + "/glint");
  const size_t note = bytes.find(std::string("\x04\0\0\0\x14\0\0\0\x03\0\0\0GNU\0", 16));
  ASSERT_NE(note, std::string::npos) << "glint has no GNU build ID note";
  bytes[note + 16] = static_cast<char>(bytes[note + 16] ^ 0x5a);
  write_text(program, bytes);
  fs::permissions(program, fs::perms::owner_all, fs::perm_options::add);
  const std::string other_glint = folder + "/other_glint";
  run = grade("grade " + kAssignment + joined(kClass) + " -q --shard 2/3 --out " + other_glint, program);
  ASSERT_LE(run.exit_code, 1) << run.output;
  refused(" " + shards_[0] + " " + other_glint + " " + shards_[2], "was graded by another glint program");

  // A class of five for shard 2/3: another list of submissions.
  const std::vector<std::string> five(kClass.begin(), kClass.end() - 1);
  const std::string other_class = folder + "/other_class";
  run = grade("grade " + kAssignment + joined(five) + " -q --shard 2/3 --out " + other_class);
  ASSERT_LE(run.exit_code, 1) << run.output;
  refused(" " + shards_[0] + " " + other_class + " " + shards_[2], "was graded from another list of submissions");

  // A shard whose record names a student whose result is gone.
  const std::string damaged = folder + "/damaged";
  fs::copy(shards_[0], damaged, fs::copy_options::recursive);
  const nlohmann::json record = read_json(fs::path(damaged) / ".grade_run.json");
  ASSERT_FALSE(record.at("graded").empty()) << "shard 1/3 of this class grades nobody";
  const std::string student = record.at("graded")[0].at("folder");
  fs::remove(fs::path(damaged) / student / ".grade_state.json");
  refused(" " + damaged + " " + shards_[1] + " " + shards_[2], "holds no result of theirs");
}

namespace {

// An assignment over the time-limit fixture's flat shaders with the given [limits].
std::string limits_assignment(const std::string& folder, const std::string& limits) {
  const std::string path = folder + "/assignment.toml";
  write_text(path, "name = \"limits\"\n[limits]\n" + limits + "\n[references]\nflat = { vertex = \"" + kFixtures +
                       "/timeout/flat.vert\", fragment = \"" + kFixtures + "/timeout/flat.frag\" }\n"
                       "[[tasks]]\nid = \"flat\"\nname = \"Flat\"\nreference = \"flat\"\n"
                       "[[tasks.checks]]\nname = \"image\"\nkind = \"image\"\nmin_within = 0.9\npoints = 1\n"
                       "[[tasks.checks]]\nname = \"Shade(x)\"\nkind = \"function\"\nfunction = \"Shade\"\n"
                       "returns = \"float\"\narguments = [\"float x scalar\"]\nsamples = 8\npoints = 1\n");
  return path;
}

nlohmann::json graded_with_limits(const std::string& name, const std::string& limits, const std::string& submission) {
  const std::string folder = fresh_folder(name);
  auto run = grade("grade " + limits_assignment(folder, limits) + " " + submission + " -q --out " + folder + "/out");
  EXPECT_LE(run.exit_code, 1) << run.output;
  return read_json(folder + "/out/results.json");
}

}  // namespace

// A child backs its heap with huge pages, and tunables the user set still win.
TEST(Limits, ChildrenAskForHugePagesAndKeepTheUsersTunables) {
  const char* const plain[] = {"HOME=/home/teacher", "LANG=C", nullptr};
  const std::vector<std::string> added = glint::grade::child_environment(plain);
  const std::string ours =
      "glibc.malloc.hugetlb=1:glibc.malloc.trim_threshold=1073741824:glibc.malloc.mmap_threshold=33554432";
  EXPECT_EQ(added, (std::vector<std::string>{"HOME=/home/teacher", "LANG=C", "GLIBC_TUNABLES=" + ours}));
  const char* const tuned[] = {"GLIBC_TUNABLES=glibc.malloc.hugetlb=0:glibc.malloc.arena_max=2", "LANG=C", nullptr};
  const std::vector<std::string> kept = glint::grade::child_environment(tuned);
  // glibc reads the list left to right, so the user's hugetlb=0, after ours, is the one that holds.
  EXPECT_EQ(kept, (std::vector<std::string>{
                      "GLIBC_TUNABLES=" + ours + ":glibc.malloc.hugetlb=0:glibc.malloc.arena_max=2",
                      "LANG=C"}));
}

TEST(Limits, MemoryIsCappedInTheChildAndReportedPerCheck) {
  // A 1024 x 1024 frame needs more than 64 MiB of address space; the function check does not.
  const std::string dim = kFixtures + "/limits/dim";
  const nlohmann::json capped = graded_with_limits("memory_capped", "width = 1024\nheight = 1024\nmemory_mb = 64", dim);
  const nlohmann::json& image = capped.at("tests").at(0);
  EXPECT_EQ(image.at("score"), 0);
  EXPECT_TRUE(contains(image.at("output"), "ran out of memory: grading a submission may use at most 64 MiB (limits.memory_mb)"))
      << image.at("output");
  EXPECT_LE(image.at("extra_data").at("used").at("memory_mb").get<double>(), 64.0);
  EXPECT_EQ(capped.at("tests").at(1).at("score"), 1) << capped.at("tests").at(1).at("output");
  EXPECT_EQ(capped.at("extra_data").at("limits").at("memory_mb"), 64);
  // With room, the same check runs and judges the image (the dim red is not the reference's).
  const nlohmann::json roomy = graded_with_limits("memory_roomy", "width = 1024\nheight = 1024", dim);
  const nlohmann::json& judged = roomy.at("tests").at(0);
  EXPECT_FALSE(contains(judged.at("output"), "memory")) << judged.at("output");
  EXPECT_TRUE(contains(judged.at("output"), "of pixels within")) << judged.at("output");
  EXPECT_GT(judged.at("extra_data").at("used").at("memory_mb").get<double>(), 64.0);
  EXPECT_GT(judged.at("extra_data").at("used").at("seconds").get<double>(), 0.0);
}

TEST(Limits, OutputIsCutToTheLimitAndSaysSo) {
  const std::string dim = kFixtures + "/limits/dim";
  const nlohmann::json roomy = graded_with_limits("output_roomy", "width = 256\nheight = 256", dim);
  const nlohmann::json& judged = roomy.at("tests").at(0);
  EXPECT_EQ(judged.at("score"), 0);
  EXPECT_FALSE(judged.at("extra_data").at("used").contains("output_cut"));
  EXPECT_TRUE(fs::exists(fs::path(GLINT_BINARY_DIR) / "grade_scale_test_output/output_roomy/out/images/flat_0_difference.png"));

  const nlohmann::json cut = graded_with_limits("output_cut", "width = 256\nheight = 256\noutput_kb = 1", dim);
  bool any_cut = false;
  for (const nlohmann::json& test : cut.at("tests")) {
    const nlohmann::json& used = test.at("extra_data").at("used");
    if (!used.value("output_cut", false)) continue;
    any_cut = true;
    EXPECT_LE(used.at("output_kb").get<double>(), 1.0) << test.at("name");
  }
  EXPECT_TRUE(any_cut) << cut.dump(1);
  // The image check's pictures are what goes first; no file of them is left.
  EXPECT_FALSE(fs::exists(fs::path(GLINT_BINARY_DIR) / "grade_scale_test_output/output_cut/out/images/flat_0_difference.png"));
  EXPECT_EQ(cut.at("tests").at(0).at("score"), 0);
  EXPECT_TRUE(contains(read_text(fs::path(GLINT_BINARY_DIR) / "grade_scale_test_output/output_cut/out/results.json"),
                       "(limits.output_kb)"));
}

TEST(Limits, ASubmissionsTimeIsCappedAcrossItsChecks) {
  // Each check may take 20 s, the submission 1 s in all: the endless first check is stopped
  // at 1 s and the second is not started.
  const std::string folder = fresh_folder("submission_time");
  const std::string assignment = folder + "/assignment.toml";
  std::string toml = read_text(kFixtures + "/timeout/assignment.toml");
  toml.replace(toml.find("check_seconds = 2"), 17, "check_seconds = 20\nsubmission_seconds = 1");
  write_text(assignment, std::regex_replace(toml, std::regex("flat\\."), kFixtures + "/timeout/flat."));
  auto run = grade("grade " + assignment + " " + kFixtures + "/timeout/endless -q --out " + folder + "/out");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const nlohmann::json results = read_json(folder + "/out/results.json");
  for (const nlohmann::json& test : results.at("tests")) {
    EXPECT_EQ(test.at("score"), 0) << test.at("name");
    EXPECT_TRUE(contains(test.at("output"), "took more than 1 s in all (limits.submission_seconds)")) << test.at("output");
  }
  EXPECT_LT(results.at("tests").at(0).at("extra_data").at("used").at("seconds").get<double>(), 10.0);
}

TEST(Limits, BadLimitsAreUsageErrors) {
  const std::string folder = fresh_folder("bad_limits");
  for (const char* limits : {"memory_mb = 8", "output_kb = 0", "submission_seconds = -1", "check_seconds = 0"}) {
    auto run = grade("grade " + limits_assignment(folder, limits) + " " + kFixtures + "/limits/dim --out " + folder + "/out");
    EXPECT_EQ(run.exit_code, 2) << limits;
    EXPECT_TRUE(contains(run.output, "limits")) << run.output;
  }
}

namespace {

// The time-limit fixture's assignment with its shaders' paths made absolute, written into `folder`.
std::string timeout_assignment(const std::string& folder, const std::string& limits_line = "check_seconds = 2") {
  std::string toml = read_text(kFixtures + "/timeout/assignment.toml");
  toml.replace(toml.find("check_seconds = 2"), 17, limits_line);
  const std::string path = folder + "/assignment.toml";
  write_text(path, std::regex_replace(toml, std::regex("flat\\."), kFixtures + "/timeout/flat."));
  return path;
}

// A spawner of `glint` for the time-limit assignment (a check may take 60 s), written into `folder`.
std::unique_ptr<glint::grade::ChildSpawner> test_spawner(const std::string& folder) {
  const char* const environment[] = {"LANG=C", nullptr};
  return std::make_unique<glint::grade::ChildSpawner>(timeout_assignment(folder, "check_seconds = 60"),
                                                      glint::grade::child_environment(environment),
                                                      std::string(GLINT_BINARY_DIR) + "/glint");
}

// A child's request for `submission`, its files named after `name` in `folder`, with an exec'd child's limits.
glint::grade::ChildRequest test_request(const std::string& folder, const std::string& submission, const std::string& name) {
  glint::grade::ChildRequest request;
  request.paths = {submission};
  request.progress_file = folder + "/" + name + ".progress.jsonl";
  request.image_folder = folder + "/" + name + "_images";
  request.cache_folder = folder + "/cache";
  fs::create_directories(request.cache_folder);
  request.memory_bytes = 2048ull << 20;
  request.file_size_bytes = 64ull << 20;
  return request;
}

bool wait_for_exit(glint::grade::ChildSpawner& spawner, pid_t pid, int& status) {
  for (int tries = 0; tries < 3000; ++tries) {
    if (spawner.exited(pid, status)) return true;
    ::usleep(10000);
  }
  return false;
}

}  // namespace

TEST(ChildSpawner, ForksEachChildInItsOwnGroupAndReportsHowItEnded) {
  const std::string folder = fresh_folder("spawner");
  const std::unique_ptr<glint::grade::ChildSpawner> spawner = test_spawner(folder);
  ASSERT_TRUE(spawner->ok());
  glint::grade::ChildRequest request = test_request(folder, kFixtures + "/limits/dim", "dim");
  const pid_t finishing = spawner->start(request);
  ASSERT_GT(finishing, 0);
  int status = -1;
  ASSERT_TRUE(wait_for_exit(*spawner, finishing, status));
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  // It graded both checks, in order, as an exec'd child writes them.
  const std::string progress = read_text(request.progress_file);
  EXPECT_TRUE(contains(progress, "\"index\":0") && contains(progress, "\"index\":1")) << progress;
  EXPECT_FALSE(spawner->exited(finishing, status));

  // An endless check, stopped as the batch stops one: the whole group, reported as killed.
  request = test_request(folder, kFixtures + "/timeout/endless", "endless");
  const pid_t endless = spawner->start(request);
  ASSERT_GT(endless, 0);
  EXPECT_NE(endless, finishing);
  EXPECT_EQ(::getpgid(endless), endless);
  EXPECT_FALSE(spawner->exited(endless, status));
  ::kill(-endless, SIGKILL);
  ASSERT_TRUE(wait_for_exit(*spawner, endless, status));
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
}

TEST(ChildSpawner, ASpawnerThatCannotLoadTheAssignmentIsGivenUp) {
  const char* const environment[] = {"LANG=C", nullptr};
  glint::grade::ChildSpawner spawner(fresh_folder("spawner_gone") + "/missing.toml",
                                     glint::grade::child_environment(environment),
                                     std::string(GLINT_BINARY_DIR) + "/glint");
  glint::grade::ChildRequest request;
  request.paths = {kFixtures + "/limits/dim"};
  EXPECT_EQ(spawner.start(request), -1);
  EXPECT_FALSE(spawner.ok());
}

TEST(ChildSpawner, ForkedAndExecdChildrenGradeTheSame) {
  // GLINT_GRADE_CHILDREN=exec grades as where no spawner starts; the class, with a
  // broken page and failed images, and an endless check stopped by its time limit.
  const std::string folder = fresh_folder("spawned_or_execd");
  const std::string assignment = std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/assignment.toml";
  const std::string timed = timeout_assignment(folder);
  std::map<std::string, std::string> trees[2];
  for (int exec = 0; exec < 2; ++exec) {
    const std::string out = folder + (exec ? "/execd" : "/spawned");
    const std::string mode = exec ? "GLINT_GRADE_CHILDREN=exec " : "";
    auto run = run_command(mode + glint_command("grade " + assignment + joined(kClass) + " -j 2 -q --out " + out + "/class") + " 2>&1");
    EXPECT_LE(run.exit_code, 1) << run.output;
    run = run_command(mode + glint_command("grade " + timed + " " + kFixtures + "/timeout/endless -q --out " + out + "/timed") + " 2>&1");
    EXPECT_EQ(run.exit_code, 1) << run.output;
    trees[exec] = comparable_tree(out);
  }
  ASSERT_EQ(trees[0].size(), trees[1].size());
  EXPECT_GT(trees[0].size(), 20u);
  for (const auto& [file, text] : trees[0]) EXPECT_TRUE(trees[1][file] == text) << file;
  EXPECT_TRUE(contains(trees[0]["timed/results.json"], "at most 2 s")) << trees[0]["timed/results.json"];
}

namespace {

// The pids of the processes whose command line holds every one of `words`.
std::vector<pid_t> processes_with(const std::vector<std::string>& words) {
  std::vector<pid_t> found;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stream(entry.path() / "cmdline", std::ios::binary);
    const std::string line((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
    bool all = true;
    for (const std::string& word : words) all = all && line.find(word) != std::string::npos;
    if (all) found.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return found;
}

}  // namespace

TEST(ChildSpawner, ChildrenOfASpawnerThatDiesAreStoppedAndCountAsLost) {
  const std::string folder = fresh_folder("spawner_dies");
  const std::unique_ptr<glint::grade::ChildSpawner> spawner = test_spawner(folder);
  const glint::grade::ChildRequest request = test_request(folder, kFixtures + "/timeout/endless", "endless");
  const pid_t endless = spawner->start(request);
  ASSERT_GT(endless, 0);
  ASSERT_GT(spawner->spawner_pid(), 0);
  ::kill(spawner->spawner_pid(), SIGKILL);
  int status = -1;
  ASSERT_TRUE(wait_for_exit(*spawner, endless, status));
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  EXPECT_TRUE(spawner->lost(endless));
  EXPECT_FALSE(spawner->ok());
  EXPECT_EQ(spawner->start(request), -1);
  // The endless child itself was stopped: it is gone, or a zombie no one has reaped yet.
  for (int tries = 0; tries < 500; ++tries) {
    std::ifstream stat("/proc/" + std::to_string(endless) + "/stat");
    std::string pid, command, state;
    if (!(stat >> pid >> command >> state) || state == "Z" || state == "X") break;
    ASSERT_LT(tries, 499) << "the endless child still runs, in state " << state;
    ::usleep(10000);
  }
}

namespace {

// Whether `pid` ends (is gone, or a zombie no one has reaped) within five seconds.
bool ends_soon(pid_t pid) {
  for (int tries = 0; tries < 500; ++tries) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string field, command, state;
    if (!(stat >> field >> command >> state) || state == "Z" || state == "X") return true;
    ::usleep(10000);
  }
  return false;
}

}  // namespace

// The spawner dies before the batch has heard of a child (here the batch
// never asks again): the child, a student's endless loop, ends by itself.
TEST(ChildSpawner, AChildWhoseSpawnerDiesEndsWithoutTheBatchStoppingIt) {
  const std::string folder = fresh_folder("spawner_dies_alone");
  const std::unique_ptr<glint::grade::ChildSpawner> spawner = test_spawner(folder);
  const pid_t endless = spawner->start(test_request(folder, kFixtures + "/timeout/endless", "endless"));
  ASSERT_GT(endless, 0);
  ASSERT_TRUE(fs::exists("/proc/" + std::to_string(endless)));
  ::kill(spawner->spawner_pid(), SIGKILL);
  EXPECT_TRUE(ends_soon(endless)) << "the endless child runs on without its spawner";
}

// A batch that dies (a teacher's kill -9) closes its connection: the
// spawner stops the children no one will read, and exits.
TEST(ChildSpawner, ABatchThatDiesTakesTheSpawnerAndItsChildrenWithIt) {
  const std::string folder = fresh_folder("batch_dies");
  int pids[2];
  ASSERT_EQ(::pipe(pids), 0);
  const pid_t batch = ::fork();
  if (batch == 0) {
    ::close(pids[0]);
    auto* spawner = test_spawner(folder).release();  // never destroyed: the batch dies
    const pid_t found[2] = {spawner->spawner_pid(),
                            spawner->start(test_request(folder, kFixtures + "/timeout/endless", "endless"))};
    if (::write(pids[1], found, sizeof found) != static_cast<ssize_t>(sizeof found)) ::_exit(3);
    ::_exit(0);
  }
  ::close(pids[1]);
  pid_t found[2] = {-1, -1};
  const ssize_t got = ::read(pids[0], found, sizeof found);
  ::close(pids[0]);
  ::waitpid(batch, nullptr, 0);
  ASSERT_EQ(got, static_cast<ssize_t>(sizeof found));
  ASSERT_GT(found[0], 0);
  ASSERT_GT(found[1], 0);
  EXPECT_TRUE(ends_soon(found[1])) << "the endless child runs on after its batch died";
  EXPECT_TRUE(ends_soon(found[0])) << "the spawner runs on after its batch died";
}

// Without a spawner the batch execs its children itself; a batch that dies
// (a teacher's kill -9) takes those with it too.
TEST(ChildSpawner, AnExecdChildEndsWithTheBatchThatStartedIt) {
  const std::string folder = fresh_folder("batch_dies_exec");
  const std::string command = "exec env GLINT_GRADE_CHILDREN=exec " +
                              glint_command("grade " + timeout_assignment(folder, "check_seconds = 60") + " " +
                                            kFixtures + "/timeout/endless -q --out " + folder + "/out") +
                              " > " + folder + "/log 2>&1";
  const pid_t batch = ::fork();
  if (batch == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(batch, 0);
  // Once the exec'd child is grading, the batch is killed.
  std::vector<pid_t> children;
  for (int tries = 0; tries < 1000 && children.empty(); ++tries) {
    if (fs::exists(folder + "/out/.progress.jsonl")) children = processes_with({folder, "--child-progress"});
    ::usleep(10000);
  }
  ::kill(batch, SIGKILL);
  ::waitpid(batch, nullptr, 0);
  ASSERT_EQ(children.size(), 1u) << read_text(folder + "/log");
  EXPECT_TRUE(ends_soon(children[0])) << "the exec'd endless child runs on after its batch died";
}

TEST(ChildSpawner, ACheckTheSpawnerDiedInRunsAgainInsteadOfCountingAsACrash) {
  // The spawner is killed while the endless check runs; the check is run
  // again in an exec'd child, which the time limit stops, so the student
  // reads "at most 2 s" and never "crashed".
  const std::string folder = fresh_folder("spawner_killed_in_batch");
  const std::string command = glint_command("grade " + timeout_assignment(folder) + " " + kFixtures +
                                            "/timeout/endless -q --out " + folder + "/out") + " > " + folder + "/log 2>&1";
  FILE* batch = ::popen(command.c_str(), "r");
  ASSERT_NE(batch, nullptr);
  bool killed = false;
  for (int tries = 0; tries < 1000 && !killed; ++tries) {
    // Once the child is grading (its progress file exists), its spawner is
    // killed: the one of the two with this command line (a forked child
    // keeps it) whose parent is not the other.
    if (fs::exists(folder + "/out/.progress.jsonl")) {
      const std::vector<pid_t> found = processes_with({folder, "--child-spawner"});
      for (pid_t pid : found) {
        std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
        std::string field, state;
        pid_t parent = 0;
        stat >> field >> field >> state >> parent;
        if (found.size() == 2 && std::find(found.begin(), found.end(), parent) == found.end())
          killed = ::kill(pid, SIGKILL) == 0;
      }
    }
    ::usleep(10000);
  }
  const int status = ::pclose(batch);
  ASSERT_TRUE(killed) << read_text(folder + "/log");
  EXPECT_EQ(WEXITSTATUS(status), 1) << read_text(folder + "/log");
  const nlohmann::json results = read_json(folder + "/out/results.json");
  const nlohmann::json& image = results.at("tests").at(0);
  EXPECT_TRUE(contains(image.at("output"), "at most 2 s")) << image.at("output");
  EXPECT_FALSE(contains(image.at("output"), "crashed")) << image.at("output");
  EXPECT_EQ(results.at("tests").at(1).at("score"), 1) << results.at("tests").at(1).at("output");
}
