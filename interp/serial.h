// A number no other object of this process has had, for caches keyed by an
// object's address: a program or a geometry built where a freed one was has
// the same address, and must not be taken for it.
#pragma once

#include <atomic>
#include <cstdint>

namespace glint {

// A copy, a move or an assignment draws a new number, so the number names
// one object in one state: its owner is not changed once it has been used.
class Serial {
 public:
  Serial() : value_(next()) {}
  Serial(const Serial&) : value_(next()) {}
  Serial& operator=(const Serial&) {
    value_ = next();
    return *this;
  }
  uint64_t value() const { return value_; }

 private:
  static uint64_t next() {
    static std::atomic<uint64_t> last{0};
    return ++last;
  }
  uint64_t value_;
};

}  // namespace glint
