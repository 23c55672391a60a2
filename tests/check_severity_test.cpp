// glint check's severities: an error only where the scene as given reaches
// undefined behaviour or a non-finite value, a warning for what only a
// stress case reaches, a note for a precision finding. Correct lecture code
// gets no errors under --stress.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/image.h"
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

namespace glint {
namespace {

// --precision-report's table of statements (issue: amplification per line,
// and the first line fp32 departs from fp64 at by more than N ulps) and its
// plot, on the Cook-Torrance that divides by N·V unguarded.
TEST(CheckPrecisionReport, EachLineGetsItsAmplificationAndTheFirstDepartureItsValues) {
  const std::string unguarded = page("tests/data/stability/cook_torrance_unguarded.html");
  const std::string plot = testing::TempDir() + "glint_precision_plot.png";
  std::remove(plot.c_str());
  const auto outcome = run_command(glint_command("check --json --stress --stress-size 64x64 --size 64x64 " + unguarded +
                                                 " --precision-plot " + plot) +
                                   " 2>/dev/null");
  const nlohmann::json root = nlohmann::json::parse(outcome.output, nullptr, false);
  ASSERT_TRUE(root.is_object() && root.contains("statements")) << outcome.output.substr(0, 2000);
  std::map<uint32_t, nlohmann::json> amplification;
  size_t departures = 0;
  for (const nlohmann::json& row : root["statements"]) {
    if (row["kind"] == "amplification") amplification[row["line"].get<uint32_t>()] = row;
    if (row["kind"] != "fp32-departure") continue;
    ++departures;
    const std::string example = row["example"];
    EXPECT_GT(row["count"].get<uint64_t>(), 0u);
    EXPECT_GT(row["measure"].get<double>(), 16.0) << "beyond the default 16 ulps";
    // Both values at full precision, the fp32 one with its bits.
    EXPECT_NE(example.find("gives fp32 "), std::string::npos) << example;
    EXPECT_NE(example.find("(0x"), std::string::npos) << example;
    EXPECT_NE(example.find(", fp64 "), std::string::npos) << example;
  }
  EXPECT_GT(departures, 0u);
  // `1.0 - VH` with VH = 1 + 1 ulp where the light is at the eye: every digit is lost.
  ASSERT_EQ(amplification.count(46), 1u);
  EXPECT_GT(amplification[46]["measure"].get<double>(), 1e7);
  EXPECT_EQ(amplification[46]["expression"], "1.0 - VH");
  EXPECT_NE(amplification[46]["command"].get<std::string>().find("--stress "), std::string::npos);
  // A product of well-scaled values amplifies nothing.
  ASSERT_EQ(amplification.count(43), 1u);
  EXPECT_LT(amplification[43]["measure"].get<double>(), 10.0);
  for (const nlohmann::json& finding : root["findings"])
    EXPECT_NE(finding["kind"], "amplification") << "the table's rows are not findings";
  int width = 0, height = 0;
  EXPECT_FALSE(read_png(plot, width, height).empty());
  EXPECT_EQ(width, 720);
  EXPECT_GT(height, 440) << "a point for the scene and every case, each labelled";
  std::remove(plot.c_str());
  // A higher threshold leaves fewer invocations departing.
  const auto strict = run_command(glint_command("check --json --precision-report --size 64x64 --ulps 100000 " + unguarded) +
                                  " 2>/dev/null");
  const nlohmann::json lenient = nlohmann::json::parse(strict.output, nullptr, false);
  ASSERT_TRUE(lenient.is_object());
  EXPECT_EQ(lenient["ulps_threshold"], 100000);
  for (const nlohmann::json& row : lenient["statements"])
    if (row["kind"] == "fp32-departure") EXPECT_GT(row["measure"].get<double>(), 100000.0);
  // The plot never replaces what the student gave.
  const std::string copy = testing::TempDir() + "glint_precision_page.html";
  std::filesystem::copy_file(unguarded, copy, std::filesystem::copy_options::overwrite_existing);
  const auto onto_input =
      run_command(glint_command("check --size 32x32 " + copy + " --precision-plot " + copy) + " 2>&1");
  EXPECT_EQ(onto_input.exit_code, 2) << onto_input.output;
  std::ifstream kept(copy);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}).substr(0, 15), "<!DOCTYPE html>");
  std::remove(copy.c_str());
  const auto without = run_command(glint_command("check --json --size 64x64 " + unguarded) + " 2>/dev/null");
  EXPECT_EQ(without.output.find("\"statements\""), std::string::npos) << "only --precision-report measures them";
}

}  // namespace
}  // namespace glint
