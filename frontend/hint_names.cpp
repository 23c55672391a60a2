// What a name in a student's shader could be (hint_names.h). A suggestion
// must be able to be the fix: a variable the shader declares, a name the
// prelude gives this stage, or a built-in of this stage and GLSL version.
#include "frontend/hint_names.h"

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

namespace glint {

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

bool is_whole_word(const std::string& text, size_t at, size_t size) {
  return (at == 0 || !is_identifier_char(text[at - 1])) && (at + size >= text.size() || !is_identifier_char(text[at + size]));
}

uint32_t line_of_offset(const std::string& text, size_t offset, uint32_t first_line) {
  return first_line + static_cast<uint32_t>(std::count(text.begin(), text.begin() + std::min(offset, text.size()), '\n'));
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

const FunctionSpan* find_function(const std::vector<FunctionSpan>& functions, const std::string& name) {
  for (const FunctionSpan& function : functions) {
    if (function.name == name) {
      return &function;
    }
  }
  return nullptr;
}

namespace {

const FunctionSpan* enclosing_function(const std::vector<FunctionSpan>& functions, uint32_t line) {
  for (const FunctionSpan& function : functions) {
    if (line >= function.first_line && line <= function.last_line) {
      return &function;
    }
  }
  return nullptr;
}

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

// The built-in variables (GLSL ES 1.00 §7, GLSL ES 3.00 §7): the stages
// that have them and the version (0: both).
struct BuiltinVariable {
  const char* name;
  bool vertex, fragment;
  int only_version;
};

constexpr BuiltinVariable kBuiltinVariables[] = {
    {"gl_Position", true, false, 0},    {"gl_PointSize", true, false, 0},   {"gl_VertexID", true, false, 300},
    {"gl_InstanceID", true, false, 300}, {"gl_FragCoord", false, true, 0},  {"gl_FrontFacing", false, true, 0},
    {"gl_PointCoord", false, true, 0},  {"gl_FragColor", false, true, 100}, {"gl_FragData", false, true, 100},
    {"gl_FragDepth", false, true, 300}, {"gl_DepthRange", true, true, 0},
};

bool in_stage(const BuiltinVariable& variable, Stage stage) {
  return stage == Stage::Vertex ? variable.vertex : variable.fragment;
}

bool in_version(int only_version, int version) { return only_version == 0 || only_version == (version >= 300 ? 300 : 100); }

const BuiltinVariable* find_builtin_variable(const std::string& name) {
  for (const BuiltinVariable& variable : kBuiltinVariables) {
    if (name == variable.name) {
      return &variable;
    }
  }
  return nullptr;
}

struct BuiltinFunction {
  const char* name;
  int only_version;
};

constexpr BuiltinFunction kBuiltinFunctions[] = {
    {"radians", 0}, {"degrees", 0}, {"sin", 0}, {"cos", 0}, {"tan", 0}, {"asin", 0}, {"acos", 0}, {"atan", 0},
    {"pow", 0}, {"exp", 0}, {"log", 0}, {"exp2", 0}, {"log2", 0}, {"sqrt", 0}, {"inversesqrt", 0}, {"abs", 0},
    {"sign", 0}, {"floor", 0}, {"ceil", 0}, {"fract", 0}, {"mod", 0}, {"min", 0}, {"max", 0}, {"clamp", 0},
    {"mix", 0}, {"step", 0}, {"smoothstep", 0}, {"length", 0}, {"distance", 0}, {"dot", 0}, {"cross", 0},
    {"normalize", 0}, {"faceforward", 0}, {"reflect", 0}, {"refract", 0}, {"matrixCompMult", 0},
    {"lessThan", 0}, {"lessThanEqual", 0}, {"greaterThan", 0}, {"greaterThanEqual", 0}, {"equal", 0},
    {"notEqual", 0}, {"any", 0}, {"all", 0}, {"not", 0}, {"texture2D", 100}, {"texture2DProj", 100},
    {"texture2DLod", 100}, {"textureCube", 100}, {"textureCubeLod", 100}, {"texture", 300}, {"textureProj", 300},
    {"textureLod", 300}, {"round", 300}, {"trunc", 300}, {"transpose", 300}, {"inverse", 300},
    {"determinant", 300}, {"vec2", 0}, {"vec3", 0}, {"vec4", 0}, {"mat2", 0}, {"mat3", 0}, {"mat4", 0},
    {"ivec2", 0}, {"ivec3", 0}, {"ivec4", 0}, {"bvec2", 0}, {"bvec3", 0}, {"bvec4", 0}, {"float", 0},
    {"int", 0}, {"bool", 0},
};

bool is_builtin_type(const std::string& word) {
  static const char* const kTypes[] = {"float", "int", "bool", "vec2", "vec3", "vec4", "ivec2", "ivec3", "ivec4",
                                       "bvec2", "bvec3", "bvec4", "mat2", "mat3", "mat4", "sampler2D", "samplerCube",
                                       "uint", "uvec2", "uvec3", "uvec4", "mat2x3", "mat2x4", "mat3x2", "mat3x4",
                                       "mat4x2", "mat4x3", "sampler3D", "sampler2DShadow"};
  return std::find_if(std::begin(kTypes), std::end(kTypes), [&](const char* type) { return word == type; }) !=
         std::end(kTypes);
}

bool is_qualifier(const std::string& word) {
  static const char* const kQualifiers[] = {"const", "uniform", "attribute", "varying", "in", "out", "inout",
                                            "invariant", "highp", "mediump", "lowp", "flat", "smooth", "centroid"};
  return std::find_if(std::begin(kQualifiers), std::end(kQualifiers), [&](const char* q) { return word == q; }) !=
         std::end(kQualifiers);
}

// A built-in type, or a struct the code defines.
bool is_type_word(const std::string& word, const std::string& code) {
  if (is_builtin_type(word)) {
    return true;
  }
  for (size_t at = code.find("struct"); at != std::string::npos; at = code.find("struct", at + 1)) {
    if (!is_whole_word(code, at, 6)) {
      continue;
    }
    size_t begin = code.find_first_not_of(" \t\n", at + 6);
    if (begin != std::string::npos && code.compare(begin, word.size(), word) == 0 && is_whole_word(code, begin, word.size())) {
      return true;
    }
  }
  return false;
}

// The identifier that ends at `end` (exclusive), or "".
std::string word_before(const std::string& code, size_t end) {
  size_t begin = end;
  while (begin > 0 && is_identifier_char(code[begin - 1])) {
    --begin;
  }
  return code.substr(begin, end - begin);
}

// For a name after ',' in "vec3 a, b": the type of the declaration the
// statement starts with, or "" when the comma separates arguments.
std::string list_declaration_type(const std::string& code, size_t comma) {
  size_t start = comma;
  int depth = 0;
  while (start > 0) {
    char c = code[start - 1];
    if (c == ')' || c == ']') {
      ++depth;
    } else if (c == '(' || c == '[') {
      if (depth == 0) {
        return "";
      }
      --depth;
    } else if (depth == 0 && (c == ';' || c == '{' || c == '}')) {
      break;
    }
    --start;
  }
  for (size_t i = start; i < comma;) {
    if (!is_identifier_char(code[i])) {
      ++i;
      continue;
    }
    size_t end = i;
    while (end < comma && is_identifier_char(code[end])) {
      ++end;
    }
    std::string word = code.substr(i, end - i);
    if (!is_qualifier(word)) {
      return is_type_word(word, code) ? word : "";
    }
    i = end;
  }
  return "";
}

// Every identifier in the code, in order of first appearance.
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

std::string closest(const std::string& name, const std::vector<std::string>& candidates) {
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
    if (case_only) {
      return candidate;
    }
    if (!short_name && distance <= best_distance && distance > 0 && candidate.size() > 2) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

// The sampler type a call such as texture2D( name, ... ) needs for `name`, or "".
std::string sampler_use(const std::string& code, const std::string& name) {
  static const char* const kLookups[] = {"texture2D", "texture2DProj", "texture2DLod", "texture2DProjLod", "textureCube",
                                         "textureCubeLod", "texture", "textureProj", "textureLod"};
  for (const char* lookup : kLookups) {
    const std::string function = lookup;
    for (size_t at = code.find(function); at != std::string::npos; at = code.find(function, at + 1)) {
      if (!is_whole_word(code, at, function.size())) {
        continue;
      }
      size_t open = code.find_first_not_of(" \t\n", at + function.size());
      if (open == std::string::npos || code[open] != '(') {
        continue;
      }
      size_t argument = code.find_first_not_of(" \t\n", open + 1);
      if (argument == std::string::npos || code.compare(argument, name.size(), name) != 0 ||
          !is_whole_word(code, argument, name.size())) {
        continue;
      }
      size_t after = code.find_first_not_of(" \t\n", argument + name.size());
      if (after != std::string::npos && (code[after] == ',' || code[after] == ')')) {
        return function.rfind("textureCube", 0) == 0 ? "samplerCube" : "sampler2D";
      }
    }
  }
  return "";
}

const char* stage_word(bool vertex) { return vertex ? "vertex" : "fragment"; }

}  // namespace

const PreludeName* find_prelude_name(const std::string& name) {
  for (const PreludeName& entry : kPreludeNames) {
    if (name == entry.name) {
      return &entry;
    }
  }
  return nullptr;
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

std::string declared_type(const std::string& code, const std::string& name) {
  if (const PreludeName* prelude = find_prelude_name(name)) {
    std::string declaration = prelude->declaration;
    size_t space = declaration.find(' ');
    return declaration.substr(space + 1, declaration.find(' ', space + 1) - space - 1);
  }
  for (size_t at = code.find(name); at != std::string::npos; at = code.find(name, at + 1)) {
    if (!is_whole_word(code, at, name.size())) {
      continue;
    }
    size_t after = code.find_first_not_of(" \t\n", at + name.size());
    if (after != std::string::npos && code[after] == '(') {
      continue;  // a function
    }
    size_t before = code.find_last_not_of(" \t\n", at == 0 ? 0 : at - 1);
    if (before == std::string::npos || at == 0) {
      continue;
    }
    if (is_identifier_char(code[before])) {
      std::string type = word_before(code, before + 1);
      if (is_type_word(type, code)) {
        return type;
      }
    } else if (code[before] == ',') {
      std::string type = list_declaration_type(code, before);
      if (!type.empty()) {
        return type;
      }
    }
  }
  return "";
}

bool is_builtin_function(const std::string& name, int version) {
  return std::find_if(std::begin(kBuiltinFunctions), std::end(kBuiltinFunctions), [&](const BuiltinFunction& function) {
           return name == function.name && in_version(function.only_version, version);
         }) != std::end(kBuiltinFunctions);
}

std::string similar_variable(const std::string& name, const ShaderText& shader) {
  std::vector<std::string> candidates;
  for (const std::string& own : identifiers_in(shader.code)) {
    if (find_prelude_name(own) == nullptr && !declared_type(shader.code, own).empty()) {
      candidates.push_back(own);
    }
  }
  for (const PreludeName& entry : kPreludeNames) {
    if (shader.stage == Stage::Vertex ? entry.vertex : entry.fragment) {
      candidates.push_back(entry.name);
    }
  }
  for (const BuiltinVariable& variable : kBuiltinVariables) {
    if (in_stage(variable, shader.stage) && in_version(variable.only_version, shader.version)) {
      candidates.push_back(variable.name);
    }
  }
  return closest(name, candidates);
}

std::string similar_function(const std::string& name, const ShaderText& shader) {
  std::vector<std::string> candidates;
  for (const FunctionSpan& function : shader.functions) {
    candidates.push_back(function.name);
  }
  for (const BuiltinFunction& function : kBuiltinFunctions) {
    if (in_version(function.only_version, shader.version)) {
      candidates.push_back(function.name);
    }
  }
  return closest(name, candidates);
}

std::string undeclared_hint(const std::string& name, uint32_t line, const ShaderText& shader) {
  const Stage stage = shader.stage;
  const BuiltinVariable* builtin = find_builtin_variable(name);
  if (builtin != nullptr && !in_stage(*builtin, stage)) {
    return stage == Stage::Vertex
               ? name + " exists only in the fragment shader; a vertex shader writes gl_Position (and varyings)"
               : name + " exists only in the vertex shader; a fragment shader writes gl_FragColor";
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
  std::string similar = similar_variable(name, shader);
  const std::string sampler = sampler_use(shader.code, name);
  if (!sampler.empty()) {
    return "'" + name + "' is read as a texture but never declared: declare `uniform " + sampler + " " + name +
           ";` at the top of the shader (the material's uniforms give it a THREE.Texture)" +
           (similar.empty() ? std::string() : ", or did you mean '" + similar + "'?");
  }
  if (!similar.empty()) {
    // The case note only where case is the whole difference (modelviewMatrix), not a spelling
    // (gl_FragColour): edit_distance ignores case, so it is 0 just then.
    const bool only_case = edit_distance(similar, name) == 0;
    return "did you mean '" + similar + "'?" + (only_case ? " (names are case-sensitive)" : "");
  }
  if (name.rfind("gl_", 0) == 0) {
    std::string hint = "names beginning with gl_ belong to GLSL's built-ins, and the " +
                       std::string(stage_word(stage == Stage::Vertex)) + " shader has no '" + name + "'";
    // A close built-in of the other stage cannot be the fix, but says what was meant.
    for (const BuiltinVariable& variable : kBuiltinVariables) {
      if (!in_stage(variable, stage) && in_version(variable.only_version, shader.version) &&
          edit_distance(name, variable.name) <= 2) {
        return hint + " (" + variable.name + " exists only in the " + stage_word(variable.vertex) +
               " shader; pass values between the stages in varyings)";
      }
    }
    return hint;
  }
  std::string hint;
  const FunctionSpan* function = enclosing_function(shader.functions, line);
  // The lecture's vectors are single capitals (C, L, N, R, V); V is the view direction.
  bool has_point_position = shader.code.find("point_position") != std::string::npos;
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

}  // namespace glint
