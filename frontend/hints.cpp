// Hints for the mistakes students make, written against glslang 12's own
// messages (captured by running it on the lecture's shaders):
//   'V' : undeclared identifier
//   'f' : no matching overloaded function found
//   '' :  syntax error, unexpected LEFT_BRACE, expecting RIGHT_PAREN
//   '' :  syntax error, unexpected VEC3, expecting COMMA or SEMICOLON
//   '' :  syntax error, unexpected end of file
//   'assign' :  l-value required "position" (can't modify shader input)
//   'assign' :  l-value required "light_position" (can't modify a uniform)
//   'float' : type requires declaration of default precision qualifier
//   '=' :  cannot convert from ' const int' to ' temp highp float'
//   '<byte>' : unexpected token   (a full-width space or other non-ASCII in code)
// glslang 12 never says "No precision specified for (float)" (that is
// ANGLE's wording, what a browser shows); both are matched.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"

namespace glint {

namespace {

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string trim_copy(const std::string& text) {
  size_t begin = text.find_first_not_of(" \t");
  size_t end = text.find_last_not_of(" \t");
  return begin == std::string::npos ? "" : text.substr(begin, end - begin + 1);
}

// A function definition found by scanning the (comment-free) text.
struct FunctionSpan {
  std::string name;
  std::string parameters;  // the text between the parentheses
  uint32_t name_line = 0;                  // student line of the name
  uint32_t first_line = 0, last_line = 0;  // student lines of the body's braces
};

// Byte offset to student line, for a text whose first line is `first_line`.
uint32_t line_of_offset(const std::string& text, size_t offset, uint32_t first_line) {
  return first_line + static_cast<uint32_t>(std::count(text.begin(), text.begin() + std::min(offset, text.size()), '\n'));
}

size_t offset_of_line(const std::string& text, uint32_t line, uint32_t first_line) {
  size_t at = 0;
  for (uint32_t current = first_line; current < line && at != std::string::npos; ++current) {
    at = text.find('\n', at);
    if (at != std::string::npos) {
      ++at;
    }
  }
  return at == std::string::npos ? text.size() : at;
}

std::vector<FunctionSpan> find_functions(const std::string& code, uint32_t first_line) {
  std::vector<FunctionSpan> functions;
  int depth = 0;
  size_t body_start = 0;
  FunctionSpan current;
  for (size_t i = 0; i < code.size(); ++i) {
    if (code[i] == '{') {
      if (depth == 0) {
        // The name is the identifier before the '(' matching the last ')'.
        size_t close = code.find_last_not_of(" \t\n", i == 0 ? 0 : i - 1);
        current = FunctionSpan{};
        if (close != std::string::npos && code[close] == ')') {
          int parens = 0;
          size_t open = close;
          for (size_t k = close + 1; k-- > 0;) {
            parens += code[k] == ')' ? 1 : code[k] == '(' ? -1 : 0;
            if (parens == 0) {
              open = k;
              break;
            }
          }
          size_t name_end = code.find_last_not_of(" \t\n", open == 0 ? 0 : open - 1);
          if (name_end != std::string::npos && is_identifier_char(code[name_end])) {
            size_t name_begin = name_end;
            while (name_begin > 0 && is_identifier_char(code[name_begin - 1])) {
              --name_begin;
            }
            current.name = code.substr(name_begin, name_end - name_begin + 1);
            current.name_line = line_of_offset(code, name_begin, first_line);
            current.parameters = code.substr(open + 1, close - open - 1);
          }
        }
        body_start = i;
      }
      ++depth;
    } else if (code[i] == '}' && depth > 0) {
      --depth;
      if (depth == 0 && !current.name.empty()) {
        current.first_line = line_of_offset(code, body_start, first_line);
        current.last_line = line_of_offset(code, i, first_line);
        functions.push_back(current);
      }
    }
  }
  return functions;
}

const FunctionSpan* enclosing_function(const std::vector<FunctionSpan>& functions, uint32_t line) {
  for (const FunctionSpan& function : functions) {
    if (line >= function.first_line && line <= function.last_line) {
      return &function;
    }
  }
  return nullptr;
}

// What three.js r92 declares for a ShaderMaterial, and where.
struct PreludeName {
  const char* name;
  const char* declaration;
  bool vertex, fragment;
};

constexpr PreludeName kPreludeNames[] = {
    {"modelMatrix", "uniform mat4 modelMatrix;", true, false},
    {"modelViewMatrix", "uniform mat4 modelViewMatrix;", true, false},
    {"projectionMatrix", "uniform mat4 projectionMatrix;", true, false},
    {"viewMatrix", "uniform mat4 viewMatrix;", true, true},
    {"normalMatrix", "uniform mat3 normalMatrix;", true, false},
    {"cameraPosition", "uniform vec3 cameraPosition;", true, true},
    {"position", "attribute vec3 position;", true, false},
    {"normal", "attribute vec3 normal;", true, false},
    {"uv", "attribute vec2 uv;", true, false},
    {"color", "attribute vec3 color;", true, false},
};

const PreludeName* find_prelude_name(const std::string& name) {
  for (const PreludeName& entry : kPreludeNames) {
    if (name == entry.name) {
      return &entry;
    }
  }
  return nullptr;
}

// Every identifier in the code, for "did you mean".
std::vector<std::string> identifiers_in(const std::string& code) {
  std::vector<std::string> names;
  for (size_t i = 0; i < code.size();) {
    if (is_identifier_char(code[i]) && !std::isdigit(static_cast<unsigned char>(code[i]))) {
      size_t begin = i;
      while (i < code.size() && is_identifier_char(code[i])) {
        ++i;
      }
      std::string name = code.substr(begin, i - begin);
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        names.push_back(name);
      }
    } else {
      ++i;
    }
  }
  return names;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t above = row[j];
      bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// A close spelling among the shader's own names, three.js's and GLSL's.
std::string similar_name(const std::string& name, const std::vector<std::string>& own_names, Stage stage) {
  static const char* const kBuiltins[] = {
      "gl_Position", "gl_PointSize", "gl_FragColor", "gl_FragCoord", "gl_FrontFacing", "gl_PointCoord",
      "normalize", "reflect", "dot", "cross", "length", "distance", "max", "min", "clamp", "mix", "pow",
      "texture2D", "smoothstep", "step", "sqrt", "inversesqrt", "abs", "floor", "ceil", "fract", "mod"};
  std::vector<std::string> candidates = own_names;
  for (const PreludeName& entry : kPreludeNames) {
    if (stage == Stage::Vertex ? entry.vertex : entry.fragment) {
      candidates.push_back(entry.name);
    }
  }
  candidates.insert(candidates.end(), std::begin(kBuiltins), std::end(kBuiltins));
  std::string best;
  size_t best_distance = name.size() <= 3 ? 1 : 2;
  // Only a differing case counts for very short names ("v" for "V").
  bool short_name = name.size() <= 2;
  for (const std::string& candidate : candidates) {
    if (candidate == name) {
      continue;
    }
    size_t distance = edit_distance(name, candidate);
    bool case_only = candidate.size() == name.size() && distance == 0;
    if (case_only || (!short_name && distance <= best_distance && distance > 0 && candidate.size() > 2)) {
      if (case_only) {
        return candidate;
      }
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string undeclared_hint(const std::string& name, const Diagnostic& diagnostic, const std::string& code,
                            const std::vector<FunctionSpan>& functions, Stage stage) {
  if (name == "gl_FragColor" && stage == Stage::Vertex) {
    return "gl_FragColor exists only in the fragment shader; a vertex shader writes gl_Position (and varyings)";
  }
  if (name == "gl_Position" && stage == Stage::Fragment) {
    return "gl_Position exists only in the vertex shader; a fragment shader writes gl_FragColor";
  }
  if (name == "texture") {
    return "GLSL ES 1.00 (WebGL 1) has no texture(); use texture2D(sampler, uv)";
  }
  if (const PreludeName* prelude = find_prelude_name(name)) {
    std::string where = std::string(prelude->declaration);
    if (name == "color" && stage == Stage::Vertex) {
      return "three.js declares 'attribute vec3 color;' only when the material has vertexColors: THREE.VertexColors "
             "(and never for a RawShaderMaterial)";
    }
    if (stage == Stage::Fragment && !prelude->fragment) {
      if (where.rfind("attribute", 0) == 0) {
        return "attributes exist only in the vertex shader: copy '" + name + "' into a varying there (e.g. varying " +
               where.substr(10, where.find(' ', 10) - 10) + " " + name + "_varying;) and read that here";
      }
      return "three.js declares '" + where + "' only in the vertex shader; declare it in the fragment shader too "
             "(three.js sets it for both)";
    }
    return "three.js declares '" + where + "' for a ShaderMaterial, not for a RawShaderMaterial: declare it yourself";
  }
  std::string similar = similar_name(name, identifiers_in(code), stage);
  if (!similar.empty()) {
    return "did you mean '" + similar + "'? (names are case-sensitive)";
  }
  std::string hint;
  const FunctionSpan* function = enclosing_function(functions, diagnostic.line);
  // The lecture's vectors are single capitals (C, L, N, R, V); V is the view direction.
  bool has_point_position = code.find("point_position") != std::string::npos;
  std::string example = name == "V" ? (has_point_position ? "vec3 V = normalize( -point_position.xyz );"
                                                          : "vec3 V = normalize( -P.xyz ); with P the view-space position")
                        : name.size() == 1 && std::isupper(static_cast<unsigned char>(name[0])) ? "vec3 " + name + " = ...;"
                                                                                                 : "float " + name + " = ...;";
  if (function != nullptr) {
    hint = "'" + name + "' is used in " + function->name + " but never declared: declare it as a parameter or a local, e.g. " +
           example;
    if (name == "V" && function->name != "main") {
      hint += " (or pass it in: " + function->name + "( ..., vec3 V ))";
    }
  } else {
    hint = "'" + name + "' is never declared: declare it before this line, e.g. " + example;
  }
  return hint;
}

// The definition of function `name`, if the student wrote one.
const FunctionSpan* find_function(const std::vector<FunctionSpan>& functions, const std::string& name) {
  for (const FunctionSpan& function : functions) {
    if (function.name == name) {
      return &function;
    }
  }
  return nullptr;
}

bool is_builtin_function(const std::string& name) {
  static const char* const kNames[] = {"radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan", "pow",
                                       "exp", "log", "exp2", "log2", "sqrt", "inversesqrt", "abs", "sign", "floor",
                                       "ceil", "fract", "mod", "min", "max", "clamp", "mix", "step", "smoothstep",
                                       "length", "distance", "dot", "cross", "normalize", "faceforward", "reflect",
                                       "refract", "matrixCompMult", "lessThan", "lessThanEqual", "greaterThan",
                                       "greaterThanEqual", "equal", "notEqual", "any", "all", "not", "texture2D",
                                       "textureCube", "vec2", "vec3", "vec4", "mat2", "mat3", "mat4"};
  return std::find_if(std::begin(kNames), std::end(kNames), [&](const char* n) { return name == n; }) != std::end(kNames);
}

// An integer literal such as `2` (not `2.0`, not part of a name).
bool has_integer_literal(const std::string& code_line) {
  for (size_t i = 0; i < code_line.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(code_line[i])) && (i == 0 || (!is_identifier_char(code_line[i - 1]) && code_line[i - 1] != '.'))) {
      size_t end = i;
      while (end < code_line.size() && std::isdigit(static_cast<unsigned char>(code_line[end]))) {
        ++end;
      }
      if (end >= code_line.size() || (code_line[end] != '.' && code_line[end] != 'e' && code_line[end] != 'E' && !is_identifier_char(code_line[end]))) {
        return true;
      }
      i = end;
    }
  }
  return false;
}

std::string quoted_name(const std::string& message) {
  if (message.size() > 2 && message[0] == '\'') {
    size_t close = message.find('\'', 1);
    if (close != std::string::npos) {
      return message.substr(1, close - 1);
    }
  }
  return "";
}

std::string unexpected_token(const std::string& message) {
  size_t at = message.find("unexpected ");
  if (at == std::string::npos) {
    return "";
  }
  size_t end = message.find(',', at);
  return message.substr(at + 11, end == std::string::npos ? std::string::npos : end - at - 11);
}

struct Bracket {
  char kind;
  size_t offset;
};

// The brackets still open at `end` (a byte offset in the comment-free text).
std::vector<Bracket> open_brackets(const std::string& code, size_t end) {
  std::vector<Bracket> stack;
  for (size_t i = 0; i < end && i < code.size(); ++i) {
    char c = code[i];
    if (c == '(' || c == '{' || c == '[') {
      stack.push_back({c, i});
    } else if (c == ')' || c == '}' || c == ']') {
      char open = c == ')' ? '(' : c == '}' ? '{' : '[';
      // A '}' also closes any '(' left open inside its block.
      while (!stack.empty() && stack.back().kind != open && open == '{') {
        stack.pop_back();
      }
      if (!stack.empty() && stack.back().kind == open) {
        stack.pop_back();
      }
    }
  }
  return stack;
}

// Point `diagnostic` just past the last character of `line`, where a missing ')' or ';' belongs.
void point_after_line_end(Diagnostic& diagnostic, const ShaderSource& source, const ShaderSource& code, uint32_t line) {
  diagnostic.line = line;
  diagnostic.source_line = student_line_text(source, line);
  std::string code_line = student_line_text(code, line);
  size_t last = code_line.find_last_not_of(" \t");
  diagnostic.column = last == std::string::npos ? 1 : column_of_byte(diagnostic.source_line, last + 1);
}

// U+FF01..U+FF5E are full-width copies of ASCII '!'..'~'.
std::string ascii_twin(const std::string& character) {
  if (character.size() != 3 || static_cast<unsigned char>(character[0]) != 0xEF) {
    return "";
  }
  uint32_t code_point = ((static_cast<unsigned char>(character[0]) & 0x0Fu) << 12) |
                        ((static_cast<unsigned char>(character[1]) & 0x3Fu) << 6) |
                        (static_cast<unsigned char>(character[2]) & 0x3Fu);
  if (code_point < 0xFF01 || code_point > 0xFF5E) {
    return "";
  }
  return std::string(1, static_cast<char>(code_point - 0xFF01 + '!'));
}

std::string describe_non_ascii(const std::string& character) {
  if (character == "\xE3\x80\x80") {
    return "a full-width space (U+3000)";
  }
  if (!ascii_twin(character).empty()) {
    return "the full-width '" + character + "'";
  }
  return "the non-ASCII character '" + character + "'";
}

void hint_syntax_error(Diagnostic& diagnostic, const ShaderSource& source, const ShaderSource& code) {
  const std::string& message = diagnostic.message;
  std::string unexpected = unexpected_token(message);
  size_t error_offset = offset_of_line(code.text, diagnostic.line, source.first_line);
  std::string error_code_line = student_line_text(code, diagnostic.line);
  size_t column_byte = byte_of_column(error_code_line, diagnostic.column == 0 ? 1 : diagnostic.column);
  if (diagnostic.line == source.first_line) {
    column_byte = column_byte >= source.first_column - 1 ? column_byte - (source.first_column - 1) : 0;
  }
  size_t at = diagnostic.column == 0 ? error_offset : error_offset + column_byte;

  if (unexpected == "end of file") {
    std::vector<Bracket> open = open_brackets(code.text, code.text.size());
    if (!open.empty()) {
      const Bracket& bracket = open.front().kind == '{' ? open.front() : open.back();
      uint32_t line = line_of_offset(code.text, bracket.offset, source.first_line);
      char closer = bracket.kind == '{' ? '}' : bracket.kind == '(' ? ')' : ']';
      diagnostic.hint = std::string("the '") + bracket.kind + "' on line " + std::to_string(line) +
                        " is never closed: add '" + closer + "'";
    } else {
      diagnostic.hint = "the shader ends in the middle of a declaration or statement";
    }
    return;
  }
  if (message.find("expecting ')'") != std::string::npos || message.find("or ')'") != std::string::npos) {
    std::vector<Bracket> open = open_brackets(code.text, at);
    if (!open.empty() && open.back().kind == '(') {
      uint32_t line = line_of_offset(code.text, open.back().offset, source.first_line);
      if (line != diagnostic.line) {
        // glslang stops at the next line's '{'; the mistake is the line before.
        point_after_line_end(diagnostic, source, code, line);
        std::string paren_line = trim_copy(student_line_text(code, line));
        diagnostic.hint = "the '(' here is never closed: add ')'" +
                          (paren_line.empty() ? std::string() : " (e.g. `" + paren_line + ")`)");
      } else {
        size_t line_start = offset_of_line(code.text, line, source.first_line);
        std::string line_text = student_line_text(source, line);
        size_t paren_byte = open.back().offset - line_start + (line == source.first_line ? source.first_column - 1 : 0);
        diagnostic.hint = "the '(' at column " + std::to_string(column_of_byte(line_text, paren_byte)) +
                          " is never closed: add ')' before " + unexpected;
      }
      return;
    }
  }
  if (message.find("expecting ',' or ';'") != std::string::npos || message.find("expecting ';'") != std::string::npos ||
      message.find("or ';'") != std::string::npos) {
    // glslang notices a missing ';' at the next token, often on the next line.
    std::string before = error_code_line.substr(0, std::min(column_byte, error_code_line.size()));
    if (before.find_first_not_of(" \t") == std::string::npos) {
      for (uint32_t line = diagnostic.line; line-- > source.first_line;) {
        if (student_line_text(code, line).find_first_not_of(" \t") != std::string::npos) {
          point_after_line_end(diagnostic, source, code, line);
          break;
        }
      }
      diagnostic.hint = "add ';' at the end of this line";
    } else {
      diagnostic.hint = "add ';' before " + unexpected;
    }
    return;
  }
  if (unexpected == "'}'") {
    std::vector<Bracket> open = open_brackets(code.text, at);
    if (open.empty()) {
      diagnostic.hint = "this '}' has no matching '{': remove it";
    }
  }
}

// Where the type of `name` is written in `code` ("uniform vec3 light_position"), or "".
std::string declared_type(const std::string& code, const std::string& name) {
  if (const PreludeName* prelude = find_prelude_name(name)) {
    std::string declaration = prelude->declaration;
    size_t space = declaration.find(' ');
    return declaration.substr(space + 1, declaration.find(' ', space + 1) - space - 1);
  }
  for (size_t at = code.find(name); at != std::string::npos; at = code.find(name, at + 1)) {
    size_t end = at + name.size();
    if ((at > 0 && is_identifier_char(code[at - 1])) || (end < code.size() && is_identifier_char(code[end]))) {
      continue;
    }
    size_t type_end = code.find_last_not_of(" \t\n", at == 0 ? 0 : at - 1);
    if (type_end == std::string::npos || !is_identifier_char(code[type_end])) {
      continue;
    }
    size_t type_begin = type_end;
    while (type_begin > 0 && is_identifier_char(code[type_begin - 1])) {
      --type_begin;
    }
    std::string type = code.substr(type_begin, type_end - type_begin + 1);
    if (type.find("vec") != std::string::npos || type.find("mat") != std::string::npos || type == "float" ||
        type == "int" || type == "bool") {
      return type;
    }
  }
  return "";
}

void hint_read_only(Diagnostic& diagnostic, const std::string& code, Stage stage) {
  const std::string& message = diagnostic.message;
  size_t open = message.find('"');
  size_t close = open == std::string::npos ? open : message.find('"', open + 1);
  if (close == std::string::npos) {
    return;
  }
  std::string name = message.substr(open + 1, close - open - 1);
  std::string type = declared_type(code, name);
  std::string copy = "copy it into a local and change that, e.g. " + (type.empty() ? std::string("vec3") : type) +
                     " my_" + name + " = " + name + ";";
  if (message.find("can't modify a uniform") != std::string::npos) {
    diagnostic.hint = "'" + name + "' is a uniform: JavaScript sets it and the shader may only read it; " + copy;
  } else if (message.find("can't modify shader input") != std::string::npos) {
    diagnostic.hint = stage == Stage::Vertex
                          ? "'" + name + "' is an attribute (a per-vertex input) and is read-only; " + copy
                          : "'" + name + "' is a varying: the fragment shader may only read it; " + copy;
  } else if (message.find("can't modify a const") != std::string::npos) {
    diagnostic.hint = "'" + name + "' is const; drop 'const' from its declaration or " + copy;
  }
}

// "vec3( 1.0, 2.0 )": point at the constructor and say how many values it takes.
void hint_constructor(Diagnostic& diagnostic, const std::string& code_line) {
  static const std::pair<const char*, int> kSizes[] = {{"vec2", 2}, {"vec3", 3}, {"vec4", 4}, {"ivec2", 2}, {"ivec3", 3},
                                                       {"ivec4", 4}, {"bvec2", 2}, {"bvec3", 3}, {"bvec4", 4},
                                                       {"mat2", 4}, {"mat3", 9}, {"mat4", 16}};
  for (const auto& [type, size] : kSizes) {
    for (size_t at = code_line.find(type); at != std::string::npos; at = code_line.find(type, at + 1)) {
      size_t after = code_line.find_first_not_of(" \t", at + std::string(type).size());
      if ((at > 0 && is_identifier_char(code_line[at - 1])) || after == std::string::npos || code_line[after] != '(') {
        continue;
      }
      diagnostic.column = column_of_byte(diagnostic.source_line, at);
      static const char* const kExamples[] = {"", "", "( 1.0, 0.0 )", "( v.xy, 1.0 )", "( v.xyz, 1.0 )"};
      diagnostic.hint = size > 4 ? std::string(type) + "(...) takes one value (for the diagonal), a matrix, or exactly " +
                                       std::to_string(size) + " components in all"
                                 : std::string(type) + "(...) takes one value (for every component) or exactly " +
                                       std::to_string(size) + " components in all, e.g. " + type + kExamples[size];
      return;
    }
  }
}

// "v.xyzw" on a vec3: name the components it has.
void hint_swizzle(Diagnostic& diagnostic, const std::string& code_line, const std::string& code, const std::string& swizzle) {
  size_t dot = code_line.find("." + swizzle);
  if (dot == std::string::npos || dot == 0) {
    return;
  }
  size_t name_end = dot;
  size_t name_begin = name_end;
  while (name_begin > 0 && is_identifier_char(code_line[name_begin - 1])) {
    --name_begin;
  }
  std::string name = code_line.substr(name_begin, name_end - name_begin);
  std::string type = declared_type(code, name);
  static const char* const kComponents[] = {"", "", "x, y", "x, y, z", "x, y, z, w"};
  if (type.size() >= 4 && type.compare(type.size() - 4, 3, "vec") == 0 && type.back() >= '2' && type.back() <= '4') {
    int size = type.back() - '0';
    diagnostic.hint = "'" + name + "' is a " + type + ": it has only the components " + kComponents[size] +
                      " (or the same count of r, g, b, a / s, t, p, q)";
  } else if (!type.empty()) {
    diagnostic.hint = "'" + name + "' is a " + type + ", which has no component '" + swizzle + "'";
  }
}

}  // namespace

void add_hints(std::vector<Diagnostic>& diagnostics, const ShaderSource& source, Stage stage) {
  ShaderSource code = source;
  code.text = blank_comments(source.text);
  std::vector<FunctionSpan> functions = find_functions(code.text, source.first_line);

  // An undeclared name (or an unknown function) makes glslang report every
  // expression around it as well; only the first message on the line says
  // what is wrong.
  std::vector<uint32_t> undeclared_lines;
  std::vector<Diagnostic> kept;
  for (Diagnostic& diagnostic : diagnostics) {
    bool cascaded = diagnostic.severity == Diagnostic::Severity::Error && diagnostic.line != 0 &&
                    std::find(undeclared_lines.begin(), undeclared_lines.end(), diagnostic.line) != undeclared_lines.end() &&
                    (diagnostic.message.find("no matching overloaded function") != std::string::npos ||
                     diagnostic.message.find("wrong operand types") != std::string::npos ||
                     diagnostic.message.find("cannot convert") != std::string::npos);
    if (cascaded) {
      continue;
    }
    if (diagnostic.message.find("undeclared identifier") != std::string::npos ||
        diagnostic.message.find("no matching overloaded function") != std::string::npos ||
        diagnostic.message.find("for construction") != std::string::npos ||
        diagnostic.message.find("too many arguments") != std::string::npos ||
        diagnostic.message.find("swizzle selection out of range") != std::string::npos) {
      undeclared_lines.push_back(diagnostic.line);
    }
    kept.push_back(std::move(diagnostic));
  }
  diagnostics = std::move(kept);

  for (Diagnostic& diagnostic : diagnostics) {
    if (!diagnostic.hint.empty() || diagnostic.line == 0) {
      if (diagnostic.line == 0 && diagnostic.message.find("#version") != std::string::npos) {
        diagnostic.hint = "'#version 300 es' must be the very first line of the shader; three.js r92 (WebGL 1) "
                          "uses GLSL ES 1.00, which needs no #version";
      } else if (diagnostic.line == 0 && diagnostic.message.find("Missing entry point") != std::string::npos) {
        diagnostic.hint = "every shader needs a 'void main()'";
        for (const FunctionSpan& function : functions) {
          if (function.name != "main" && edit_distance(function.name, "main") <= 2) {
            diagnostic.hint += ": did you mean 'main' where you wrote '" + function.name + "' (line " +
                               std::to_string(function.name_line) + ")?";
            break;
          }
        }
      }
      continue;
    }
    const std::string& message = diagnostic.message;
    std::string name = quoted_name(message);
    std::string code_line = student_line_text(code, diagnostic.line);
    if (message.find("undeclared identifier") != std::string::npos && !name.empty()) {
      diagnostic.hint = undeclared_hint(name, diagnostic, code.text, functions, stage);
    } else if (message.find("syntax error") != std::string::npos) {
      hint_syntax_error(diagnostic, source, code);
    } else if (message.find("l-value required") != std::string::npos) {
      hint_read_only(diagnostic, code.text, stage);
    } else if (message.find("default precision qualifier") != std::string::npos ||
               message.find("No precision specified") != std::string::npos) {
      diagnostic.hint = name == "int" ? "add 'precision mediump int;' at the top of the shader"
                                      : "a RawShaderMaterial gets no prelude, so a fragment shader must choose its float "
                                        "precision: add 'precision mediump float;' at the top";
    } else if (message.find("non-ASCII character") != std::string::npos) {
      std::string line = diagnostic.source_line;
      size_t at = diagnostic.column == 0 ? std::string::npos : byte_of_column(line, diagnostic.column);
      if (at < line.size()) {
        size_t end = at + 1;
        while (end < line.size() && (static_cast<unsigned char>(line[end]) & 0xC0) == 0x80) {
          ++end;
        }
        std::string character = line.substr(at, end - at);
        diagnostic.message = "unexpected character: " + describe_non_ascii(character) + " in code";
        std::string twin = ascii_twin(character);
        diagnostic.hint = character == "\xE3\x80\x80" ? "replace it with an ordinary space (only comments may hold Japanese text)"
                          : !twin.empty() ? "type the ASCII '" + twin + "' instead (the IME was in full-width mode)"
                                          : "only comments may hold non-ASCII text: rewrite it with ASCII characters";
      }
    } else if (message.find("no matching overloaded function") != std::string::npos && !name.empty()) {
      const FunctionSpan* definition = find_function(functions, name);
      if (definition != nullptr && definition->name_line > diagnostic.line) {
        diagnostic.hint = "'" + name + "' is defined below (line " + std::to_string(definition->name_line) +
                          "); GLSL needs a function declared before its call: move it above, or add a prototype "
                          "before this line";
      } else if (definition != nullptr) {
        diagnostic.hint = "'" + name + "' takes (" + trim_copy(definition->parameters) +
                          "): check the number and types of the arguments";
      } else if (is_builtin_function(name)) {
        diagnostic.hint = has_integer_literal(code_line)
                              ? "GLSL ES never converts int to float: write 2.0 rather than 2 in the arguments"
                              : "the arguments do not fit any form of " + name + "(): check their types and count";
      } else {
        std::string similar = similar_name(name, identifiers_in(code.text), stage);
        diagnostic.hint = "there is no function '" + name + "'" +
                          (similar.empty() ? std::string(": define it above its first use") : "; did you mean '" + similar + "'?");
      }
    } else if ((message.find("cannot convert from 'const int'") != std::string::npos ||
                (message.find("wrong operand types") != std::string::npos && message.find("const int") != std::string::npos)) &&
               message.find("float") != std::string::npos) {
      diagnostic.hint = "GLSL ES never converts int to float: write the number with a decimal point (1.0, not 1)";
    } else if (message.find("cannot convert from") != std::string::npos &&
               message.find("gl_FragColor") != std::string::npos) {
      diagnostic.hint = "gl_FragColor is a vec4: add the alpha, e.g. gl_FragColor = vec4( color, 1.0 );";
    } else if (message.find("redefinition") != std::string::npos && !name.empty()) {
      const PreludeName* prelude = find_prelude_name(name);
      bool prelude_has_it = prelude != nullptr && (stage == Stage::Vertex ? prelude->vertex : prelude->fragment) &&
                            (name != "color" || diagnostic.line > 0);
      diagnostic.hint = prelude_has_it ? "three.js already declares '" + std::string(prelude->declaration) +
                                             "' for a ShaderMaterial: delete this line (only a RawShaderMaterial needs it)"
                                       : "'" + name + "' is already declared here: use another name or drop one declaration";
    } else if (message.find("for construction") != std::string::npos || message.find("too many arguments") != std::string::npos) {
      hint_constructor(diagnostic, code_line);
    } else if (message.find("swizzle selection out of range") != std::string::npos && !name.empty()) {
      hint_swizzle(diagnostic, code_line, code.text, name);
    }
  }
}

}  // namespace glint
