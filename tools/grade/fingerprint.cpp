#include "tools/grade/fingerprint.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <elf.h>
#include <link.h>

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

std::string executable_build_id() {
  std::string id;
  // The first object dl_iterate_phdr reports is the executable itself.
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* found) -> int {
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const ElfW(Phdr)& segment = info->dlpi_phdr[i];
          if (segment.p_type != PT_NOTE) continue;
          // A note's name and description are padded to the segment's alignment (4, or 8 for GNU properties).
          const size_t align = segment.p_align == 8 ? 8 : 4;
          auto padded = [align](size_t size) { return (size + align - 1) / align * align; };
          const char* note = reinterpret_cast<const char*>(info->dlpi_addr + segment.p_vaddr);
          const char* const end = note + segment.p_memsz;
          while (note + sizeof(ElfW(Nhdr)) <= end) {
            const auto* header = reinterpret_cast<const ElfW(Nhdr)*>(note);
            const char* name = note + sizeof(ElfW(Nhdr));
            const char* description = name + padded(header->n_namesz);
            if (description + header->n_descsz > end) break;
            if (header->n_type == NT_GNU_BUILD_ID && header->n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
              static_cast<std::string*>(found)->assign(description, header->n_descsz);
              return 1;
            }
            note = description + padded(header->n_descsz);
          }
        }
        return 1;
      },
      &id);
  return id;
}

// The linker's build ID is a hash of the whole executable already, and is
// mapped: hashing the 11 MB file instead took a batch parent about 90 ms
// before its first child could start. A glint linked without one is hashed.
std::string program_fingerprint() {
  static const std::string fingerprint = [] {
    const std::string id = executable_build_id();
    return hex_hash(hash_bytes(kHashSeed, id.empty() ? read_file_bytes("/proc/self/exe") : "build-id:" + id));
  }();
  return fingerprint;
}

}  // namespace glint::grade
