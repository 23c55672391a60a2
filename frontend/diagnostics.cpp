// glslang's info log to Diagnostics in the student's lines and columns.
//
// glslang 12 writes one message a line:
//   ERROR: 1:12: 'V' : undeclared identifier
//   ERROR: 1:15: '' :  syntax error, unexpected LEFT_BRACE, expecting RIGHT_PAREN
//   WARNING: 1:1: '#extension' : extension not supported: GL_FOO
//   ERROR: #version: statement must appear first in es-profile shader; ...
//   ERROR: 2 compilation errors.  No code generated.
// "string:line" counts lines from 1 in each string, so the prelude (its own
// string) never shifts the student's lines. It gives no columns.
#include <cctype>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "frontend/diagnostics.h"

namespace glint {

namespace {

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Bison's token names in glslang's syntax errors, as a student types them.
std::string spelled_token(const std::string& name) {
  static const std::pair<const char*, const char*> kSpellings[] = {
      {"LEFT_BRACE", "'{'"},    {"RIGHT_BRACE", "'}'"},   {"LEFT_PAREN", "'('"},     {"RIGHT_PAREN", "')'"},
      {"LEFT_BRACKET", "'['"},  {"RIGHT_BRACKET", "']'"}, {"SEMICOLON", "';'"},      {"COMMA", "','"},
      {"DOT", "'.'"},           {"EQUAL", "'='"},         {"COLON", "':'"},          {"QUESTION", "'?'"},
      {"PLUS", "'+'"},          {"DASH", "'-'"},          {"STAR", "'*'"},           {"SLASH", "'/'"},
      {"PERCENT", "'%'"},       {"LEFT_ANGLE", "'<'"},    {"RIGHT_ANGLE", "'>'"},    {"BANG", "'!'"},
      {"TILDE", "'~'"},         {"AMPERSAND", "'&'"},     {"VERTICAL_BAR", "'|'"},   {"CARET", "'^'"},
      {"ADD_ASSIGN", "'+='"},   {"SUB_ASSIGN", "'-='"},   {"MUL_ASSIGN", "'*='"},    {"DIV_ASSIGN", "'/='"},
      {"INC_OP", "'++'"},       {"DEC_OP", "'--'"},       {"LE_OP", "'<='"},         {"GE_OP", "'>='"},
      {"EQ_OP", "'=='"},        {"NE_OP", "'!='"},        {"AND_OP", "'&&'"},        {"OR_OP", "'||'"},
      {"XOR_OP", "'^^'"},       {"IDENTIFIER", "identifier"}, {"TYPE_NAME", "type name"},
      {"FLOATCONSTANT", "number"}, {"INTCONSTANT", "number"}, {"BOOLCONSTANT", "boolean"},
  };
  for (const auto& [bison, spelling] : kSpellings) {
    if (name == bison) {
      return spelling;
    }
  }
  // Keywords: VEC3 is 'vec3', RETURN is 'return'.
  std::string keyword;
  for (char c : name) {
    keyword += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return "'" + keyword + "'";
}

// "syntax error, unexpected LEFT_BRACE, expecting COMMA or RIGHT_PAREN"
// becomes "syntax error, unexpected '{', expecting ',' or ')'".
std::string spell_syntax_error(const std::string& message) {
  if (message.find("syntax error") == std::string::npos) {
    return message;
  }
  std::string out;
  for (size_t i = 0; i < message.size();) {
    if (std::isupper(static_cast<unsigned char>(message[i])) && (i == 0 || !is_identifier_char(message[i - 1]))) {
      size_t end = i;
      while (end < message.size() && (std::isupper(static_cast<unsigned char>(message[end])) ||
                                      std::isdigit(static_cast<unsigned char>(message[end])) || message[end] == '_')) {
        ++end;
      }
      std::string word = message.substr(i, end - i);
      if (word.size() > 1) {
        out += spelled_token(word);
        i = end;
        continue;
      }
    }
    out += message[i++];
  }
  return out;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// glslang spells types as "temp highp 3-component vector of float"; students
// know "highp vec3".
std::string tidy_types(std::string message) {
  static const std::pair<const char*, const char*> kScalars[] = {{"float", ""}, {"int", "i"}, {"bool", "b"}, {"uint", "u"}};
  for (char size = '2'; size <= '4'; ++size) {
    for (const auto& [scalar, prefix] : kScalars) {
      message = replace_all(message, std::string(1, size) + "-component vector of " + scalar,
                            std::string(prefix) + "vec" + size);
    }
    for (char rows = '2'; rows <= '4'; ++rows) {
      std::string glsl = size == rows ? std::string("mat") + size : std::string("mat") + size + "x" + rows;
      message = replace_all(message, std::string(1, size) + "X" + rows + " matrix of float", glsl);
    }
  }
  // Inside each quoted type: trim, and drop the storage glslang adds for temporaries.
  std::string quoted;
  for (size_t at = 0; at < message.size();) {
    size_t open = message.find('\'', at);
    size_t close = open == std::string::npos ? open : message.find('\'', open + 1);
    if (close == std::string::npos) {
      quoted += message.substr(at);
      break;
    }
    std::string inside = message.substr(open + 1, close - open - 1);
    size_t first = inside.find_first_not_of(' ');
    size_t last = inside.find_last_not_of(' ');
    inside = first == std::string::npos ? "" : inside.substr(first, last - first + 1);
    for (const char* storage : {"temp ", "global "}) {
      if (inside.rfind(storage, 0) == 0) {
        inside = inside.substr(std::string(storage).size());
      }
    }
    quoted += message.substr(at, open - at) + "'" + inside + "'";
    at = close + 1;
  }
  message = quoted;
  message = replace_all(message, "smooth out ", "varying ");
  message = replace_all(message, "smooth in ", "varying ");
  message = replace_all(message, "fragColor mediump vec4 FragColor", "gl_FragColor (vec4)");
  message = replace_all(message, "fragColor highp vec4 FragColor", "gl_FragColor (vec4)");
  message = replace_all(message, "Position highp vec4 Position", "gl_Position (vec4)");
  return message;
}

std::string trim(const std::string& text) {
  size_t begin = text.find_first_not_of(" \t");
  size_t end = text.find_last_not_of(" \t");
  return begin == std::string::npos ? "" : text.substr(begin, end - begin + 1);
}

bool parse_number(const std::string& text, size_t& i, uint32_t& value) {
  size_t begin = i;
  value = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && i - begin < 9) {
    value = value * 10 + static_cast<uint32_t>(text[i] - '0');
    ++i;
  }
  return i > begin;
}

struct LogLine {
  Diagnostic::Severity severity = Diagnostic::Severity::Error;
  bool located = false;
  uint32_t string_index = 0, line = 0;
  std::string token;    // the quoted token, without quotes; may be empty
  std::string message;  // after "'token' : "
};

bool parse_log_line(const std::string& raw, LogLine& out) {
  static const std::pair<const char*, Diagnostic::Severity> kTags[] = {
      {"ERROR: ", Diagnostic::Severity::Error},
      {"INTERNAL ERROR: ", Diagnostic::Severity::Error},
      {"UNIMPLEMENTED: ", Diagnostic::Severity::Error},
      {"WARNING: ", Diagnostic::Severity::Warning},
      {"NOTE: ", Diagnostic::Severity::Note},
  };
  size_t i = std::string::npos;
  for (const auto& [tag, severity] : kTags) {
    if (raw.rfind(tag, 0) == 0) {
      out.severity = severity;
      i = std::string(tag).size();
      break;
    }
  }
  if (i == std::string::npos) {
    return false;
  }
  // "string:line:" and, from newer glslang, "string:line:column:".
  size_t cursor = i;
  uint32_t string_index = 0, line = 0, ignored_column = 0;
  if (parse_number(raw, cursor, string_index) && cursor < raw.size() && raw[cursor] == ':' &&
      parse_number(raw, ++cursor, line) && cursor < raw.size() && raw[cursor] == ':') {
    ++cursor;
    size_t maybe_column = cursor;
    if (parse_number(raw, maybe_column, ignored_column) && maybe_column < raw.size() && raw[maybe_column] == ':') {
      cursor = maybe_column + 1;
    }
    out.located = true;
    out.string_index = string_index;
    out.line = line;
    i = cursor;
  }
  std::string body = trim(raw.substr(i));
  if (!body.empty() && body[0] == '\'') {
    size_t close = body.find("' :", 1);
    if (close != std::string::npos) {
      out.token = body.substr(1, close - 1);
      body = trim(body.substr(close + 3));
    }
  }
  out.message = body;
  return true;
}

// Where on its line a diagnostic points: the token glslang quotes, or for a
// syntax error the token it did not expect. Byte offset, or npos.
size_t find_token(const std::string& code_line, const std::string& token) {
  if (token.empty()) {
    return std::string::npos;
  }
  bool word = is_identifier_char(token[0]);
  for (size_t at = code_line.find(token); at != std::string::npos; at = code_line.find(token, at + 1)) {
    size_t end = at + token.size();
    if (word) {
      bool starts = at == 0 || (!is_identifier_char(code_line[at - 1]) && code_line[at - 1] != '.') ||
                    (code_line[at - 1] == '.' && token.find_first_not_of("xyzwrgbastpq") == std::string::npos);
      if (starts && (end >= code_line.size() || !is_identifier_char(code_line[end]))) {
        return at;
      }
    } else {
      // An operator must not be part of a longer one ('=' inside '==').
      static const std::string kOperatorChars = "=<>!+-*/&|^%";
      bool inside_longer = (at > 0 && kOperatorChars.find(code_line[at - 1]) != std::string::npos) ||
                           (end < code_line.size() && kOperatorChars.find(code_line[end]) != std::string::npos &&
                            token.find_first_of(kOperatorChars) != std::string::npos);
      if (!inside_longer) {
        return at;
      }
    }
  }
  return std::string::npos;
}

// The token a message is about, as it appears in the source.
std::string token_to_locate(const LogLine& line) {
  const std::string message = spell_syntax_error(line.message);
  if (line.token.empty() || line.token == "assign" || line.token == "constructor") {
    size_t unexpected = message.find("unexpected ");
    if (unexpected != std::string::npos) {
      std::string rest = message.substr(unexpected + 11);
      size_t quote = rest.find('\'');
      if (quote == 0) {
        size_t close = rest.find('\'', 1);
        return close == std::string::npos ? "" : rest.substr(1, close - 1);
      }
    }
    // l-value required "position" (can't modify shader input)
    size_t open = message.find('"');
    if (open != std::string::npos) {
      size_t close = message.find('"', open + 1);
      if (close != std::string::npos) {
        return message.substr(open + 1, close - open - 1);
      }
    }
    if (line.token == "assign") {
      return "=";
    }
    return "";
  }
  // "'bit shift left'": glslang's name for an operator, not source text.
  if (line.token.find(' ') != std::string::npos) {
    return "";
  }
  return line.token;
}

bool has_non_ascii(const std::string& text) {
  for (char c : text) {
    if (static_cast<unsigned char>(c) >= 0x80) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<Diagnostic> parse_glslang_log(const std::string& info_log, const ShaderSource& source, Stage stage,
                                          int student_string) {
  std::vector<Diagnostic> diagnostics;
  ShaderSource code = source;
  code.text = blank_comments(source.text);
  uint32_t last_line = last_student_line(source);

  size_t begin = 0;
  while (begin < info_log.size()) {
    size_t end = info_log.find('\n', begin);
    std::string raw = info_log.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    begin = end == std::string::npos ? info_log.size() : end + 1;
    if (!raw.empty() && raw.back() == '\r') {
      raw.pop_back();
    }
    LogLine line;
    if (!parse_log_line(raw, line)) {
      // A line without a tag continues the message before it.
      if (!diagnostics.empty() && !trim(raw).empty()) {
        diagnostics.back().message += " " + trim(raw);
      }
      continue;
    }
    // The summary and the early-exit notice add nothing for the student.
    if (!line.located && line.message.find("compilation errors.") != std::string::npos) {
      continue;
    }
    if (line.message == "compilation terminated") {
      continue;
    }

    Diagnostic diagnostic;
    diagnostic.severity = line.severity;
    diagnostic.file = source.file;
    std::string message = tidy_types(spell_syntax_error(line.message));
    // 'assign' and 'constructor' name glslang's node, not text the student wrote.
    if (!line.token.empty() && line.token != "assign" && line.token != "constructor") {
      // glslang quotes bytes as they are; a lone byte of a multi-byte
      // character would print as garbage, so the hints name it instead.
      std::string shown_token = has_non_ascii(line.token) ? std::string("non-ASCII character") : "'" + line.token + "'";
      message = shown_token + ": " + message;
    }

    if (line.located && static_cast<int>(line.string_index) != student_string) {
      diagnostic.message = std::string("in the three.js prelude (") + stage_name(stage) + " shader, line " +
                           std::to_string(line.line) + "): " + message;
      diagnostics.push_back(std::move(diagnostic));
      continue;
    }
    diagnostic.message = message;
    if (line.located && line.line > 0) {
      uint32_t student_line = line.line + source.first_line - 1;
      // "unexpected end of file" is reported one past the last line.
      if (student_line > last_line) {
        student_line = last_line;
      }
      diagnostic.line = student_line;
      diagnostic.source_line = student_line_text(source, student_line);
      std::string code_line = student_line_text(code, student_line);
      size_t at = std::string::npos;
      if (has_non_ascii(line.token)) {
        for (size_t k = 0; k < code_line.size(); ++k) {
          if (static_cast<unsigned char>(code_line[k]) >= 0x80) {
            at = k;
            break;
          }
        }
      } else {
        at = find_token(code_line, token_to_locate(line));
      }
      if (at != std::string::npos) {
        diagnostic.column = column_of_byte(diagnostic.source_line, at);
      }
    }
    diagnostics.push_back(std::move(diagnostic));
  }
  return diagnostics;
}

}  // namespace glint
