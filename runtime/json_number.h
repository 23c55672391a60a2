// How glint's JSON writes a float: JSON has no NaN or infinity, so those are
// the strings "NaN", "Infinity" and "-Infinity", which JavaScript's Number()
// reads back as the values they name. Every JSON output spells them this way
// (trace, diff --first-divergence), so a reader tells NaN from +Inf and -Inf
// and from null, which means "not assigned" where a schema allows it.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace glint {

inline nlohmann::json float_json(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  return value;
}

}  // namespace glint
