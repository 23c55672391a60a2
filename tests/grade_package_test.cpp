// glint grade package, run as the graders run it: Gradescope's autograder
// zip unpacked into a temporary /autograder, its setup.sh building glint
// from the zip's source (the apt-get part is skipped: the packages are
// here, and a guard fails the test rather than download), run_autograder
// grading a correct and a broken submission into results.json, checked
// against Gradescope's documented fields; the GitHub Classroom workflow's
// grading script writing the runner result its reporter reads.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/glint_process.h"
#include "tests/grade_files.h"
#include "tools/grade/assignment.h"

namespace fs = std::filesystem;
using namespace glint::testing_support;

namespace {

std::string fresh_folder(const std::string& name) { return fresh_test_folder("grade_package_test_output", name); }

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// What Gradescope's autograder specification says results.json may hold, and of what type;
// every way `results` strays from it, one a line.
std::string gradescope_schema_errors(const nlohmann::json& results) {
  static const std::set<std::string> visibilities = {"hidden", "after_due_date", "after_published", "visible"};
  static const std::set<std::string> formats = {"text", "html", "simple_format", "md", "ansi"};
  std::string errors;
  auto fail = [&](const std::string& what) { errors += what + "\n"; };
  auto check_enum = [&](const nlohmann::json& object, const char* key, const std::set<std::string>& allowed,
                        const std::string& where) {
    if (!object.contains(key)) return;
    if (!object[key].is_string() || !allowed.count(object[key].get<std::string>()))
      fail(where + key + " is " + object[key].dump() + ", not one of the documented values");
  };
  auto check_type = [&](const nlohmann::json& object, const char* key, bool (nlohmann::json::*is)() const noexcept,
                        const std::string& where) {
    if (object.contains(key) && !(object[key].*is)()) fail(where + key + " has the wrong type: " + object[key].dump());
  };
  if (!results.is_object()) return "results.json is not an object\n";
  static const std::set<std::string> top_keys = {"score", "execution_time", "output", "output_format",
                                                 "test_output_format", "test_name_format", "visibility",
                                                 "stdout_visibility", "extra_data", "tests", "leaderboard"};
  for (auto it = results.begin(); it != results.end(); ++it)
    if (!top_keys.count(it.key())) fail("undocumented top-level field " + it.key());
  check_type(results, "score", &nlohmann::json::is_number, "");
  check_type(results, "execution_time", &nlohmann::json::is_number, "");
  check_type(results, "output", &nlohmann::json::is_string, "");
  check_type(results, "extra_data", &nlohmann::json::is_object, "");
  check_type(results, "tests", &nlohmann::json::is_array, "");
  check_type(results, "leaderboard", &nlohmann::json::is_array, "");
  for (const char* key : {"output_format", "test_output_format", "test_name_format"}) check_enum(results, key, formats, "");
  for (const char* key : {"visibility", "stdout_visibility"}) check_enum(results, key, visibilities, "");
  static const std::set<std::string> test_keys = {"score",  "max_score",     "status", "name", "name_format", "number",
                                                  "output", "output_format", "tags",   "visibility", "extra_data"};
  bool every_test_scored = results.contains("tests") && results["tests"].is_array();
  if (results.contains("tests") && results["tests"].is_array())
    for (const nlohmann::json& test : results["tests"]) {
      const std::string where = "test " + test.value("name", std::string("?")) + ": ";
      if (!test.is_object()) {
        fail("a test is not an object");
        continue;
      }
      for (auto it = test.begin(); it != test.end(); ++it)
        if (!test_keys.count(it.key())) fail(where + "undocumented field " + it.key());
      check_type(test, "score", &nlohmann::json::is_number, where);
      check_type(test, "max_score", &nlohmann::json::is_number, where);
      check_type(test, "name", &nlohmann::json::is_string, where);
      check_type(test, "number", &nlohmann::json::is_string, where);
      check_type(test, "output", &nlohmann::json::is_string, where);
      check_type(test, "tags", &nlohmann::json::is_array, where);
      check_type(test, "extra_data", &nlohmann::json::is_object, where);
      check_enum(test, "status", {"passed", "failed"}, where);
      check_enum(test, "visibility", visibilities, where);
      check_enum(test, "output_format", formats, where);
      check_enum(test, "name_format", formats, where);
      every_test_scored = every_test_scored && test.contains("score");
      if (test.contains("score") && test.contains("max_score") && test["score"].is_number() &&
          test["max_score"].is_number() &&
          (test["score"].get<double>() < 0 || test["score"].get<double>() > test["max_score"].get<double>()))
        fail(where + "score outside 0..max_score");
    }
  if (!results.contains("score") && !every_test_scored) fail("no score: neither at the top nor on every test");
  return errors;
}

double test_total(const nlohmann::json& results) {
  double total = 0;
  for (const nlohmann::json& test : results.at("tests")) total += test.at("score").get<double>();
  return total;
}

// Runs Gradescope's run_autograder on `submission` (a folder's files, or one file) in `root`.
nlohmann::json run_autograder(const std::string& root, const std::string& submission) {
  fs::remove_all(fs::path(root) / "submission");
  fs::remove_all(fs::path(root) / "results");
  fs::create_directories(fs::path(root) / "submission");
  if (fs::is_directory(submission)) fs::copy(submission, fs::path(root) / "submission", fs::copy_options::recursive);
  else fs::copy(submission, fs::path(root) / "submission");
  const auto run = run_command("cd " + quoted(root) + " && GLINT_AUTOGRADER_ROOT=" + quoted(root) + " ./run_autograder 2>&1");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const fs::path results = fs::path(root) / "results" / "results.json";
  if (!fs::exists(results)) {
    ADD_FAILURE() << "run_autograder wrote no results.json:\n" << run.output;
    return nlohmann::json::object();
  }
  return nlohmann::json::parse(read_text(results));
}

}  // namespace

