// Instability that stays finite: an operation whose operand comes close to
// the value where its result blows up (a divisor near 0, the argument of
// inversesqrt or normalize near 0, the base of pow near 0 under a negative
// exponent) gives huge but finite results that saturate or darken the
// colour, and no NaN check sees them. The watch keeps, per instruction, how
// the operand and the result spread over the run's invocations, and judges
// closeness relative to that spread, so that a scene in metres and one in
// millimetres are judged alike. It also notes divisors that take both signs,
// as N·V and N·L do at silhouettes where interpolated normals face away.
// A quotient that grows smoothly (1 / (N·L · N·V) at grazing angles) never
// comes that close, so a division is also judged by its effect on the
// colour: where its divisor is small for its range, its quotient rises above
// the rest and the fragment's colour leaves [0, 1], it saturates or darkens.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"

namespace glint {

// What the watch reports for one instruction.
struct NearSingularReport {
  enum class Kind : uint8_t { NearSingular, DivisorSignChange };
  Kind kind = Kind::NearSingular;
  uint32_t pc = 0;
  uint64_t count = 0;         // invocations that came close (NearSingular) or had the rarer sign
  std::string message;        // one sentence with the smallest operand, the largest result and the range
  std::string example;        // the invocation where the operand came closest, with its values
  uint64_t example_tag = 0;
};

class NearSingularWatch {
 public:
  // The operand the watch follows, or -1 when `op` has none that matters.
  static int watched_operand(Op op);

  // One instruction's lanes after it ran: its sources' values (`sources[s]`
  // holds source s of every lane) and its result. `name` names a lane for
  // the example; it is called only when a lane comes closer than any before.
  template <class NameLane>
  void observe(uint32_t pc, const Instruction& instruction, const float (*sources)[kBatchLanes],
               const Scalar* result, LaneMask lanes, NameLane&& name);

  // After a batch: `off_range` are the lanes whose colour left [0, 1] (none
  // for a vertex Program), credited to the divisions each lane ran.
  void end_batch(LaneMask off_range);

  void merge(const NearSingularWatch& other);
  std::vector<NearSingularReport> reports() const;

 private:
  struct Statistics {
    Op op = Op::FloatDivide;
    std::array<uint64_t, 256> operand_binades{};  // |operand| by exponent field; 0 holds zeros and denormals
    std::array<float, 256> largest_result_by_binade{};  // the largest |result| for each operand binade
    float smallest_operand = std::numeric_limits<float>::infinity();  // by magnitude, nonzero
    float largest_operand = 0.0f;
    float lowest = std::numeric_limits<float>::infinity(), highest = -std::numeric_limits<float>::infinity();
    uint64_t positive = 0, negative = 0;
    std::string example;  // where the operand came closest to 0
    uint64_t example_tag = 0;
    std::string negative_example;  // the first negative operand
    uint64_t negative_example_tag = 0;
    bool name_negative = false;    // record() saw the first negative operand: name it
    // Divisions: the lanes of the current batch and their divisor's binade,
    // and per binade how many invocations ended with their colour off [0, 1].
    LaneMask batch_lanes = 0;
    std::array<uint8_t, kBatchLanes> batch_binade{};
    std::array<uint64_t, 256> off_range_by_binade{};
    std::string off_range_example;  // the first invocation whose colour left [0, 1] with a small divisor
    uint64_t off_range_example_tag = 0;
    float off_range_example_divisor = std::numeric_limits<float>::infinity();
  };
  bool record(Statistics& statistics, float operand, float value);

  // Examples named during the batch, waiting for its colours.
  struct Pending {
    uint32_t pc;
    int lane;
    float divisor;
    std::string text;
    uint64_t tag;
  };
  std::vector<Pending> pending_;
  std::map<uint32_t, Statistics> by_pc_;
};

// Exponent field of |x| (0 for zeros and denormals, 255 for Inf and NaN).
inline int binade_of(float x) { return static_cast<int>((std::bit_cast<uint32_t>(x) >> 23) & 0xffu); }

template <class NameLane>
void NearSingularWatch::observe(uint32_t pc, const Instruction& instruction, const float (*sources)[kBatchLanes],
                                const Scalar* result, LaneMask lanes, NameLane&& name) {
  const int operand = watched_operand(instruction.op);
  if (operand < 0 || lanes == 0) return;
  Statistics& statistics = by_pc_[pc];
  statistics.op = instruction.op;
  int closest = -1;
  for (LaneMask rest = lanes; rest != 0; rest &= rest - 1) {
    const int lane = std::countr_zero(rest);
    // pow(x, y) blows up as x nears 0 only when y < 0.
    if (instruction.op == Op::Pow && !(sources[1][lane] < 0.0f)) continue;
    if (record(statistics, sources[operand][lane], result[lane].f)) closest = lane;
    if (instruction.op == Op::FloatDivide) {
      statistics.batch_lanes |= LaneMask{1} << lane;
      statistics.batch_binade[lane] = static_cast<uint8_t>(binade_of(std::fabs(sources[operand][lane])));
    }
    if (statistics.name_negative) {
      statistics.name_negative = false;
      const auto named = name(lane);
      statistics.negative_example = named.text;
      statistics.negative_example_tag = named.tag;
    }
  }
  if (closest >= 0) {
    const auto named = name(closest);
    statistics.example = named.text;
    statistics.example_tag = named.tag;
  }
  // The example for the colour's verdict: the smallest divisor of the
  // batch, named now while its values are at hand; end_batch keeps it only
  // if that lane's colour leaves [0, 1].
  if (instruction.op == Op::FloatDivide) {
    int smallest = -1;
    for (LaneMask rest = lanes; rest != 0; rest &= rest - 1) {
      const int lane = std::countr_zero(rest);
      const float divisor = std::fabs(sources[operand][lane]);
      if (std::isfinite(divisor) && divisor > 0.0f && divisor < statistics.off_range_example_divisor &&
          (smallest < 0 || divisor < std::fabs(sources[operand][smallest])))
        smallest = lane;
    }
    if (smallest >= 0) {
      const auto named = name(smallest);
      pending_.push_back(Pending{pc, smallest, std::fabs(sources[operand][smallest]), named.text, named.tag});
    }
  }
}

}  // namespace glint
