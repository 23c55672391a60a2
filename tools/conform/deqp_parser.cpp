// The .test format's lexer and recursive-descent parser. Rules follow
// VK-GL-CTS gluShaderLibrary.cpp as FORMAT.md §1–§2 describes them.
#include "tools/conform/deqp_parser.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace glint {

namespace {

enum class TokenKind : uint8_t { End, Identifier, Int, Float, ShaderSource, String, Punctuation };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string text;  // the identifier, number spelling, punctuation, or the processed string/source
  uint32_t line = 0;
  uint32_t content_line = 0;  // for a shader source: line its text starts on after trimming
};

bool is_identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
bool is_identifier_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// dEQP measures the first line's indentation (a tab counting as 4 columns)
// and removes that many columns from every line, so sources may be indented
// to match the file's nesting.
std::string remove_extra_indentation(const std::string& source) {
  int indentation = 0;
  for (char c : source) {
    if (c == ' ') indentation += 1;
    else if (c == '\t') indentation += 4;
    else break;
  }
  std::string result;
  size_t at = 0;
  while (at < source.size()) {
    int removed = 0;
    while (at < source.size() && removed < indentation && (source[at] == ' ' || source[at] == '\t')) {
      removed += source[at] == '\t' ? 4 : 1;
      ++at;
    }
    while (at < source.size() && source[at] != '\n' && source[at] != '\r') result += source[at++];
    if (at < source.size()) {
      if (source[at] == '\r' && at + 1 < source.size() && source[at + 1] == '\n') ++at;
      result += '\n';
      ++at;
    }
  }
  return result;
}

