#include "tools/diff/divergence_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace glint {

namespace {

// Distance in units in the last place, counting across zero.
int64_t ulp_distance(float a, float b) {
  const auto ordered = [](float value) {
    const int32_t bits = std::bit_cast<int32_t>(value);
    return bits < 0 ? -static_cast<int64_t>(bits & 0x7fffffff) : static_cast<int64_t>(bits);
  };
  const int64_t distance = ordered(a) - ordered(b);
  return distance < 0 ? -distance : distance;
}

}  // namespace

bool floats_agree(float a, float b, const DivergenceTolerance& tolerance) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (a == b) return true;
  if (std::isinf(a) || std::isinf(b)) return false;
  if (ulp_distance(a, b) <= tolerance.ulps) return true;
  const double larger = std::max(std::fabs(static_cast<double>(a)), std::fabs(static_cast<double>(b)));
  return std::fabs(static_cast<double>(a) - b) <= tolerance.relative * larger;
}

bool values_agree(const std::vector<float>& a, const std::vector<float>& b, size_t components,
                  const DivergenceTolerance& tolerance) {
  if (a.size() < components || b.size() < components) return false;
  for (size_t c = 0; c < components; ++c)
    if (!floats_agree(a[c], b[c], tolerance)) return false;
  return true;
}

BisectionResult bisect_first_divergence(size_t count, const ValueSource& first, const ValueSource& second,
                                        const DivergenceTolerance& tolerance) {
  BisectionResult result;
  std::vector<size_t> live(count);
  for (size_t i = 0; i < count; ++i) live[i] = i;
  // Agreement at live[position]; a candidate either side cannot give is
  // dropped from `live`, so the positions after it move down by one.
  const auto agrees = [&](size_t position) -> std::optional<bool> {
    const size_t candidate = live[position];
    ++result.probes;
    const std::optional<std::vector<float>> ours = first(candidate);
    const std::optional<std::vector<float>> theirs = ours ? second(candidate) : std::nullopt;
    if (!ours || !theirs) {
      result.unavailable.push_back(candidate);
      live.erase(live.begin() + static_cast<long>(position));
      return std::nullopt;
    }
    return values_agree(*ours, *theirs, std::min(ours->size(), theirs->size()), tolerance);
  };
  std::optional<bool> last;
  while (!live.empty() && !(last = agrees(live.size() - 1))) {
  }
  if (live.empty() || *last) return result;
  long low = -1;                                   // known to agree (-1: before the first)
  long high = static_cast<long>(live.size()) - 1;  // known to disagree
  while (high - low > 1) {
    const long middle = low + (high - low) / 2;
    const std::optional<bool> verdict = agrees(static_cast<size_t>(middle));
    if (!verdict) --high;
    else if (*verdict) low = middle;
    else high = middle;
  }
  result.first_divergent = static_cast<long>(live[static_cast<size_t>(high)]);
  result.last_agreeing = low >= 0 ? static_cast<long>(live[static_cast<size_t>(low)]) : -1;
  return result;
}

}  // namespace glint
