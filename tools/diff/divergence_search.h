// Finding where two computations of the same invocation part: a search
// over values in execution order, each of which both sides can produce
// (glint diff --first-divergence feeds it the interpreter and a GL driver).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace glint {

// Two floats agree when within `ulps` units in the last place, or within
// `relative` of the larger magnitude; NaN agrees with NaN only, and an
// infinity only with itself.
struct DivergenceTolerance {
  double relative = 1e-5;
  int ulps = 4;
};

bool floats_agree(float a, float b, const DivergenceTolerance& tolerance);
// The first `components` of both (false when either is shorter).
bool values_agree(const std::vector<float>& a, const std::vector<float>& b, size_t components,
                  const DivergenceTolerance& tolerance);

// A candidate's value from one side; nothing when it cannot be had (e.g.
// the driver will not compile the probe).
using ValueSource = std::function<std::optional<std::vector<float>>(size_t candidate)>;

struct DivergenceSearchResult {
  long first_divergent = -1;        // the candidate found; -1 when none disagrees
  long last_agreeing = -1;          // the available candidate right before it; -1 when none
  std::vector<size_t> unavailable;  // candidates a side could not give, left out of the search
  int probes = 0;                   // candidates evaluated
  // True when every candidate before the one found (or every candidate, when
  // none was found) was compared; false when the search went past the linear
  // limit and bisected the rest, which finds one place where agreement turns
  // into disagreement, not necessarily the first.
  bool exhaustive = true;
};

// Finds the first of candidates [0, count), in execution order, whose values
// disagree. Values can agree again after a divergence (a NaN that a later
// max() clears, a value that does not depend on the one that differs), so
// only a scan in order finds the first: the first `linear_limit` candidates
// are compared one by one. Past that, the rest is bisected (checking the last
// first), and the result says it is not exhaustive.
DivergenceSearchResult search_first_divergence(size_t count, const ValueSource& first, const ValueSource& second,
                                               const DivergenceTolerance& tolerance, size_t linear_limit);

}  // namespace glint
