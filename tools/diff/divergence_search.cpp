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

DivergenceSearchResult search_first_divergence(size_t count, const ValueSource& first, const ValueSource& second,
                                               const DivergenceTolerance& tolerance, size_t linear_limit) {
  DivergenceSearchResult result;
  const auto agrees = [&](size_t candidate) -> std::optional<bool> {
    ++result.probes;
    const std::optional<std::vector<float>> ours = first(candidate);
    const std::optional<std::vector<float>> theirs = ours ? second(candidate) : std::nullopt;
    if (!ours || !theirs) {
      result.unavailable.push_back(candidate);
      return std::nullopt;
    }
    return values_agree(*ours, *theirs, std::min(ours->size(), theirs->size()), tolerance);
  };
  const size_t scanned = std::min(count, linear_limit);
  for (size_t candidate = 0; candidate < scanned; ++candidate) {
    const std::optional<bool> verdict = agrees(candidate);
    if (!verdict) continue;
    if (!*verdict) {
      result.first_divergent = static_cast<long>(candidate);
      return result;
    }
    result.last_agreeing = static_cast<long>(candidate);
  }
  if (scanned == count) return result;

  // The bisection over the rest; a candidate either side cannot give is
  // dropped from `live`, so the positions after it move down by one.
  result.exhaustive = false;
  std::vector<size_t> live;
  for (size_t candidate = scanned; candidate < count; ++candidate) live.push_back(candidate);
  const auto live_agrees = [&](size_t position) {
    const std::optional<bool> verdict = agrees(live[position]);
    if (!verdict) live.erase(live.begin() + static_cast<long>(position));
    return verdict;
  };
  std::optional<bool> last;
  while (!live.empty() && !(last = live_agrees(live.size() - 1))) {
  }
  if (live.empty() || *last) return result;
  long low = -1;                                   // known to agree (-1: the scanned part's last)
  long high = static_cast<long>(live.size()) - 1;  // known to disagree
  while (high - low > 1) {
    const long middle = low + (high - low) / 2;
    const std::optional<bool> verdict = live_agrees(static_cast<size_t>(middle));
    if (!verdict) --high;
    else if (*verdict) low = middle;
    else high = middle;
  }
  result.first_divergent = static_cast<long>(live[static_cast<size_t>(high)]);
  if (low >= 0) result.last_agreeing = static_cast<long>(live[static_cast<size_t>(low)]);
  return result;
}

}  // namespace glint
