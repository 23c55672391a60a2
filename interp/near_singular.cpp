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
// The colour's verdict on a division: its divisor 6 binades (64 times)
// below the largest it took, its quotient 3 binades (8 times) above every
// quotient of the divisor's top two binades, and the colour off [0, 1] there. A quotient
// that its numerator tames (Cook-Torrance's G cancels N·V) does not rise.
constexpr int kSmallBinades = 6;
constexpr int kRiseBinades = 3;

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

void NearSingularWatch::end_batch(LaneMask off_range) {
  for (const Pending& pending : pending_) {
    if (((off_range >> pending.lane) & 1u) == 0) continue;
    Statistics& statistics = by_pc_[pending.pc];
    if (pending.divisor >= statistics.off_range_example_divisor) continue;
    statistics.off_range_example_divisor = pending.divisor;
    statistics.off_range_example = pending.text;
    statistics.off_range_example_tag = pending.tag;
  }
  pending_.clear();
  for (auto& [pc, statistics] : by_pc_) {
    for (LaneMask lanes = statistics.batch_lanes & off_range; lanes != 0; lanes &= lanes - 1)
      ++statistics.off_range_by_binade[statistics.batch_binade[std::countr_zero(lanes)]];
    statistics.batch_lanes = 0;
  }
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
      ours.off_range_by_binade[binade] += theirs.off_range_by_binade[binade];
    }
    if (theirs.off_range_example_divisor < ours.off_range_example_divisor) {
      ours.off_range_example_divisor = theirs.off_range_example_divisor;
      ours.off_range_example = theirs.off_range_example;
      ours.off_range_example_tag = theirs.off_range_example_tag;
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
    // The colour's verdict, for a division whose operand never came that
    // close: its small divisors' quotients against those of its two largest
    // binades of divisor, where the division is well conditioned.
    uint64_t small = 0, small_off_range = 0;
    float small_result = 0.0f, large_result = 0.0f;
    for (int binade = 1; binade < 255; ++binade) {
      if (binade < top - kSmallBinades) {
        small += statistics.operand_binades[binade];
        small_off_range += statistics.off_range_by_binade[binade];
        small_result = std::max(small_result, statistics.largest_result_by_binade[binade]);
      } else if (binade >= top - 1) {
        large_result = std::max(large_result, statistics.largest_result_by_binade[binade]);
      }
    }
    const bool saturates = statistics.op == Op::FloatDivide && small_off_range > 0 && small_result > 0.0f &&
                           small_result >= std::ldexp(large_result, kRiseBinades);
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
    } else if (saturates) {
      NearSingularReport report;
      report.pc = pc;
      report.count = small_off_range;
      report.message = "unstable where the divisor is small (at grazing angles, for a product of N·L and N·V): it "
                       "falls to " + number(statistics.smallest_operand) + " (range " + number(statistics.lowest) +
                       " to " + number(statistics.highest) + ") and the quotient grows to " + number(small_result) +
                       ", against at most " + number(large_result) + " where the divisor is near its largest; the " +
                       "colour leaves [0, 1] (saturates or darkens) at " + std::to_string(small_off_range) + " of the " +
                       std::to_string(small) + " invocations whose divisor is below 1/64 of its largest";
      report.example = statistics.off_range_example.empty() ? statistics.example : statistics.off_range_example;
      report.example_tag = statistics.off_range_example.empty() ? statistics.example_tag : statistics.off_range_example_tag;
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
