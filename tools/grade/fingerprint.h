// Whether two things grading depends on are the same: FNV-1a hashes of
// their bytes, spelt as 16 hex digits. They file results and tell shards of
// one class apart from another's; they are no protection against tampering.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tools/grade/assignment.h"

namespace glint::grade {

constexpr uint64_t kHashSeed = 1469598103934665603ull;

uint64_t hash_bytes(uint64_t hash, const std::string& bytes);
std::string hex_hash(uint64_t hash);

// A file's bytes from byte `offset` on; empty when it cannot be read.
std::string read_file_bytes(const std::string& path, uint64_t offset = 0);

// Each file the assignment is made of (assignment_files), named relative to
// the assignment's folder, with the hash of its bytes: the same on every
// machine that holds the same files, wherever they are.
std::vector<std::pair<std::string, std::string>> assignment_fingerprints(const Assignment& assignment);

// The raw GNU build ID (NT_GNU_BUILD_ID) of this executable, read from its
// mapped notes; empty when it was linked without one.
std::string executable_build_id();

// The hash of this glint program: of its build ID, else of its bytes. A
// rebuilt glint grades again.
std::string program_fingerprint();

}  // namespace glint::grade
