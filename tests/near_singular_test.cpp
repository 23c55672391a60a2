// Finite instability: the near-singular watch on synthetic lanes, and
// glint check on a student's Cook-Torrance whose N.V divisor turns negative
// at silhouettes, against the instructor's, which guards it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "interp/near_singular.h"
#include "tests/glint_process.h"

namespace glint {
namespace {

struct NamedLane {
  std::string text;
  uint64_t tag = 0;
};

// Runs one division over lanes with these numerators and divisors; the
// lanes in `off_range` end the batch with their colour off [0, 1].
NearSingularWatch divide(const std::vector<float>& numerators, const std::vector<float>& divisors,
                         LaneMask off_range = 0) {
  NearSingularWatch watch;
  Instruction division;
  division.op = Op::FloatDivide;
  float sources[4][kBatchLanes] = {};
  Scalar result[kBatchLanes] = {};
  LaneMask lanes = 0;
  for (size_t lane = 0; lane < divisors.size(); ++lane) {
    sources[0][lane] = numerators[lane];
    sources[1][lane] = divisors[lane];
    result[lane].f = numerators[lane] / divisors[lane];
    lanes |= LaneMask{1} << lane;
  }
  watch.observe(7, division, sources, result, lanes, [](int lane) {
    return NamedLane{"lane " + std::to_string(lane), static_cast<uint64_t>(lane)};
  });
  watch.end_batch(off_range);
  return watch;
}

TEST(NearSingular, ADivisorFarBelowItsRangeWithAQuotientBeyondTheRestIsReported) {
  const NearSingularWatch watch = divide({1.0f, 1.0f, 1.0f, 0.8f}, {0.5f, 0.9f, 1.0f, 3e-7f});
  const std::vector<NearSingularReport> reports = watch.reports();
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].kind, NearSingularReport::Kind::NearSingular);
  EXPECT_EQ(reports[0].pc, 7u);
  EXPECT_EQ(reports[0].count, 1u);
  EXPECT_EQ(reports[0].example, "lane 3");
  // Nine significant digits, so that the values a student compares are the ones computed.
  char smallest[32], quotient[32];
  std::snprintf(smallest, sizeof smallest, "%.9g", 3e-7f);
  std::snprintf(quotient, sizeof quotient, "%.9g", 0.8f / 3e-7f);
  EXPECT_NE(reports[0].message.find(std::string("smallest |value| ") + smallest), std::string::npos) << reports[0].message;
  EXPECT_NE(reports[0].message.find(std::string("reaches ") + quotient + " there, against at most 2 elsewhere"),
            std::string::npos)
      << reports[0].message;
}

// exp(-x / tiny) style: the divisor is tiny, but so is what it divides, so
// nothing blows up; and a divisor spread over a few binades is ordinary.
TEST(NearSingular, TameQuotientsAndOrdinarySpreadsAreNot) {
  EXPECT_TRUE(divide({1.0f, 1.0f, 0.0f}, {0.5f, 1.0f, 3e-7f}).reports().empty());
  EXPECT_TRUE(divide({1.0f, 1.0f, 1.0f}, {1.0f, 400.0f, 1600.0f}).reports().empty()) << "1 / d^2 for d in 1..40";
  EXPECT_TRUE(divide({1.0f, 1.0f}, {1e-4f, 1.0f}).reports().empty()) << "max(dot(N, V), 1e-4) is a guard";
}

// 1 / (N.L * N.V) at grazing angles: the divisor is only 9 binades below
// its largest, but the quotient grows 100 times past the well-conditioned
// lanes' and the colour saturates there.
TEST(NearSingular, AQuotientThatGrowsSmoothlyIsJudgedByTheColour) {
  const std::vector<float> divisors = {4.0f, 3.0f, 2.5f, 0.01f, 0.02f};
  const LaneMask small_lanes = (LaneMask{1} << 3) | (LaneMask{1} << 4);
  const std::vector<NearSingularReport> reports = divide({0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, divisors, small_lanes).reports();
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].kind, NearSingularReport::Kind::NearSingular);
  EXPECT_EQ(reports[0].count, 2u);
  EXPECT_EQ(reports[0].example, "lane 3") << "the smallest divisor whose colour left [0, 1]";
  EXPECT_NE(reports[0].message.find("unstable where the divisor is small"), std::string::npos) << reports[0].message;
  EXPECT_NE(reports[0].message.find("the quotient grows to 50, against at most 0.2"), std::string::npos)
      << reports[0].message;

  EXPECT_TRUE(divide({0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, divisors).reports().empty()) << "the colour stayed in range";
  // A numerator that falls with the divisor (Cook-Torrance's G): the quotient does not rise.
  EXPECT_TRUE(divide({3.6f, 2.7f, 2.25f, 0.009f, 0.018f}, divisors, small_lanes).reports().empty());
}

