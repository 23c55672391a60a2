// gdb's value history: every value `print` shows becomes $1, $2, …, and a
// later expression may name one again: $N by its number, `$` the last,
// `$$` the one before it, `$$N` the one N before the last.
#pragma once

#include <string>
#include <vector>

#include "tools/debug/evaluate.h"

namespace glint {

class ValueHistory {
 public:
  // Keeps the value of lane `lane`; returns its number.
  int add(const Evaluation& value, size_t lane);
  int size() const { return static_cast<int>(values_.size()); }

  // Replaces each history reference in `expression` by a name bound to its
  // value in `bound`. False, with gdb's message in `error`, for a reference
  // the history does not reach or a `$name` glint does not have.
  bool bind(std::string& expression, std::vector<BoundValue>& bound, std::string& error) const;

 private:
  std::vector<BoundValue> values_;  // values_[N - 1] is $N
};

}  // namespace glint
