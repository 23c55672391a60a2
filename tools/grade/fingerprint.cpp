#include "tools/grade/fingerprint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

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

std::string read_file_bytes(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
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
