#include "tools/debug/value_history.h"

#include <cctype>

namespace glint {

namespace {

bool is_identifier_character(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

int ValueHistory::add(const Evaluation& value, size_t lane) {
  BoundValue kept;
  kept.type = value.type;
  kept.kinds = value.kinds;
  kept.lanes.push_back(value.lanes[lane]);
  if (static_cast<int>(lane) == value.marked_lane) kept.assigned = value.assigned;
  kept.name = "glint_value_" + std::to_string(values_.size() + 1);
  values_.push_back(std::move(kept));
  return size();
}

bool ValueHistory::bind(std::string& expression, std::vector<BoundValue>& bound, std::string& error) const {
  std::string rewritten;
  for (size_t i = 0; i < expression.size();) {
    if (expression[i] != '$') {
      rewritten += expression[i++];
      continue;
    }
    size_t end = i + 1;
    const bool relative = end < expression.size() && expression[end] == '$';
    if (relative) ++end;
    const size_t digits = end;
    while (end < expression.size() && std::isdigit(static_cast<unsigned char>(expression[end]))) ++end;
    const std::string spelled = expression.substr(i, end - i);
    if (end < expression.size() && is_identifier_character(expression[end])) {
      size_t word_end = end;
      while (word_end < expression.size() && is_identifier_character(expression[word_end])) ++word_end;
      error = "glint has no convenience variable '" + expression.substr(i, word_end - i) +
              "': $N, $ and $$ name values printed before.";
      return false;
    }
    if (end - digits > 6) {
      error = "History has not yet reached " + spelled + ".";
      return false;
    }
    const int count = end > digits ? std::stoi(expression.substr(digits, end - digits)) : -1;
    // $N is absolute; `$` is the last value, `$$` the one before, `$$N` N before the last.
    int number;
    if (!relative && count >= 0) {
      number = count;
    } else {
      number = size() - (relative ? (count >= 0 ? count : 1) : 0);
    }
    if (values_.empty()) {
      error = "The value history is empty: each 'print' puts its value in $1, $2, ….";
      return false;
    }
    if (number < 1 || number > size()) {
      error = "History has not yet reached " + spelled + ".";
      return false;
    }
    bool listed = false;
    for (const BoundValue& value : bound) listed = listed || value.name == values_[number - 1].name;
    if (!listed) bound.push_back(values_[number - 1]);
    rewritten += values_[number - 1].name;
    i = end;
  }
  expression = rewritten;
  return true;
}

}  // namespace glint
