#include "tools/grade/zip_archive.h"

#include <limits>

#include <zlib.h>

namespace glint::grade {

namespace {

// 1980-01-01 00:00, the first day MS-DOS dates can say: no file's time leaks in.
constexpr uint16_t kDosTime = 0;
constexpr uint16_t kDosDate = (1 << 5) | 1;
// Bit 11: names are UTF-8.
constexpr uint16_t kUtf8Names = 0x0800;
constexpr uint16_t kVersionNeeded = 20;
// The upper byte 3: Unix, so unzip restores the mode in the external attributes.
constexpr uint16_t kVersionMadeBy = (3 << 8) | 20;

void put16(std::string& out, uint32_t value) {
  out += static_cast<char>(value & 0xff);
  out += static_cast<char>((value >> 8) & 0xff);
}

void put32(std::string& out, uint32_t value) {
  put16(out, value & 0xffff);
  put16(out, value >> 16);
}

// Raw deflate (no zlib header), as method 8 wants; empty when zlib fails.
std::string deflate_bytes(const std::string& bytes) {
  z_stream stream{};
  if (deflateInit2(&stream, Z_BEST_COMPRESSION, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return "";
  std::string out(deflateBound(&stream, static_cast<uLong>(bytes.size())), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  stream.avail_in = static_cast<uInt>(bytes.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return status == Z_STREAM_END ? out : "";
}

}  // namespace

// The fields a local header and a central directory entry share, from "version needed" to the name's length.
void ZipArchive::put_common_fields(std::string& out, const Entry& entry) {
  put16(out, kVersionNeeded);
  put16(out, kUtf8Names);
  put16(out, entry.method);
  put16(out, kDosTime);
  put16(out, kDosDate);
  put32(out, entry.crc);
  put32(out, entry.compressed_size);
  put32(out, entry.size);
  put16(out, static_cast<uint32_t>(entry.name.size()));
}

void ZipArchive::add(const std::string& name, const std::string& bytes, bool executable) {
  if (name.empty() || name.size() > 0xffff || name.front() == '/' || name.find('\\') != std::string::npos)
    throw std::runtime_error("'" + name + "' cannot name a file in a zip");
  if (bytes.size() >= std::numeric_limits<uint32_t>::max() || data_.size() >= std::numeric_limits<uint32_t>::max())
    throw std::runtime_error("'" + name + "' does not fit a zip without ZIP64 (4 GiB)");
  Entry entry;
  entry.name = name;
  entry.crc = static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
  entry.size = static_cast<uint32_t>(bytes.size());
  std::string deflated = deflate_bytes(bytes);
  const bool store = deflated.empty() || deflated.size() >= bytes.size();
  entry.method = store ? 0 : 8;
  const std::string& body = store ? bytes : deflated;
  entry.compressed_size = static_cast<uint32_t>(body.size());
  entry.mode = 0100000 | (executable ? 0755 : 0644);
  entry.offset = static_cast<uint32_t>(data_.size());
  put32(data_, 0x04034b50);
  put_common_fields(data_, entry);
  put16(data_, 0);  // extra field
  data_ += name;
  data_ += body;
  entries_.push_back(entry);
}

std::string ZipArchive::bytes() const {
  if (entries_.size() > 0xffff) throw std::runtime_error("a zip without ZIP64 holds at most 65535 files");
  std::string directory;
  for (const Entry& entry : entries_) {
    put32(directory, 0x02014b50);
    put16(directory, kVersionMadeBy);
    put_common_fields(directory, entry);
    put16(directory, 0);  // extra field
    put16(directory, 0);  // comment
    put16(directory, 0);  // disk
    put16(directory, 0);  // internal attributes
    put32(directory, entry.mode << 16);
    put32(directory, entry.offset);
    directory += entry.name;
  }
  std::string out = data_ + directory;
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<uint32_t>(entries_.size()));
  put16(out, static_cast<uint32_t>(entries_.size()));
  put32(out, static_cast<uint32_t>(directory.size()));
  put32(out, static_cast<uint32_t>(data_.size()));
  put16(out, 0);
  return out;
}

}  // namespace glint::grade
