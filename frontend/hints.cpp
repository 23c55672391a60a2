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
//   'in for stage inputs' : not supported for this version or the enabled extensions
//   'varying' : Reserved word.      (then: no longer supported in es profile; removed in version 300)
//   #version: versions 300, 310, and 320 require specifying the 'es' profile
// glslang 12 never says "No precision specified for (float)" (that is
// ANGLE's wording, what a browser shows); both are matched.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "frontend/hint_names.h"

namespace glint {

namespace {

std::string trim_copy(const std::string& text) {
  size_t begin = text.find_first_not_of(" \t");
  size_t end = text.find_last_not_of(" \t");
  return begin == std::string::npos ? "" : text.substr(begin, end - begin + 1);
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

void hint_read_only(Diagnostic& diagnostic, const std::string& code, Stage stage) {
  const std::string& message = diagnostic.message;
  size_t open = message.find('"');
  size_t close = open == std::string::npos ? open : message.find('"', open + 1);
  if (close == std::string::npos) {
    return;
  }
  std::string name = message.substr(open + 1, close - open - 1);
  std::string type = declared_type(code, name);
  // GLSL ES 1.00 §4.1.7: a sampler can only be a uniform or a parameter, never a local.
  std::string copy = type.rfind("sampler", 0) == 0
                         ? "choose another texture in the material's uniforms instead"
                         : "copy it into a local and change that, e.g. " + (type.empty() ? std::string("vec3") : type) +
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

// The declaration on `code_line` that starts with the word `keyword`, with
// that word replaced by `replacement` ("in vec3 v;" -> "varying vec3 v;"),
// or "" when the line holds none. Moves the caret to the keyword.
std::string redeclared_with(Diagnostic& diagnostic, const std::string& code_line, const std::string& keyword,
                            const std::string& replacement) {
  for (size_t at = code_line.find(keyword); at != std::string::npos; at = code_line.find(keyword, at + 1)) {
    size_t end = at + keyword.size();
    if (!is_whole_word(code_line, at, keyword.size())) {
      continue;
    }
    diagnostic.column = column_of_byte(diagnostic.source_line, at);
    size_t semicolon = code_line.find(';', end);
    if (semicolon == std::string::npos) {
      return "";
    }
    return replacement + code_line.substr(end, semicolon + 1 - end);
  }
  return "";
}

// The variable a declaration such as "out vec4 fragColor;" declares.
std::string declared_name(const std::string& declaration) {
  size_t end = declaration.find_last_of(";[=,");
  size_t last = declaration.find_last_not_of(" \t", end == std::string::npos ? std::string::npos : end - 1);
  if (last == std::string::npos || !is_identifier_char(declaration[last])) {
    return "";
  }
  size_t first = last;
  while (first > 0 && is_identifier_char(declaration[first - 1])) {
    --first;
  }
  return declaration.substr(first, last - first + 1);
}

const char* const kWebGl1 = "three.js r92 draws with WebGL 1, whose GLSL ES 1.00 ";

// GLSL ES 1.00 names in a shader that says '#version 300 es', and GLSL ES
// 3.00 words in one without it (three.js r92 compiles only GLSL ES 1.00):
// glslang reports a name it does not know; the message says which version
// lacks it and the hint how to write it in either. False when the
// diagnostic is about something else.
bool hint_version_mismatch(Diagnostic& diagnostic, const ShaderText& shader, const std::string& code_line) {
  const std::string& message = diagnostic.message;
  const std::string name = quoted_name(message);
  const bool vertex = shader.stage == Stage::Vertex;
  if (shader.version >= 300) {
    const std::string cause = "; GLSL ES 3.00, which '#version 300 es' on line " + std::to_string(shader.version_line) +
                              " selects, has no ";
    const std::string delete_version = "delete the '#version 300 es' line; to stay with GLSL ES 3.00, ";
    static const std::pair<const char*, const char*> kLookups[] = {
        {"texture2D", "texture"}, {"texture2DProj", "textureProj"}, {"texture2DLod", "textureLod"},
        {"texture2DProjLod", "textureProjLod"}, {"textureCube", "texture"}, {"textureCubeLod", "textureLod"}};
    if (message.find("undeclared identifier") != std::string::npos && (name == "gl_FragColor" || name == "gl_FragData")) {
      diagnostic.message += cause + name;
      diagnostic.hint = kWebGl1 + std::string("has ") + name + ": " + delete_version +
                        "declare `out vec4 fragColor;` and write fragColor instead of " +
                        (name == "gl_FragData" ? "gl_FragData[0]" : "gl_FragColor");
      return true;
    }
    for (const auto& [old_name, new_name] : kLookups) {
      if (name == old_name && message.find("no matching overloaded function") != std::string::npos) {
        diagnostic.message += cause + name + "()";
        diagnostic.hint = kWebGl1 + std::string("has ") + name + "(): " + delete_version + "call " + new_name + "() instead";
        return true;
      }
    }
    if ((name == "varying" || name == "attribute") && message.find("Reserved word") != std::string::npos) {
      const std::string keyword = name == "attribute" || !vertex ? "in" : "out";
      const std::string declaration = redeclared_with(diagnostic, code_line, name, keyword);
      diagnostic.message = "'" + name + "': reserved word" + cause + name;
      diagnostic.hint = kWebGl1 + std::string("has ") + name + ": " + delete_version + "write " +
                        (declaration.empty() ? "'" + keyword + "' instead" : "`" + declaration + "` instead");
      return true;
    }
    return false;
  }
  const std::string cause = " GLSL ES 3.00, and without '#version 300 es' this shader is GLSL ES 1.00";
  const bool input = name == "in for stage inputs";
  if (input || name == "out for stage outputs") {
    const std::string keyword = input ? "in" : "out";
    diagnostic.message = "'" + keyword + "': not supported for this version; 'in' and 'out' declarations are" + cause;
    if (!vertex && !input) {
      const std::string variable = declared_name(redeclared_with(diagnostic, code_line, keyword, ""));
      diagnostic.hint = kWebGl1 + std::string("writes its colour to the built-in gl_FragColor: delete this line and "
                                              "write gl_FragColor where you wrote ") +
                        (variable.empty() ? std::string("this output") : variable);
      return true;
    }
    const std::string qualifier = vertex && input ? "attribute" : "varying";
    const std::string declaration = redeclared_with(diagnostic, code_line, keyword, qualifier);
    diagnostic.hint = kWebGl1 + std::string("declares a ") + (vertex ? "vertex" : "fragment") + " shader's " +
                      (input ? "inputs" : "outputs") + " as " + qualifier + "s: write " +
                      (declaration.empty() ? "'" + qualifier + "' instead" : "`" + declaration + "`");
    const PreludeName* prelude = find_prelude_name(declared_name(declaration));
    if (vertex && input && prelude != nullptr && prelude->vertex) {
      diagnostic.hint += ", or for a ShaderMaterial delete the line: three.js declares '" +
                         std::string(prelude->declaration) + "' already";
    } else if (!vertex) {
      diagnostic.hint += " (the vertex shader declares it as a varying too)";
    }
    return true;
  }
  static const std::pair<const char*, const char*> kLookups[] = {
      {"texture", "texture2D"}, {"textureProj", "texture2DProj"}, {"textureLod", "texture2DLod"}};
  for (const auto& [new_name, old_name] : kLookups) {
    if (name == new_name && message.find("no matching overloaded function") != std::string::npos) {
      // texture( sampler, ... ): a samplerCube argument needs textureCube. The column is the call's
      // (a byte offset of source_line is one of the comment-free line too).
      size_t call = diagnostic.column == 0 ? std::string::npos : byte_of_column(diagnostic.source_line, diagnostic.column);
      size_t argument = call >= code_line.size() ? std::string::npos : code_line.find_first_not_of(" \t(", call + name.size());
      size_t argument_end = argument;
      while (argument_end < code_line.size() && is_identifier_char(code_line[argument_end])) {
        ++argument_end;
      }
      const bool cube = argument != std::string::npos &&
                        declared_type(shader.code, code_line.substr(argument, argument_end - argument)) == "samplerCube";
      const std::string replacement = cube ? (name == "textureLod" ? "textureCubeLod" : "textureCube") : old_name;
      diagnostic.message += "; " + name + "() is" + cause;
      diagnostic.hint = kWebGl1 + std::string("has no ") + name + "(): call " + replacement + "() instead";
      return true;
    }
  }
  return false;
}

}  // namespace

void add_hints(std::vector<Diagnostic>& diagnostics, const ShaderSource& source, Stage stage) {
  ShaderSource code = source;
  code.text = blank_comments(source.text);
  std::vector<FunctionSpan> functions = find_functions(code.text, source.first_line);
  const VersionDirective directive = find_version_directive(source.text);
  const uint32_t version_line =
      directive.line_length == 0 ? 0 : line_of_offset(source.text, directive.line_length - 1, source.first_line);
  const ShaderText shader{code.text, functions, stage, directive.version >= 300 ? 300 : 100, version_line};

  // An undeclared name (or an unknown function) makes glslang report every
  // expression around it as well; only the first message on the line says
  // what is wrong.
  std::vector<uint32_t> undeclared_lines, version_lines;
  std::vector<Diagnostic> kept;
  for (Diagnostic& diagnostic : diagnostics) {
    bool cascaded = diagnostic.severity == Diagnostic::Severity::Error && diagnostic.line != 0 &&
                    std::find(undeclared_lines.begin(), undeclared_lines.end(), diagnostic.line) != undeclared_lines.end() &&
                    (diagnostic.message.find("no matching overloaded function") != std::string::npos ||
                     diagnostic.message.find("wrong operand types") != std::string::npos ||
                     diagnostic.message.find("cannot convert") != std::string::npos ||
                     diagnostic.message.find("'scalar swizzle'") != std::string::npos);
    // A word of the other GLSL version gets a second message on its line.
    bool version_repeat = diagnostic.line != 0 &&
                          std::find(version_lines.begin(), version_lines.end(), diagnostic.line) != version_lines.end() &&
                          (diagnostic.message.find("no longer supported in es profile") != std::string::npos ||
                           diagnostic.message.find("'fragment shader output'") != std::string::npos);
    if (cascaded || version_repeat) {
      continue;
    }
    if (diagnostic.message.find("Reserved word") != std::string::npos ||
        diagnostic.message.find("for stage outputs") != std::string::npos) {
      version_lines.push_back(diagnostic.line);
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
      if (diagnostic.line == 0 && diagnostic.message.find("require specifying the 'es' profile") != std::string::npos) {
        diagnostic.hint = "write '#version 300 es' for GLSL ES 3.00, or delete the line: three.js r92 (WebGL 1) "
                          "uses GLSL ES 1.00, which needs no #version";
      } else if (diagnostic.line == 0 && diagnostic.message.find("#version") != std::string::npos) {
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
    if (hint_version_mismatch(diagnostic, shader, code_line)) {
      continue;
    }
    if (message.find("undeclared identifier") != std::string::npos && !name.empty()) {
      diagnostic.hint = undeclared_hint(name, diagnostic.line, shader);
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
      } else if (is_builtin_function(name, shader.version)) {
        diagnostic.hint = has_integer_literal(code_line)
                              ? "GLSL ES never converts int to float: write 2.0 rather than 2 in the arguments"
                              : "the arguments do not fit any form of " + name + "(): check their types and count";
      } else {
        std::string similar = similar_function(name, shader);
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