TEST(NearSingular, ADivisorOfBothSignsIsReportedWithANegativeExample) {
  const std::vector<NearSingularReport> reports = divide({1.0f, 1.0f, 1.0f}, {0.5f, -0.25f, 1.0f}).reports();
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].kind, NearSingularReport::Kind::DivisorSignChange);
  EXPECT_EQ(reports[0].example, "lane 1");
  EXPECT_EQ(reports[0].count, 1u);
  EXPECT_NE(reports[0].message.find("from -0.25 to 1"), std::string::npos) << reports[0].message;
}

TEST(NearSingular, MergingTwoThreadsGivesTheWholeRunsVerdict) {
  NearSingularWatch positive = divide({1.0f}, {0.5f});
  const NearSingularWatch negative = divide({1.0f}, {-0.5f});
  EXPECT_TRUE(positive.reports().empty());
  positive.merge(negative);
  ASSERT_EQ(positive.reports().size(), 1u);
  EXPECT_EQ(positive.reports()[0].kind, NearSingularReport::Kind::DivisorSignChange);
}

nlohmann::json check_json(const std::string& page) {
  const testing_support::Outcome run = testing_support::run_command(
      testing_support::glint_command("check " + std::string(GLINT_SOURCE_DIR) + "/" + page + " --json 2>/dev/null"));
  const nlohmann::json parsed = nlohmann::json::parse(run.output, nullptr, false);
  EXPECT_TRUE(parsed.is_object()) << run.output;
  return parsed.is_object() ? parsed : nlohmann::json::object();
}

TEST(NearSingular, CheckReportsTheUnguardedDivisionAsAWarningAtItsLine) {
  const nlohmann::json report = check_json("tests/data/stability/cook_torrance_unguarded.html#phong.vert,cook_torrance.frag");
  bool found = false;
  for (const nlohmann::json& finding : report.value("findings", nlohmann::json::array())) {
    if (finding["kind"] != "divisor-sign-change") continue;
    found = true;
    EXPECT_EQ(finding["line"], 47) << "ds = D * F * G / ( 4.0 * NL * NV )";
    EXPECT_EQ(finding["severity"], "warning");
    EXPECT_NE(finding["message"].get<std::string>().find("changes sign"), std::string::npos);
  }
  EXPECT_TRUE(found) << report.dump(2);
}

TEST(NearSingular, TheInstructorsCookTorranceHasNoStabilityFinding) {
  for (const char* stress : {"", " --stress"}) {
    const nlohmann::json report =
        check_json("samples/assignments/w06/reference.html#phong.vert,cook_torrance.frag" + std::string(stress));
    for (const nlohmann::json& finding : report.value("findings", nlohmann::json::array()))
      EXPECT_TRUE(finding["kind"] != "divisor-sign-change" && finding["kind"] != "near-singular")
          << stress << ": " << finding.dump();
  }
}

// The student's specular term grows as 1 / (N.L * N.V) where a grazing view
// meets a bright lobe: reported at the division, with the case, the range,
// and the guard in the student's own operands.
TEST(NearSingular, StressReportsTheUnguardedDivisionAsUnstableAtGrazingAngles) {
  const nlohmann::json report =
      check_json("tests/data/stability/cook_torrance_unguarded.html#phong.vert,cook_torrance.frag --stress");
  bool found = false;
  for (const nlohmann::json& finding : report.value("findings", nlohmann::json::array())) {
    if (finding["kind"] != "near-singular" || finding["line"] != 47) continue;
    found = true;
    EXPECT_EQ(finding["severity"], "warning");
    EXPECT_EQ(finding["expression"], "D * F * G / ( 4.0 * NL * NV )");
    const std::string message = finding["message"];
    EXPECT_NE(message.find("at grazing angles"), std::string::npos) << message;
    EXPECT_NE(message.find("(range -"), std::string::npos) << message;
    const nlohmann::json cases = finding.value("cases", nlohmann::json::array());
    EXPECT_NE(std::find(cases.begin(), cases.end(), "grazing-view-lit"), cases.end()) << finding.dump();
    EXPECT_NE(finding["hint"].get<std::string>().find("max(4.0 * NL * NV, 1e-4)"), std::string::npos) << finding.dump();
  }
  EXPECT_TRUE(found) << report.dump(2);
}

}  // namespace
}  // namespace glint