class Lexer {
 public:
  Lexer(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  [[noreturn]] void fail(uint32_t line, const std::string& message) const {
    throw DeqpParseError(file_ + ":" + std::to_string(line) + ": " + message);
  }

  Token next() {
    skip_space_and_comments();
    Token token;
    token.line = line_;
    if (at_ >= text_.size()) return token;
    const char c = text_[at_];
    if (is_identifier_start(c)) {
      token.kind = TokenKind::Identifier;
      while (at_ < text_.size() && is_identifier_char(text_[at_])) token.text += text_[at_++];
    } else if (is_digit(c)) {
      token.kind = TokenKind::Int;
      while (at_ < text_.size() && is_digit(text_[at_])) token.text += text_[at_++];
      if (at_ < text_.size() && text_[at_] == '.') {
        token.kind = TokenKind::Float;
        token.text += text_[at_++];
        while (at_ < text_.size() && is_digit(text_[at_])) token.text += text_[at_++];
        if (at_ < text_.size() && (text_[at_] == 'e' || text_[at_] == 'E')) {
          size_t exponent = at_ + 1;
          if (exponent < text_.size() && (text_[exponent] == '+' || text_[exponent] == '-')) ++exponent;
          if (exponent < text_.size() && is_digit(text_[exponent])) {
            while (at_ < exponent) token.text += text_[at_++];
            while (at_ < text_.size() && is_digit(text_[at_])) token.text += text_[at_++];
          }
        }
      }
    } else if (c == '"' && at_ + 1 < text_.size() && text_[at_ + 1] == '"') {
      token.kind = TokenKind::ShaderSource;
      at_ += 2;
      read_shader_source(token);
    } else if (c == '"' || c == '\'') {
      token.kind = TokenKind::String;
      read_string(token, c);
    } else if (std::string("=+-,|;()[]{}>").find(c) != std::string::npos) {
      token.kind = TokenKind::Punctuation;
      token.text = std::string(1, c);
      ++at_;
    } else {
      fail(line_, std::string("unexpected character '") + c + "'");
    }
    return token;
  }

 private:
  void skip_space_and_comments() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        ++line_;
        ++at_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++at_;
      } else if (c == '#') {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else {
        break;
      }
    }
  }

  char escaped(char c) const {
    if (c == 'n') return '\n';
    if (c == 't') return '\t';
    return c;
  }

  void read_string(Token& token, char quote) {
    ++at_;
    while (true) {
      if (at_ >= text_.size() || text_[at_] == '\n') fail(token.line, "unterminated string");
      const char c = text_[at_++];
      if (c == quote) break;
      if (c == '\\' && at_ < text_.size()) {
        token.text += escaped(text_[at_++]);
      } else {
        token.text += c;
      }
    }
  }

  void read_shader_source(Token& token) {
    std::string raw;
    while (true) {
      if (at_ >= text_.size()) fail(token.line, "unterminated shader source (no closing \"\")");
      const char c = text_[at_];
      if (c == '"' && at_ + 1 < text_.size() && text_[at_ + 1] == '"') {
        at_ += 2;
        break;
      }
      if (c == '\n') ++line_;
      if (c == '\\' && at_ + 1 < text_.size()) {
        raw += escaped(text_[at_ + 1]);
        if (text_[at_ + 1] == '\n') ++line_;
        at_ += 2;
        continue;
      }
      raw += c;
      ++at_;
    }
    // After the opening "": leading spaces, then one CR and/or one LF, are dropped.
    size_t start = 0;
    uint32_t content_line = token.line;
    while (start < raw.size() && raw[start] == ' ') ++start;
    if (start < raw.size() && raw[start] == '\r') ++start;
    if (start < raw.size() && raw[start] == '\n') {
      ++start;
      ++content_line;
    }
    token.text = remove_extra_indentation(raw.substr(start));
    token.content_line = content_line;
  }

  const std::string& text_;
  const std::string& file_;
  size_t at_ = 0;
  uint32_t line_ = 1;
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& file) : lexer_(text, file) { advance(); }

  DeqpFile parse_file(const std::string& path) {
    DeqpFile file;
    file.path = path;
    parse_items(file, "", false);
    return file;
  }

 private:
  void advance() { current_ = lexer_.next(); }
  [[noreturn]] void fail(const std::string& message) const { lexer_.fail(current_.line, message); }

  std::string describe(const Token& token) const {
    switch (token.kind) {
      case TokenKind::End: return "end of file";
      case TokenKind::ShaderSource: return "a shader source";
      case TokenKind::String: return "string \"" + token.text + "\"";
      default: return "'" + token.text + "'";
    }
  }

  bool at_word(const char* word) const { return current_.kind == TokenKind::Identifier && current_.text == word; }
  bool at_punctuation(char c) const {
    return current_.kind == TokenKind::Punctuation && current_.text.size() == 1 && current_.text[0] == c;
  }
  void expect_punctuation(char c) {
    if (!at_punctuation(c)) fail(std::string("expected '") + c + "', found " + describe(current_));
    advance();
  }
  void expect_word(const char* word) {
    if (!at_word(word)) fail(std::string("expected '") + word + "', found " + describe(current_));
    advance();
  }
  std::string take_string() {
    if (current_.kind != TokenKind::String) fail("expected a quoted string, found " + describe(current_));
    std::string text = current_.text;
    advance();
    return text;
  }
  Token take_source() {
    if (current_.kind != TokenKind::ShaderSource) fail("expected a shader source \"\"…\"\", found " + describe(current_));
    Token token = current_;
    advance();
    return token;
  }

  // Cases and groups until `end` (inside a group) or end of file.
  void parse_items(DeqpFile& file, const std::string& group_path, bool inside_group) {
    while (true) {
      if (current_.kind == TokenKind::End) {
        if (inside_group) fail("group '" + group_path + "' has no 'end'");
        return;
      }
      if (inside_group && at_word("end")) {
        advance();
        return;
      }
      if (at_word("case")) {
        file.cases.push_back(parse_case(group_path));
      } else if (at_word("group")) {
        advance();
        if (current_.kind == TokenKind::End) fail("expected a group name");
        const std::string name = current_.text;
        advance();
        take_string();
        parse_items(file, group_path.empty() ? name : group_path + "." + name, true);
      } else if (at_word("import")) {
        fail("'import' is not supported (no gles2 file uses it)");
      } else {
        fail("expected 'case', 'group' or 'end', found " + describe(current_));
      }
    }
  }

  DeqpCase parse_case(const std::string& group_path) {
    DeqpCase result;
    result.line = current_.line;
    result.group_path = group_path;
    advance();  // 'case'
    if (current_.kind == TokenKind::End) fail("expected a case name");
    result.name = current_.text;  // any token: dEQP does not check its kind
    advance();
    bool has_values = false;
    while (!at_word("end")) {
      if (current_.kind == TokenKind::End) fail("case '" + result.name + "' has no 'end'");
      if (at_word("desc")) {
        advance();
        result.description = take_string();
      } else if (at_word("expect")) {
        advance();
        result.expect = parse_expect();
      } else if (at_word("values")) {
        if (has_values) fail("case '" + result.name + "' has a second 'values' block");
        has_values = true;
        advance();
        parse_values(result);
      } else if (at_word("both")) {
        advance();
        if (result.has_both) fail("case '" + result.name + "' has two 'both' sources");
        Token source = take_source();
        result.has_both = true;
        result.both_source = source.text;
        result.both_line = source.content_line;
      } else if (at_word("vertex")) {
        advance();
        Token source = take_source();
        result.vertex_sources.push_back(source.text);
        if (result.vertex_line == 0) result.vertex_line = source.content_line;
      } else if (at_word("fragment")) {
        advance();
        Token source = take_source();
        result.fragment_sources.push_back(source.text);
        if (result.fragment_line == 0) result.fragment_line = source.content_line;
      } else if (at_word("version")) {
        advance();
        if (current_.kind != TokenKind::Int) fail("expected a version number, found " + describe(current_));
        result.version = current_.text;
        advance();
        if (at_word("es")) {
          result.version += " es";
          advance();
        }
      } else if (at_word("require")) {
        advance();
        result.requirements.push_back(parse_requirement());
      } else if (at_word("output_color") || at_word("pipeline_program") || at_word("geometry") ||
                 at_word("tessellation_control") || at_word("tessellation_evaluation")) {
        fail("'" + current_.text + "' is not supported (no gles2 file uses it)");
      } else {
        fail("unexpected " + describe(current_) + " in case '" + result.name + "'");
      }
    }
    advance();  // 'end'
    if (result.has_both && (!result.vertex_sources.empty() || !result.fragment_sources.empty())) {
      lexer_.fail(result.line, "case '" + result.name + "' mixes a 'both' source with stage sources");
    }
    if (!result.has_both && (result.vertex_sources.empty() || result.fragment_sources.empty())) {
      lexer_.fail(result.line, "case '" + result.name + "' needs a 'both' source or both 'vertex' and 'fragment'");
    }
    return result;
  }

  DeqpExpect parse_expect() {
    static const std::pair<const char*, DeqpExpect> kinds[] = {
        {"pass", DeqpExpect::Pass},
        {"compile_fail", DeqpExpect::CompileFail},
        {"link_fail", DeqpExpect::LinkFail},
        {"compile_or_link_fail", DeqpExpect::CompileOrLinkFail},
        {"validation_fail", DeqpExpect::ValidationFail},
        {"build_successful", DeqpExpect::BuildSuccessful},
    };
    for (const auto& [word, kind] : kinds) {
      if (at_word(word)) {
        advance();
        return kind;
      }
    }
    fail("unknown expectation " + describe(current_));
  }

  std::string parse_requirement() {
    if (at_word("full_glsl_es_100_support") || at_word("only_glsl_es_100_support") ||
        at_word("exactly_one_draw_buffer")) {
      std::string word = current_.text;
      advance();
      return word;
    }
    if (at_word("limit")) {
      advance();
      std::string name = take_string();
      expect_punctuation('>');
      if (current_.kind != TokenKind::Int) fail("expected a number after '>'");
      std::string value = current_.text;
      advance();
      return "limit " + name + " > " + value;
    }
    if (at_word("extension")) {
      advance();
      expect_punctuation('{');
      std::string text = "extension " + take_string();
      while (at_punctuation('|')) {
        advance();
        text += "|" + take_string();
      }
      expect_punctuation('}');
      if (at_word("in")) {
        advance();
        expect_punctuation('{');
        while (!at_punctuation('}')) {
          if (current_.kind == TokenKind::End) fail("unterminated stage list");
          advance();
        }
        advance();
      }
      return text;
    }
    fail("unknown requirement " + describe(current_));
  }

  void parse_values(DeqpCase& result) {
    expect_punctuation('{');
    while (!at_punctuation('}')) {
      DeqpValue value;
      value.line = current_.line;
      if (at_word("input")) value.kind = DeqpValue::Kind::Input;
      else if (at_word("uniform")) value.kind = DeqpValue::Kind::Uniform;
      else if (at_word("output")) value.kind = DeqpValue::Kind::Output;
      else fail("expected 'input', 'uniform', 'output' or '}', found " + describe(current_));
      advance();
      if (current_.kind != TokenKind::Identifier || !deqp_type_info(current_.text).known) {
        fail("expected a value type, found " + describe(current_));
      }
      value.type = current_.text;
      advance();
      if (current_.kind == TokenKind::Identifier || current_.kind == TokenKind::String) {
        value.name = current_.text;
        advance();
      } else {
        fail("expected a value name, found " + describe(current_));
      }
      expect_punctuation('=');
      if (at_punctuation('[')) {
        advance();
        value.elements.push_back(parse_element(value.type));
        while (at_punctuation('|')) {
          advance();
          value.elements.push_back(parse_element(value.type));
        }
        expect_punctuation(']');
      } else {
        value.elements.push_back(parse_element(value.type));
      }
      expect_punctuation(';');
      result.values.push_back(std::move(value));
    }
    advance();
  }

  std::vector<double> parse_element(const std::string& type) {
    const DeqpTypeInfo info = deqp_type_info(type);
    std::vector<double> scalars;
    if (info.components == 1) {
      scalars.push_back(parse_scalar(info.scalar));
      return scalars;
    }
    if (!at_word(type.c_str())) fail("expected " + type + "(…), found " + describe(current_));
    advance();
    expect_punctuation('(');
    scalars.push_back(parse_scalar(info.scalar));
    while (at_punctuation(',')) {
      advance();
      scalars.push_back(parse_scalar(info.scalar));
    }
    expect_punctuation(')');
    if (static_cast<int>(scalars.size()) != info.components) {
      fail(type + " needs " + std::to_string(info.components) + " components, found " +
           std::to_string(scalars.size()));
    }
    return scalars;
  }

  double parse_scalar(char scalar) {
    if (scalar == 'b') {
      if (at_word("true") || at_word("false")) {
        const bool value = current_.text == "true";
        advance();
        return value ? 1.0 : 0.0;
      }
      fail("expected true or false, found " + describe(current_));
    }
    bool negative = false;
    if (at_punctuation('-')) {
      negative = true;
      advance();
    }
    double value = 0;
    if (scalar == 'f') {
      if (current_.kind != TokenKind::Float) fail("expected a float literal (with a '.'), found " + describe(current_));
      value = std::atof(current_.text.c_str());
    } else {
      if (current_.kind != TokenKind::Int) fail("expected an integer literal, found " + describe(current_));
      value = static_cast<double>(std::atoi(current_.text.c_str()));
    }
    advance();
    return negative ? -value : value;
  }

  Lexer lexer_;
  Token current_;
};

}  // namespace

