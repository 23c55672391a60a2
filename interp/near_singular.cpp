#include "interp/near_singular.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace glint {

namespace {

// An operand this many binades (factors of 2) below the largest the
// instruction saw is close to the singularity: 2^-17 is about 7.6e-6, so a
// guard such as max(dot(N, V), 1e-4) is not reported, while an unguarded
// product of two grazing cosines is.
constexpr int kCloseBinades = 15;
// And the result must blow up there: the close invocations' largest result
// is this many binades above the largest of all the others, so an operand
// whose result stays tame (exp(-x / tiny) is 0) is not reported.
constexpr int kBlowUpBinades = 10;

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

int highest_binade(const std::array<uint64_t, 256>& binades) {
  for (int binade = 254; binade >= 0; --binade)
    if (binades[binade] != 0) return binade;
  return -1;
}

const char* operand_name(Op op) {
  switch (op) {
    case Op::FloatDivide: return "divisor";
    case Op::InverseSqrt: return "argument of inversesqrt (a squared length, when normalize computes it)";
    case Op::Pow: return "base of pow (with a negative exponent)";
    default: return "operand";
  }
}

}  // namespace

int NearSingularWatch::watched_operand(Op op) {
  switch (op) {
    case Op::FloatDivide: return 1;
    case Op::InverseSqrt: return 0;
    case Op::Pow: return 0;
    default: return -1;
  }
}

bool NearSingularWatch::record(Statistics& statistics, float operand, float value) {
  if (!std::isfinite(operand) || !std::isfinite(value)) return false;  // the NaN and Inf checks see these
  const float magnitude = std::fabs(operand);
  ++statistics.operand_binades[binade_of(magnitude)];
  float& largest = statistics.largest_result_by_binade[binade_of(magnitude)];
  largest = std::max(largest, std::fabs(value));
  statistics.largest_operand = std::max(statistics.largest_operand, magnitude);
  statistics.lowest = std::min(statistics.lowest, operand);
  statistics.highest = std::max(statistics.highest, operand);
  if (operand > 0.0f) ++statistics.positive;
  if (operand < 0.0f && statistics.negative++ == 0) statistics.name_negative = true;
  if (magnitude == 0.0f || magnitude >= statistics.smallest_operand) return false;
  statistics.smallest_operand = magnitude;
  return true;
}

void NearSingularWatch::merge(const NearSingularWatch& other) {
  for (const auto& [pc, theirs] : other.by_pc_) {
    auto [it, inserted] = by_pc_.try_emplace(pc, theirs);
    if (inserted) continue;
    Statistics& ours = it->second;
    for (int binade = 0; binade < 256; ++binade) {
      ours.operand_binades[binade] += theirs.operand_binades[binade];
      ours.largest_result_by_binade[binade] =
          std::max(ours.largest_result_by_binade[binade], theirs.largest_result_by_binade[binade]);
    }
    if (ours.negative_example.empty()) {
      ours.negative_example = theirs.negative_example;
      ours.negative_example_tag = theirs.negative_example_tag;
    }
    if (theirs.smallest_operand < ours.smallest_operand) {
      ours.smallest_operand = theirs.smallest_operand;
      ours.example = theirs.example;
      ours.example_tag = theirs.example_tag;
    }
    ours.largest_operand = std::max(ours.largest_operand, theirs.largest_operand);
    ours.lowest = std::min(ours.lowest, theirs.lowest);
    ours.highest = std::max(ours.highest, theirs.highest);
    ours.positive += theirs.positive;
    ours.negative += theirs.negative;
  }
}

std::vector<NearSingularReport> NearSingularWatch::reports() const {
  std::vector<NearSingularReport> reports;
  for (const auto& [pc, statistics] : by_pc_) {
    const int top = highest_binade(statistics.operand_binades);
    if (top < 0) continue;
    // Exact zeros (binade 0) are the domain checks' (division by zero, normalize of 0).
    uint64_t close = 0;
    float close_result = 0.0f, other_result = 0.0f;
    for (int binade = 1; binade < 255; ++binade) {
      const bool is_close = binade < top - kCloseBinades;
      if (is_close) close += statistics.operand_binades[binade];
      float& largest = is_close ? close_result : other_result;
      largest = std::max(largest, statistics.largest_result_by_binade[binade]);
    }
    const bool blows_up = close_result > 0.0f && close_result >= std::ldexp(other_result, kBlowUpBinades);
    if (close > 0 && blows_up) {
      NearSingularReport report;
      report.pc = pc;
      report.count = close;
      report.message = std::string("the ") + operand_name(statistics.op) + " comes close to 0 for its range: " +
                       "smallest |value| " + number(statistics.smallest_operand) + " where it reaches " +
                       number(statistics.largest_operand) + ", and the result reaches " + number(close_result) +
                       " there, against at most " + number(other_result) +
                       " elsewhere (finite, but it saturates or darkens the colour)";
      report.example = statistics.example;
      report.example_tag = statistics.example_tag;
      reports.push_back(report);
    }
    if (statistics.op == Op::FloatDivide && statistics.positive > 0 && statistics.negative > 0) {
      NearSingularReport report;
      report.kind = NearSingularReport::Kind::DivisorSignChange;
      report.pc = pc;
      report.count = std::min(statistics.positive, statistics.negative);
      report.message = "the divisor changes sign across the scene (from " + number(statistics.lowest) + " to " +
                       number(statistics.highest) + "), so the quotient passes through infinity between them";
      report.example = statistics.negative_example;
      report.example_tag = statistics.negative_example_tag;
      reports.push_back(report);
    }
  }
  return reports;
}

}  // namespace glint
