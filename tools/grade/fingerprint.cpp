#include "tools/grade/fingerprint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace glint::grade {

namespace fs = std::filesystem;

uint64_t hash_bytes(uint64_t hash, const std::string& bytes) {
  for (char c : bytes) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash;
}

std::string hex_hash(uint64_t hash) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string read_file_bytes(const std::string& path, uint64_t offset) {
  // In one read of the size the file has (a character at a time took the
  // batch parent a tenth of its time), then whatever follows: files in
  // /proc have no size, and a file may grow while it is read.
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return {};
  std::streamoff size = 0;
  if (stream.seekg(0, std::ios::end)) size = stream.tellg();
  stream.clear();
  const std::streamoff start = static_cast<std::streamoff>(offset);
  if (!stream.seekg(start)) return {};
  std::string bytes(size > start ? static_cast<size_t>(size - start) : 0, '\0');
  stream.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(stream.gcount()));
  if (!stream) return bytes;
  std::ostringstream rest;
  rest << stream.rdbuf();
  return bytes + rest.str();
}

std::vector<std::pair<std::string, std::string>> assignment_fingerprints(const Assignment& assignment) {
  const fs::path folder = fs::absolute(assignment.path).parent_path();
  std::vector<std::pair<std::string, std::string>> files;
  for (const std::string& path : assignment_files(assignment)) {
    const fs::path absolute = fs::absolute(path).lexically_normal();
    const std::string relative = absolute.lexically_relative(folder).string();
    files.emplace_back(relative.empty() ? absolute.string() : relative,
                       hex_hash(hash_bytes(kHashSeed, read_file_bytes(absolute.string()))));
  }
  return files;
}

std::string program_fingerprint() {
  static const std::string fingerprint = hex_hash(hash_bytes(kHashSeed, read_file_bytes("/proc/self/exe")));
  return fingerprint;
}

}  // namespace glint::grade