const char* deqp_expect_name(DeqpExpect expect) {
  switch (expect) {
    case DeqpExpect::Pass: return "pass";
    case DeqpExpect::CompileFail: return "compile_fail";
    case DeqpExpect::LinkFail: return "link_fail";
    case DeqpExpect::CompileOrLinkFail: return "compile_or_link_fail";
    case DeqpExpect::ValidationFail: return "validation_fail";
    case DeqpExpect::BuildSuccessful: return "build_successful";
  }
  return "?";
}

bool DeqpCase::has_requirement(const std::string& requirement) const {
  for (const std::string& item : requirements) {
    if (item == requirement) return true;
  }
  return false;
}

DeqpTypeInfo deqp_type_info(const std::string& type) {
  DeqpTypeInfo info;
  auto vector_of = [&](char scalar, const std::string& prefix) {
    if (type.size() == prefix.size() + 1 && type.compare(0, prefix.size(), prefix) == 0 && type.back() >= '2' &&
        type.back() <= '4') {
      info.known = true;
      info.scalar = scalar;
      info.rows = type.back() - '0';
      info.components = info.rows;
      return true;
    }
    return false;
  };
  if (type == "float" || type == "int" || type == "bool" || type == "uint") {
    info.known = true;
    info.scalar = type[0] == 'f' ? 'f' : type[0] == 'i' ? 'i' : type[0] == 'b' ? 'b' : 'u';
    return info;
  }
  if (vector_of('f', "vec") || vector_of('i', "ivec") || vector_of('b', "bvec") || vector_of('u', "uvec")) return info;
  // matN or matCxR.
  if (type.compare(0, 3, "mat") == 0 && (type.size() == 4 || (type.size() == 6 && type[4] == 'x'))) {
    const int columns = type[3] - '0';
    const int rows = type.size() == 4 ? columns : type[5] - '0';
    if (columns >= 2 && columns <= 4 && rows >= 2 && rows <= 4) {
      info.known = true;
      info.scalar = 'f';
      info.columns = columns;
      info.rows = rows;
      info.components = columns * rows;
    }
  }
  return info;
}

std::string deqp_float_type(const std::string& type) {
  const DeqpTypeInfo info = deqp_type_info(type);
  if (info.scalar == 'f') return type;
  return info.components == 1 ? "float" : "vec" + std::to_string(info.components);
}

DeqpFile parse_deqp_text(const std::string& text, const std::string& file_name) {
  Parser parser(text, file_name);
  return parser.parse_file(file_name);
}

DeqpFile parse_deqp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeqpParseError(path + ": cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_deqp_text(text.str(), path);
}

}  // namespace glint
