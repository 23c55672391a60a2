// Reads dEQP's shader-library .test format (VK-GL-CTS gluShaderLibrary.cpp's
// grammar, summarized in shared/deqp-gles2/FORMAT.md) into cases.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint {

// Thrown for text the format does not allow; `what()` is "file:line: message".
class DeqpParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class DeqpExpect : uint8_t { Pass, CompileFail, LinkFail, CompileOrLinkFail, ValidationFail, BuildSuccessful };
const char* deqp_expect_name(DeqpExpect expect);

// One `input`, `uniform` or `output` row of a `values` block.
struct DeqpValue {
  enum class Kind : uint8_t { Input, Uniform, Output };
  Kind kind = Kind::Input;
  std::string type;   // GLSL spelling: "float", "ivec3", "mat2", "bvec4", …
  std::string name;   // may contain dots for struct members ("val.a")
  // One entry per `|`-separated element; each holds every scalar of the
  // element (column-major for matrices). Ints and bools are exact in a double.
  std::vector<std::vector<double>> elements;
  uint32_t line = 0;
};

struct DeqpCase {
  std::string name;        // as written after `case`
  std::string group_path;  // enclosing groups joined by '.', empty at file level
  std::string description;
  DeqpExpect expect = DeqpExpect::Pass;
  std::string version = "100";  // the `version` item, e.g. "100" or "100 es"
  std::vector<DeqpValue> values;
  bool has_both = false;
  std::string both_source;
  std::vector<std::string> vertex_sources, fragment_sources;
  uint32_t both_line = 0, vertex_line = 0, fragment_line = 0;  // where each source's text begins
  std::vector<std::string> requirements;  // e.g. "full_glsl_es_100_support", "limit GL_X > 4"
  uint32_t line = 0;

  // "group.sub.case", the dEQP test path below the file's own group.
  std::string full_name() const { return group_path.empty() ? name : group_path + "." + name; }
  bool has_requirement(const std::string& requirement) const;
};

struct DeqpFile {
  std::string path;
  std::vector<DeqpCase> cases;  // in file order, groups flattened into group_path
};

// `file_name` names the text in error messages.
DeqpFile parse_deqp_text(const std::string& text, const std::string& file_name);
// Reads and parses a file; throws DeqpParseError (also when it cannot be read).
DeqpFile parse_deqp_file(const std::string& path);

// Type facts the runner needs, from the type's spelling.
struct DeqpTypeInfo {
  bool known = false;
  char scalar = 'f';       // 'f', 'i', 'b' (or 'u' for uint types, which ES 1.00 lacks)
  int components = 1;      // total scalars
  int columns = 0;         // matrix columns, 0 for non-matrices
  int rows = 1;            // vector size or matrix rows
};
DeqpTypeInfo deqp_type_info(const std::string& type);
// The same-size float type: "ivec3" -> "vec3", "bool" -> "float".
std::string deqp_float_type(const std::string& type);

}  // namespace glint
