// The last few results made, by key, the most recently used first: for what
// is asked for again soon after (a vertex stage's numbering of a scene's
// geometry, a grading answer's frame, a shader's functions) without keeping
// every one ever made.
#pragma once

#include <cstddef>
#include <list>
#include <utility>

namespace glint {

template <class Key, class Value>
class KeptList {
 public:
  explicit KeptList(size_t capacity) : capacity_(capacity) {}

  // The value kept for `key`, now the most recently used; nullptr when none is.
  Value* find(const Key& key) {
    for (auto entry = entries_.begin(); entry != entries_.end(); ++entry)
      if (entry->first == key) {
        entries_.splice(entries_.begin(), entries_, entry);
        return &entries_.front().second;
      }
    return nullptr;
  }

  // Keeps `value` as the most recently used, dropping the least recently used past the capacity.
  Value& keep(Key key, Value value) {
    entries_.emplace_front(std::move(key), std::move(value));
    if (entries_.size() > capacity_) entries_.pop_back();
    return entries_.front().second;
  }

  // Drops the least recently used while more than one is kept and the
  // values' total `weight(value)` exceeds `budget`.
  template <class Weight>
  void trim(size_t budget, Weight weight) {
    size_t total = 0;
    for (const auto& entry : entries_) total += weight(entry.second);
    while (entries_.size() > 1 && total > budget) {
      total -= weight(entries_.back().second);
      entries_.pop_back();
    }
  }

 private:
  size_t capacity_;
  std::list<std::pair<Key, Value>> entries_;
};

}  // namespace glint