TEST(GradescopePackage, SetupBuildsGlintAndRunAutograderGradesIntoResultsJson) {
  const std::string folder = fresh_folder("gradescope");
  const std::string zip = folder + "/w06_autograder.zip";
  auto run = run_command(glint_command("grade package --gradescope " + zip + " " + kAssignment + " 2>&1"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // unzip checks every entry's CRC; both scripts at the root of the archive, executable.
  run = run_command("unzip -t " + quoted(zip) + " 2>&1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = run_command("unzip -Z " + quoted(zip) + " setup.sh run_autograder assignment/assignment.toml 2>&1");
  EXPECT_TRUE(contains(run.output, "-rwxr-xr-x") && contains(run.output, " setup.sh")) << run.output;
  EXPECT_TRUE(contains(run.output, " run_autograder")) << run.output;
  EXPECT_TRUE(contains(run.output, "-rw-r--r--")) << run.output;
  // The same files give the same zip.
  run = run_command(glint_command("grade package --gradescope " + folder + "/again.zip " + kAssignment + " 2>&1"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(read_text(zip) == read_text(folder + "/again.zip"));

  // /autograder as Gradescope lays it out: the zip in source/, run_autograder copied beside it.
  const std::string root = folder + "/autograder";
  fs::create_directories(root);
  run = run_command("unzip -q " + quoted(zip) + " -d " + quoted(root + "/source") + " 2>&1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(root + "/source/assignment/reference.html"));
  fs::copy_file(root + "/source/run_autograder", root + "/run_autograder");

  // setup.sh's build; a package missing here would make it call apt-get, which must not download.
  const std::string guard = folder + "/no_network";
  write_text(fs::path(guard) / "apt-get", "#!/bin/sh\necho \"apt-get $*: a package setup.sh installs is missing here\" >&2\nexit 100\n");
  fs::permissions(fs::path(guard) / "apt-get", fs::perms(0755));
  const std::string compiler_cache =
      run_command("command -v ccache").exit_code == 0
          ? "CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR=${CCACHE_BASEDIR:-" +
                quoted(GLINT_SOURCE_DIR) + "} "
          : "";
  run = run_command("PATH=" + quoted(guard) + ":$PATH " + compiler_cache + "bash " + quoted(root + "/source/setup.sh") +
                    " > " + quoted(folder + "/setup.log") + " 2>&1; echo $?");
  ASSERT_EQ(run.output, "0\n") << read_text(folder + "/setup.log").substr(0, 20000);
  EXPECT_TRUE(contains(read_text(folder + "/setup.log"), "glint 0.1"));

  const double most = glint::grade::load_assignment(kAssignment).max_score();
  const nlohmann::json correct = run_autograder(root, kFixtures + "/correct");
  EXPECT_EQ(gradescope_schema_errors(correct), "") << correct.dump(1).substr(0, 4000);
  EXPECT_EQ(correct.value("score", -1.0), most);
  EXPECT_EQ(test_total(correct), most);
  EXPECT_EQ(correct.at("tests").size(), glint::grade::load_assignment(kAssignment).check_count());

  const nlohmann::json broken = run_autograder(root, kFixtures + "/malformed/broken.html");
  EXPECT_EQ(gradescope_schema_errors(broken), "") << broken.dump(1).substr(0, 4000);
  EXPECT_EQ(broken.value("score", -1.0), 0.0);
  EXPECT_EQ(broken.at("tests").size(), correct.at("tests").size());
  for (const nlohmann::json& test : broken.at("tests")) {
    EXPECT_EQ(test.at("status"), "failed") << test.at("name");
    EXPECT_FALSE(test.at("output").get<std::string>().empty()) << test.at("name");
  }
  EXPECT_TRUE(contains(broken.at("tests").at(8).at("output"), "broken.html")) << broken.at("tests").at(8).dump(1);

  // Without a glint to run, the student still gets a results.json that says so.
  const std::string empty_root = folder + "/autograder_without_glint";
  fs::create_directories(empty_root);
  fs::copy_file(root + "/run_autograder", empty_root + "/run_autograder");
  const nlohmann::json none = run_autograder(empty_root, kFixtures + "/correct");
  EXPECT_EQ(gradescope_schema_errors(none), "") << none.dump(1);
  EXPECT_EQ(none.value("score", -1.0), 0.0);
  EXPECT_TRUE(contains(none.value("output", ""), "could not grade this submission")) << none.dump(1);
}

TEST(GithubClassroomPackage, TheWorkflowReportsEachChecksPoints) {
  const std::string folder = fresh_folder("classroom");
  const fs::path repository = fs::path(folder) / "student_repository";
  fs::create_directories(repository);
  fs::copy(kFixtures + "/correct", repository, fs::copy_options::recursive);
  auto run = run_command(glint_command("grade package --github-classroom " + repository.string() + " " + kAssignment + " 2>&1"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* file : {".github/workflows/classroom.yml", ".github/classroom/grade.sh",
                           ".github/classroom/assignment/assignment.toml", ".github/classroom/assignment/reference.html",
                           ".github/classroom/glint/CMakeLists.txt", ".github/classroom/glint/scripts/setup.sh"})
    EXPECT_TRUE(fs::exists(repository / file)) << file;

  // The reporter reads the runner's result from <ID>_RESULTS, the step id in capitals.
  const std::string workflow = read_text(repository / ".github/workflows/classroom.yml");
  EXPECT_TRUE(contains(workflow, "uses: classroom-resources/autograding-grading-reporter@v1")) << workflow;
  EXPECT_TRUE(contains(workflow, "runners: glint")) << workflow;
  EXPECT_TRUE(contains(workflow, "id: glint\n        run: bash .github/classroom/grade.sh")) << workflow;
  EXPECT_TRUE(contains(workflow, "GLINT_RESULTS: \"${{ steps.glint.outputs.result }}\"")) << workflow;
  EXPECT_TRUE(contains(workflow, "checks: write")) << workflow;
  EXPECT_TRUE(contains(workflow, "- push")) << workflow;

  // The grading step as the workflow runs it, with this glint; GITHUB_OUTPUT gets `result`.
  auto grade_step = [&](const std::string& name) {
    const std::string output = folder + "/" + name + "_github_output";
    fs::remove(output);
    const auto step = run_command("cd " + quoted(repository.string()) + " && GITHUB_OUTPUT=" + quoted(output) +
                                  " GLINT_PROGRAM=" + quoted(std::string(GLINT_BINARY_DIR) + "/glint") +
                                  " bash .github/classroom/grade.sh 2>&1");
    EXPECT_EQ(step.exit_code, 0) << step.output;
    const std::string line = read_text(output);
    EXPECT_EQ(line.rfind("result=", 0), 0u) << line;
    const auto decoded = run_command("printf %s " + quoted(line.substr(7, line.find('\n') - 7)) + " | base64 -d");
    EXPECT_EQ(decoded.exit_code, 0);
    return nlohmann::json::parse(decoded.output);
  };
  auto check_runner_result = [](const nlohmann::json& result) {
    EXPECT_EQ(result.at("version"), 1);
    EXPECT_TRUE(result.at("max_score").is_number());
    const std::set<std::string> statuses = {"pass", "fail", "error"};
    EXPECT_TRUE(statuses.count(result.at("status").get<std::string>())) << result.at("status");
    for (const nlohmann::json& test : result.at("tests")) {
      EXPECT_TRUE(test.at("name").is_string());
      EXPECT_TRUE(statuses.count(test.at("status").get<std::string>())) << test.dump();
      EXPECT_TRUE(test.at("score").is_number());
      EXPECT_TRUE(test.at("message").is_string());
    }
  };
  const double most = glint::grade::load_assignment(kAssignment).max_score();
  const nlohmann::json full = grade_step("correct");
  check_runner_result(full);
  EXPECT_EQ(full.at("status"), "pass");
  EXPECT_EQ(full.at("max_score").get<double>(), most);
  double total = 0;
  for (const nlohmann::json& test : full.at("tests")) total += test.at("score").get<double>();
  EXPECT_EQ(total, most);

  // A push that breaks Task 2's fragment shader: its checks fail, the others keep their points.
  std::string page = read_text(repository / "w06.html");
  const size_t phong = page.find("id=\"phong.frag\"");
  ASSERT_NE(phong, std::string::npos);
  const size_t main_at = page.find("void main", phong);
  page.insert(main_at, "float broken = ;\n");
  write_text(repository / "w06.html", page);
  const nlohmann::json pushed = grade_step("broken");
  check_runner_result(pushed);
  EXPECT_EQ(pushed.at("status"), "fail");
  double task2 = 0, others = 0;
  for (const nlohmann::json& test : pushed.at("tests"))
    (contains(test.at("name"), "Task 2:") ? task2 : others) += test.at("score").get<double>();
  EXPECT_EQ(task2, 0.0) << pushed.dump(1).substr(0, 3000);
  EXPECT_EQ(others, most - glint::grade::load_assignment(kAssignment).tasks[1].max_score());
}

TEST(Package, BadRequestsAreUsageErrors) {
  const std::string folder = fresh_folder("bad");
  auto run = run_command(glint_command("grade package " + kAssignment + " 2>&1"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(contains(run.output, "--gradescope OUT.zip, --github-classroom DIR")) << run.output;
  // A reference outside the assignment's folder would be lost from the package.
  write_text(fs::path(folder) / "assignment.toml",
             "name = \"outside\"\n[references]\nflat = { vertex = \"" + kFixtures + "/timeout/flat.vert\", "
             "fragment = \"" + kFixtures + "/timeout/flat.frag\" }\n[[tasks]]\nid = \"t\"\nreference = \"flat\"\n"
             "[[tasks.checks]]\nname = \"image\"\nkind = \"image\"\n");
  run = run_command(glint_command("grade package --gradescope " + folder + "/x.zip " + folder + "/assignment.toml 2>&1"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(contains(run.output, "lies outside the assignment's folder")) << run.output;
  EXPECT_FALSE(fs::exists(folder + "/x.zip"));
  run = run_command(glint_command("grade package --gradescope " + folder + "/x.zip --source " + folder + " " +
                                  kAssignment + " 2>&1"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(contains(run.output, "is not glint's source folder")) << run.output;
  run = run_command(glint_command("grade merge 2>&1"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  run = run_command(glint_command("grade 2>&1"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_TRUE(contains(run.output, "give the assignment file and the submissions")) << run.output;
}
