// glint check's severities: an error only where the scene as given reaches
// undefined behaviour or a non-finite value, a warning for what only a
// stress case reaches, a note for a precision finding. Correct lecture code
// gets no errors under --stress.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tests/glint_process.h"

namespace glint {
namespace {

using testing_support::glint_command;
using testing_support::run_command;

struct CheckRun {
  int exit_code = -1;
  nlohmann::json findings = nlohmann::json::array();
  std::string output;
};

CheckRun check(const std::string& arguments) {
  const auto outcome = run_command(glint_command("check --json " + arguments) + " 2>/dev/null");
  CheckRun run;
  run.exit_code = outcome.exit_code;
  run.output = outcome.output;
  const nlohmann::json root = nlohmann::json::parse(outcome.output, nullptr, false);
  if (root.is_object() && root.contains("findings")) run.findings = root["findings"];
  return run;
}

std::string page(const std::string& relative) { return std::string(GLINT_SOURCE_DIR) + "/" + relative; }

// The lecture's scene (its Task 1 hint), its Phong and the instructor's
// Cook-Torrance reach zero normals, denormal normals and pow(0, 5) only
// under stress cases: warnings, each naming its case, and no error.
TEST(CheckSeverity, CorrectLectureCodeHasNoErrorsUnderStress) {
  for (const std::string& scene : {std::string(), page("samples/assignments/w06/reference.html#phong.vert,phong_phong.frag"),
                                   page("samples/assignments/w06/reference.html#phong.vert,cook_torrance.frag")}) {
    const CheckRun run = check("--stress " + scene);
    ASSERT_TRUE(run.findings.is_array()) << run.output;
    size_t stress_findings = 0;
    for (const nlohmann::json& finding : run.findings) {
      EXPECT_NE(finding["severity"], "error") << (scene.empty() ? "lecture scene" : scene) << ": " << finding.dump();
      if (finding.contains("case")) ++stress_findings;
    }
    EXPECT_GT(stress_findings, 0u) << "the stress cases still reach the guarded operations: " << scene;
    EXPECT_EQ(run.exit_code, 0) << scene;
  }
}

// The same operation is an error when the scene as given reaches it.
TEST(CheckSeverity, UndefinedBehaviourInTheSceneAsGivenIsAnError) {
  const std::string data = page("tests/data/check/");
  const CheckRun run = check("--vertex " + data + "base.vert --fragment " + data + "normalize_zero.frag");
  bool found = false;
  for (const nlohmann::json& finding : run.findings) {
    if (finding["kind"] != "normalize-zero" || finding.contains("case")) continue;
    found = true;
    EXPECT_EQ(finding["severity"], "error") << finding.dump();
  }
  EXPECT_TRUE(found) << run.output;
  EXPECT_EQ(run.exit_code, 1);
}

// A precision finding is a note, and notes do not fail --strict.
TEST(CheckSeverity, PrecisionFindingsAreNotes) {
  const std::string data = page("tests/data/check/");
  const CheckRun run =
      check("--stress --stress-size 64x64 --size 32x32 --vertex " + data + "base.vert --fragment " + data + "cook_torrance.frag");
  size_t precision = 0;
  for (const nlohmann::json& finding : run.findings) {
    if (finding["kind"] != "precision-loss") continue;
    ++precision;
    EXPECT_EQ(finding["severity"], "note") << finding.dump();
    const std::string message = finding["message"];
    if (message.find("many ops") != std::string::npos) continue;
    EXPECT_NE(message.find("amplifies its inputs' error by "), std::string::npos) << message;
    EXPECT_NE(finding["example"].get<std::string>().find("(fp64: "), std::string::npos) << finding.dump();
  }
  EXPECT_GT(precision, 0u) << run.output;
  const auto text = run_command(glint_command("check -q --strict --stress --stress-size 64x64 --size 32x32 --vertex " +
                                              data + "base.vert --fragment " + data + "cook_torrance.frag") +
                                " 2>/dev/null");
  EXPECT_EQ(text.output.find("[precision-loss]"), std::string::npos) << "-q leaves notes out\n" << text.output;
}

}  // namespace
}  // namespace glint
