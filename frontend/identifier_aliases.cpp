#include "frontend/identifier_aliases.h"

#include <cctype>
#include <functional>
#include <regex>
#include <set>

#include "frontend/diagnostics.h"

namespace glint {

namespace {

bool identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

void for_each_identifier(const std::string& code, const std::function<void(size_t, size_t)>& visit) {
  size_t i = 0;
  while (i < code.size()) {
    char c = code[i];
    bool number = std::isdigit(static_cast<unsigned char>(c)) ||
                  (c == '.' && i + 1 < code.size() && std::isdigit(static_cast<unsigned char>(code[i + 1])));
    if (number) {
      while (i < code.size() && (identifier_char(code[i]) || code[i] == '.' ||
                                 ((code[i] == '+' || code[i] == '-') && (code[i - 1] == 'e' || code[i - 1] == 'E')))) {
        ++i;
      }
    } else if (identifier_start(c)) {
      size_t start = i;
      while (i < code.size() && identifier_char(code[i])) ++i;
      visit(start, i - start);
    } else {
      ++i;
    }
  }
}

namespace {

// The keywords and reserved words of GLSL ES 1.00 (§3.6, §3.7): an alias
// must never be one, and they are never aliased.
const std::set<std::string>& es100_words() {
  static const std::set<std::string> words = {
      "attribute", "const", "uniform", "varying", "break", "continue", "do", "for", "while", "if", "else", "in",
      "out", "inout", "float", "int", "void", "bool", "true", "false", "lowp", "mediump", "highp", "precision",
      "invariant", "discard", "return", "mat2", "mat3", "mat4", "vec2", "vec3", "vec4", "ivec2", "ivec3", "ivec4",
      "bvec2", "bvec3", "bvec4", "sampler2D", "samplerCube", "struct", "asm", "class", "union", "enum", "typedef",
      "template", "this", "packed", "goto", "switch", "default", "inline", "noinline", "volatile", "public",
      "static", "extern", "external", "interface", "flat", "long", "short", "double", "half", "fixed", "unsigned",
      "superp", "input", "output", "hvec2", "hvec3", "hvec4", "dvec2", "dvec3", "dvec4", "fvec2", "fvec3", "fvec4",
      "sampler1D", "sampler3D", "sampler1DShadow", "sampler2DShadow", "sampler2DRect", "sampler3DRect",
      "sampler2DRectShadow", "sizeof", "cast", "namespace", "using"};
  return words;
}

// Words glslang 12 rejects or mis-scans in a #version 100 shader although
// GLSL ES 1.00 leaves them free for the shader's own names.
bool glslang_rejects(const std::string& word) {
  static const std::set<std::string> words = {
      "common", "partition", "active", "filter", "case", "uint", "uvec2", "uvec3", "uvec4", "samplerCubeShadow",
      "sampler1DArray", "sampler1DArrayShadow", "sampler2DArray", "sampler2DArrayShadow", "samplerBuffer",
      "sampler2DMS", "sampler2DMSArray", "samplerCubeArray", "samplerCubeArrayShadow", "samplerExternalOES",
      "fcoopmatNV", "icoopmatNV", "ucoopmatNV"};
  static const std::regex families(
      "(d?mat[234]x[234]|dmat[234]|[iu]sampler\\w+|[iu]?image(1D|2D|3D|Cube|Buffer|2DRect)(Array)?(MS)?(Array)?"
      "|(u?int|float)(8|16|32|64)_t|[iuf](8|16|32|64)vec[234]|f(16|32|64)mat[234](x[234])?|f16(sampler|image)\\w+)");
  if (es100_words().count(word) != 0) return false;
  // GLSL ES 1.00 §3.7 only reserves "__" names for future use; the
  // predefined macros keep their own spelling.
  if (word.find("__") != std::string::npos) {
    return word != "__LINE__" && word != "__FILE__" && word != "__VERSION__";
  }
  if (words.count(word) != 0) return true;
  // Every family starts with d, m, i, u or f and holds a digit, "sampler"
  // or "image"; most identifiers fail that test and skip the regex.
  const bool family_start = !word.empty() && std::string("dmiuf").find(word[0]) != std::string::npos;
  const bool family_part = word.find_first_of("0123456789") != std::string::npos ||
                           word.find("sampler") != std::string::npos || word.find("image") != std::string::npos;
  return family_start && family_part && std::regex_match(word, families);
}

bool usable_alias(const std::string& alias, const std::set<std::string>& taken) {
  return alias.find("__") == std::string::npos && alias.compare(0, 3, "gl_") != 0 && taken.count(alias) == 0 &&
         es100_words().count(alias) == 0 && !glslang_rejects(alias);
}

// Replaces whole identifiers of `text` found in `replacements`.
std::string replace_words(const std::string& text, const std::map<std::string, std::string>& replacements) {
  if (replacements.empty()) return text;
  std::string result = text;
  // Replacements keep the length, so offsets in `text` stay valid in `result`.
  for_each_identifier(text, [&](size_t start, size_t length) {
    auto found = replacements.find(text.substr(start, length));
    if (found != replacements.end()) result.replace(start, length, found->second);
  });
  return result;
}

}  // namespace

IdentifierAliases::IdentifierAliases(const std::string& text) {
  std::string code = blank_comments(text);
  std::set<std::string> words;
  for_each_identifier(code, [&](size_t start, size_t length) { words.insert(code.substr(start, length)); });
  std::set<std::string> taken = words;
  const std::string letters = "QZXJKqzxjk";
  for (const std::string& word : words) {
    if (!glslang_rejects(word)) continue;
    std::string alias;
    for (size_t position = 0; position < word.size() && alias.empty(); ++position) {
      for (char letter : letters) {
        std::string candidate = word;
        candidate[position] = letter;
        // Break every "__" so the alias itself is accepted.
        for (size_t i = 1; i < candidate.size(); ++i) {
          if (candidate[i] == '_' && candidate[i - 1] == '_') candidate[i] = letter;
        }
        if (usable_alias(candidate, taken)) {
          alias = candidate;
          break;
        }
      }
    }
    if (alias.empty()) continue;  // glslang reports the word as it is
    taken.insert(alias);
    alias_of_[word] = alias;
    word_of_[alias] = word;
  }
}

std::string IdentifierAliases::apply(const std::string& text) const {
  if (alias_of_.empty()) return text;
  // Only code is renamed: comments keep the student's words.
  std::string code = blank_comments(text);
  std::string result = text;
  for_each_identifier(code, [&](size_t start, size_t length) {
    auto found = alias_of_.find(code.substr(start, length));
    if (found != alias_of_.end()) result.replace(start, length, found->second);
  });
  return result;
}

std::string IdentifierAliases::restore(const std::string& text) const { return replace_words(text, word_of_); }

void IdentifierAliases::restore(Diagnostic& diagnostic) const {
  diagnostic.message = restore(diagnostic.message);
  diagnostic.hint = restore(diagnostic.hint);
  diagnostic.source_line = restore(diagnostic.source_line);
}

void IdentifierAliases::restore(Type& type) const {
  type.struct_name = restore(type.struct_name);
  for (Type::Field& field : type.fields) {
    field.name = restore(field.name);
    restore(field.type);
  }
}

void IdentifierAliases::restore(Variable& variable) const {
  variable.name = restore(variable.name);
  restore(variable.type);
}

void IdentifierAliases::restore(Program& program) const {
  if (word_of_.empty()) return;
  for (auto* list : {&program.uniforms, &program.attributes, &program.varyings}) {
    for (Variable& variable : *list) restore(variable);
  }
  for (LocalVariable& local : program.locals) restore(local.variable);
  for (InlineCall& call : program.calls) {
    call.function = restore(call.function);
    call.display_name = restore(call.display_name);
  }
}

}  // namespace glint
