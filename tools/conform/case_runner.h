// tools/conform/: glint conform, the dEQP GLES2 shader-library runner. May
// include tools/scene/ and below.
//
// Runs dEQP shader-library cases the way VK-GL-CTS glsShaderLibraryCase.cpp
// does: specialise the sources, build, draw one quad per value row, and
// check that every pixel came out white.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/conform/deqp_parser.h"
#include "frontend/frontend.h"

namespace glint {

// Thrown when a source names a ${PARAMETER} its variant does not define.
class DeqpTemplateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which program a test builds: a `both` source becomes the vertex shader
// (with a generated fragment shader) or the fragment shader (with a
// generated vertex shader); other cases give their own pair.
enum class ShaderVariant : uint8_t { Complete, Vertex, Fragment };

// The variants dEQP generates for a case: Vertex and Fragment for `both`, else Complete.
std::vector<ShaderVariant> case_variants(const DeqpCase& spec);
// "name", "name_vertex" or "name_fragment", below the case's groups.
std::string variant_test_name(const DeqpCase& spec, ShaderVariant variant);

// Replaces every ${NAME} by its value; throws DeqpTemplateError for an unknown name.
std::string substitute_template(const std::string& source,
                                const std::vector<std::pair<std::string, std::string>>& parameters);

// Builds the two shaders of one variant. `file_label` names them in diagnostics.
ShaderPair specialise_variant(const DeqpCase& spec, ShaderVariant variant, const std::string& file_label);

struct ConformOptions {
  int viewport_size = 16;             // dEQP draws up to 128×128; the check is per pixel, so a few suffice
  uint64_t step_budget = 2'000'000;   // per batch of lanes, so a runaway loop ends quickly
};

enum class CaseStatus : uint8_t { Pass, Fail, Skip };

struct CaseResult {
  std::string name;  // variant_test_name
  CaseStatus status = CaseStatus::Fail;
  std::string reason;  // one line; empty for a pass
};

// Builds and runs one variant; never throws (any exception fails the case).
CaseResult run_variant(const DeqpCase& spec, ShaderVariant variant, const std::string& file_label,
                       const ConformOptions& options);

// Every variant of a case, in dEQP's order.
std::vector<CaseResult> run_deqp_case(const DeqpCase& spec, const std::string& file_label,
                                      const ConformOptions& options);

struct FileResult {
  std::string file;   // label, e.g. "conversions.test"
  std::vector<CaseResult> cases;
  int passed = 0, failed = 0, skipped = 0;
};

// Parses and runs one file; a parse error becomes one failed entry named
// "(parse)". `filter` is a glob matched against "group.case" and
// "<file stem>.group.case"; empty runs every case.
FileResult run_deqp_file(const std::string& path, const std::string& filter, const ConformOptions& options);

// Glob with * and ? (and [...]), as fnmatch(3) without special slashes.
bool matches_glob(const std::string& name, const std::string& glob);

}  // namespace glint
