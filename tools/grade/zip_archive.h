// A zip archive written in memory (PKWARE's APPNOTE: local headers, the
// central directory, its end record), each file deflated by zlib or stored
// when that is no smaller. Every entry carries the same fixed time, so the
// same files always give the same bytes.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint::grade {

class ZipArchive {
 public:
  // `name` uses '/' between folders; `executable` sets the Unix mode 0755 (else 0644).
  void add(const std::string& name, const std::string& bytes, bool executable = false);
  size_t size() const { return entries_.size(); }
  // The whole archive; throws std::runtime_error beyond what a zip without ZIP64 holds.
  std::string bytes() const;

 private:
  struct Entry {
    std::string name;
    uint32_t crc = 0;
    uint32_t size = 0, compressed_size = 0;
    uint16_t method = 0;
    uint32_t mode = 0;
    uint32_t offset = 0;
  };
  static void put_common_fields(std::string& out, const Entry& entry);
  std::vector<Entry> entries_;
  std::string data_;  // the local headers and file data, in order
};

}  // namespace glint::grade
