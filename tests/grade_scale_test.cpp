// glint grade beyond one run: the limits per submission (memory, output,
// time) enforced in the child and reported per check.
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/glint_process.h"
#include "tests/grade_files.h"

namespace fs = std::filesystem;
using namespace glint::testing_support;

namespace {

std::string fresh_folder(const std::string& name) { return fresh_test_folder("grade_scale_test_output", name); }

glint::testing_support::Outcome grade(const std::string& arguments) { return run_command(glint_command(arguments) + " 2>&1"); }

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
