// Reading shader files and HTML pages, and printing diagnostics.
//
// Non-ASCII text (students' Japanese comments) passes through untouched:
// glslang 12 accepts any bytes inside // and /* */ comments (checked with
// glslang 12.0.0 on UTF-8 comments in line, block and preprocessor-line
// comments), so no byte needs replacing. Outside comments glslang rejects
// them with "unexpected token", which add_hints explains.
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "frontend/frontend.h"

namespace glint {

namespace {

constexpr size_t kMaxSourceBytes = 4u * 1024u * 1024u;

std::string read_file_bytes(const std::string& path) {
  std::error_code ignored;
  // A directory opens as a stream on Linux; say what it is instead.
  if (std::filesystem::is_directory(path, ignored)) {
    throw SourceError("cannot read '" + path + "': " + std::strerror(EISDIR));
  }
  errno = 0;
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    int error = errno;
    throw SourceError("cannot read '" + path + "': " + std::strerror(error != 0 ? error : ENOENT));
  }
  stream.seekg(0, std::ios::end);
  std::streamoff size = stream.tellg();
  if (size < 0) {
    throw SourceError("cannot read '" + path + "': cannot tell its size");
  }
  if (static_cast<uint64_t>(size) > kMaxSourceBytes) {
    throw SourceError("'" + path + "' is " + std::to_string(size / (1024 * 1024)) +
                      " MiB; a shader source may be at most 4 MiB");
  }
  stream.seekg(0, std::ios::beg);
  std::string bytes(static_cast<size_t>(size), '\0');
  if (size > 0 && !stream.read(bytes.data(), size)) {
    throw SourceError("cannot read '" + path + "': read failed");
  }
  return bytes;
}

// Strips a UTF-8 byte order mark, turns CRLF and lone CR into LF, and
// refuses what is clearly not text, so later stages see only clean lines.
std::string normalize_text(const std::string& bytes, const std::string& name) {
  size_t start = 0;
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF &&
      static_cast<unsigned char>(bytes[1]) == 0xBB && static_cast<unsigned char>(bytes[2]) == 0xBF) {
    start = 3;
  }
  if (bytes.size() >= 2 && ((static_cast<unsigned char>(bytes[0]) == 0xFF && static_cast<unsigned char>(bytes[1]) == 0xFE) ||
                            (static_cast<unsigned char>(bytes[0]) == 0xFE && static_cast<unsigned char>(bytes[1]) == 0xFF))) {
    throw SourceError("'" + name + "' is UTF-16 text; save it as UTF-8");
  }
  std::string text;
  text.reserve(bytes.size() - start);
  uint32_t line = 1;
  size_t control_bytes = 0;
  for (size_t i = start; i < bytes.size(); ++i) {
    unsigned char byte = static_cast<unsigned char>(bytes[i]);
    if (byte == 0) {
      throw SourceError("'" + name + "' is not a text file (NUL byte on line " + std::to_string(line) + ")");
    }
    if (byte == '\r') {
      text += '\n';
      ++line;
      if (i + 1 < bytes.size() && bytes[i + 1] == '\n') {
        ++i;
      }
      continue;
    }
    if (byte == '\n') {
      ++line;
    } else if (byte < 0x20 && byte != '\t' && byte != '\f' && byte != '\v') {
      ++control_bytes;
    }
    text += static_cast<char>(byte);
  }
  // A few stray control characters are a typo; many mean a binary file.
  if (control_bytes > 8 && control_bytes * 100 > text.size()) {
    throw SourceError("'" + name + "' is not a text file (it is full of control bytes)");
  }
  return text;
}

// Display width of a code point in a terminal: East Asian wide and
// full-width characters take two columns.
int display_width(uint32_t code_point) {
  if (code_point == 0x200B || (code_point >= 0x0300 && code_point <= 0x036F)) {
    return 0;
  }
  bool wide = (code_point >= 0x1100 && code_point <= 0x115F) || (code_point >= 0x2E80 && code_point <= 0x303E) ||
              (code_point >= 0x3041 && code_point <= 0x33FF) || (code_point >= 0x3400 && code_point <= 0x4DBF) ||
              (code_point >= 0x4E00 && code_point <= 0x9FFF) || (code_point >= 0xA000 && code_point <= 0xA4CF) ||
              (code_point >= 0xAC00 && code_point <= 0xD7A3) || (code_point >= 0xF900 && code_point <= 0xFAFF) ||
              (code_point >= 0xFE30 && code_point <= 0xFE4F) || (code_point >= 0xFF00 && code_point <= 0xFF60) ||
              (code_point >= 0xFFE0 && code_point <= 0xFFE6) || (code_point >= 0x1F300 && code_point <= 0x1F64F) ||
              (code_point >= 0x1F900 && code_point <= 0x1F9FF) || (code_point >= 0x20000 && code_point <= 0x3FFFD);
  return wide ? 2 : 1;
}

// Decodes the UTF-8 character at `i` and advances `i`; invalid bytes decode
// as themselves, one byte each.
uint32_t next_code_point(const std::string& text, size_t& i) {
  unsigned char lead = static_cast<unsigned char>(text[i]);
  int length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 1;
  if (i + length > text.size()) {
    length = 1;
  }
  uint32_t code_point = length == 1 ? lead : length == 2 ? (lead & 0x1F) : length == 3 ? (lead & 0x0F) : (lead & 0x07);
  for (int k = 1; k < length; ++k) {
    unsigned char byte = static_cast<unsigned char>(text[i + k]);
    if ((byte & 0xC0) != 0x80) {
      length = 1;
      code_point = lead;
      break;
    }
    code_point = (code_point << 6) | (byte & 0x3F);
  }
  i += length;
  return code_point;
}

constexpr int kTabStop = 8;  // what a terminal shows for a tab

// The line as a terminal shows it (tabs expanded), and the caret line with
// the caret under character `column` of the line.
void render_source_and_caret(const std::string& line, uint32_t column, std::string& shown, std::string& caret) {
  int width = 0;
  uint32_t character = 1;
  int caret_at = -1;
  for (size_t i = 0; i < line.size(); ++character) {
    if (character == column) {
      caret_at = width;
    }
    size_t begin = i;
    uint32_t code_point = next_code_point(line, i);
    if (code_point == '\t') {
      int spaces = kTabStop - width % kTabStop;
      shown.append(static_cast<size_t>(spaces), ' ');
      width += spaces;
    } else {
      shown.append(line, begin, i - begin);
      width += display_width(code_point);
    }
  }
  if (caret_at < 0) {
    // The column is past the end, e.g. where a missing ';' belongs.
    caret_at = width + static_cast<int>(column > character ? column - character : 0);
  }
  caret = std::string(static_cast<size_t>(caret_at), ' ') + "^";
}

}  // namespace

uint32_t column_of_byte(const std::string& line, size_t byte) {
  uint32_t column = 1;
  for (size_t i = 0; i < line.size() && i < byte;) {
    next_code_point(line, i);
    ++column;
  }
  return column;
}

size_t byte_of_column(const std::string& line, uint32_t column) {
  size_t i = 0;
  for (uint32_t character = 1; character < column && i < line.size(); ++character) {
    next_code_point(line, i);
  }
  return i;
}

std::string student_line_text(const ShaderSource& source, uint32_t line) {
  if (line < source.first_line) {
    return "";
  }
  uint32_t wanted = line - source.first_line;  // 0-based line of the text
  size_t begin = 0;
  for (uint32_t current = 0; current < wanted; ++current) {
    size_t newline = source.text.find('\n', begin);
    if (newline == std::string::npos) {
      return "";
    }
    begin = newline + 1;
  }
  size_t end = source.text.find('\n', begin);
  std::string text = source.text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
  if (wanted == 0 && source.first_column > 1) {
    text = std::string(source.first_column - 1, ' ') + text;
  }
  return text;
}

uint32_t last_student_line(const ShaderSource& source) {
  uint32_t newlines = 0;
  for (char c : source.text) {
    newlines += c == '\n' ? 1 : 0;
  }
  // A final newline does not start a line of its own.
  if (!source.text.empty() && source.text.back() == '\n' && newlines > 0) {
    --newlines;
  }
  return source.first_line + newlines;
}

std::string blank_comments(const std::string& text) {
  std::string code = text;
  enum class State { Code, LineComment, BlockComment } state = State::Code;
  for (size_t i = 0; i < code.size(); ++i) {
    char c = code[i];
    switch (state) {
      case State::Code:
        if (c == '/' && i + 1 < code.size() && code[i + 1] == '/') {
          state = State::LineComment;
          code[i] = ' ';
        } else if (c == '/' && i + 1 < code.size() && code[i + 1] == '*') {
          state = State::BlockComment;
          code[i] = ' ';
          code[++i] = ' ';
        }
        break;
      case State::LineComment:
        if (c == '\n') {
          state = State::Code;
        } else {
          code[i] = ' ';
        }
        break;
      case State::BlockComment:
        if (c == '*' && i + 1 < code.size() && code[i + 1] == '/') {
          code[i] = ' ';
          code[++i] = ' ';
          state = State::Code;
        } else if (c != '\n') {
          code[i] = ' ';
        }
        break;
    }
  }
  return code;
}

std::string format_diagnostic(const Diagnostic& diagnostic) {
  const char* severity = diagnostic.severity == Diagnostic::Severity::Error     ? "error"
                         : diagnostic.severity == Diagnostic::Severity::Warning ? "warning"
                                                                                : "note";
  std::string out = diagnostic.file.empty() ? std::string("<shader>") : diagnostic.file;
  if (diagnostic.line != 0) {
    out += ":" + std::to_string(diagnostic.line);
    if (diagnostic.column != 0) {
      out += ":" + std::to_string(diagnostic.column);
    }
  }
  out += std::string(": ") + severity + ": " + diagnostic.message + "\n";
  if (diagnostic.line != 0 && !diagnostic.source_line.empty()) {
    std::string shown, caret;
    render_source_and_caret(diagnostic.source_line, diagnostic.column, shown, caret);
    out += shown + "\n";
    if (diagnostic.column != 0) {
      out += caret + "\n";
    }
  }
  if (!diagnostic.hint.empty()) {
    out += "  hint: " + diagnostic.hint + "\n";
  }
  return out;
}

ShaderSource load_shader_file(const std::string& path) {
  ShaderSource source;
  source.file = path;
  source.text = normalize_text(read_file_bytes(path), path);
  return source;
}

namespace {

// One <script> element of a page.
struct ScriptBlock {
  std::string id;           // "" when it has none
  std::string type;         // lowercased, trimmed
  std::string text;
  uint32_t first_line = 1;  // of the text, in the page
  uint32_t first_column = 1;
};

bool starts_with_ignoring_case(const std::string& text, size_t at, const char* word) {
  size_t length = std::strlen(word);
  if (at + length > text.size()) {
    return false;
  }
  for (size_t k = 0; k < length; ++k) {
    if (std::tolower(static_cast<unsigned char>(text[at + k])) != word[k]) {
      return false;
    }
  }
  return true;
}

std::string lowercase_trimmed(const std::string& value) {
  size_t begin = value.find_first_not_of(" \t\n\f");
  size_t end = value.find_last_not_of(" \t\n\f");
  if (begin == std::string::npos) {
    return "";
  }
  std::string out = value.substr(begin, end - begin + 1);
  for (char& c : out) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

bool is_attribute_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\f'; }

// Reads the attributes of a start tag from `i` (just after "<script") up to
// and past its '>'. HTML allows any order, quotes "…", '…' or none.
void read_attributes(const std::string& page, size_t& i, std::string& id, std::string& type, bool& found_id) {
  while (i < page.size() && page[i] != '>') {
    if (is_attribute_space(page[i]) || page[i] == '/') {
      ++i;
      continue;
    }
    size_t name_begin = i;
    while (i < page.size() && !is_attribute_space(page[i]) && page[i] != '=' && page[i] != '>' && page[i] != '/') {
      ++i;
    }
    std::string name = lowercase_trimmed(page.substr(name_begin, i - name_begin));
    while (i < page.size() && is_attribute_space(page[i])) {
      ++i;
    }
    std::string value;
    if (i < page.size() && page[i] == '=') {
      ++i;
      while (i < page.size() && is_attribute_space(page[i])) {
        ++i;
      }
      if (i < page.size() && (page[i] == '"' || page[i] == '\'')) {
        char quote = page[i++];
        size_t close = page.find(quote, i);
        if (close == std::string::npos) {
          close = page.size();
        }
        value = page.substr(i, close - i);
        i = close < page.size() ? close + 1 : close;
      } else {
        size_t value_begin = i;
        while (i < page.size() && !is_attribute_space(page[i]) && page[i] != '>') {
          ++i;
        }
        value = page.substr(value_begin, i - value_begin);
      }
    }
    // HTML keeps the first of duplicated attributes.
    if (name == "id" && !found_id) {
      id = value;
      found_id = true;
    } else if (name == "type" && type.empty()) {
      type = lowercase_trimmed(value);
    }
  }
  if (i < page.size()) {
    ++i;  // past '>'
  }
}

// Line and column (1-based, in characters) of byte `at`, counting from a
// known earlier position so the whole scan stays linear.
struct PagePosition {
  size_t byte = 0;
  uint32_t line = 1;
  size_t line_start = 0;
};

void advance_position(const std::string& page, PagePosition& position, size_t to) {
  for (; position.byte < to; ++position.byte) {
    if (page[position.byte] == '\n') {
      ++position.line;
      position.line_start = position.byte + 1;
    }
  }
}

std::vector<ScriptBlock> find_script_blocks(const std::string& page) {
  std::vector<ScriptBlock> blocks;
  PagePosition position;
  size_t i = 0;
  while (i < page.size()) {
    size_t open = page.find('<', i);
    if (open == std::string::npos) {
      break;
    }
    // A commented-out block is not an element: getElementById never sees it.
    if (page.compare(open, 4, "<!--") == 0) {
      size_t close = page.find("-->", open + 4);
      i = close == std::string::npos ? page.size() : close + 3;
      continue;
    }
    if (!starts_with_ignoring_case(page, open + 1, "script") || open + 7 >= page.size() ||
        !(is_attribute_space(page[open + 7]) || page[open + 7] == '>' || page[open + 7] == '/')) {
      i = open + 1;
      continue;
    }
    ScriptBlock block;
    bool found_id = false;
    size_t cursor = open + 7;
    read_attributes(page, cursor, block.id, block.type, found_id);
    // Script text is raw: it ends at the first "</script", whatever follows.
    size_t end = cursor;
    while (true) {
      end = page.find("</", end);
      if (end == std::string::npos || starts_with_ignoring_case(page, end + 2, "script")) {
        break;
      }
      end += 2;
    }
    if (end == std::string::npos) {
      end = page.size();
    }
    advance_position(page, position, cursor);
    block.first_line = position.line;
    block.first_column = column_of_byte(page.substr(position.line_start, cursor - position.line_start), cursor - position.line_start);
    block.text = page.substr(cursor, end - cursor);
    blocks.push_back(std::move(block));
    i = end;
  }
  return blocks;
}

bool is_vertex_block(const ScriptBlock& block) { return block.type == "x-shader/x-vertex"; }
bool is_fragment_block(const ScriptBlock& block) { return block.type == "x-shader/x-fragment"; }

// An id as it may appear in a one-line message.
std::string printable(const std::string& id) {
  std::string out;
  for (char c : id) {
    out += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  }
  return out;
}

std::string quoted_ids(const std::vector<const ScriptBlock*>& blocks) {
  std::string list;
  for (const ScriptBlock* block : blocks) {
    list += (list.empty() ? "" : ", ") + (block->id.empty() ? std::string("no id") : printable(block->id));
  }
  return list;
}

std::string count_phrase(size_t count, const char* what, const std::vector<const ScriptBlock*>& blocks) {
  if (count == 0) {
    return std::string("no ") + what + " shader";
  }
  return std::to_string(count) + " " + what + (count == 1 ? " shader" : " shaders") + " (" + quoted_ids(blocks) + ")";
}

ShaderSource source_from_block(const std::string& page_name, const ScriptBlock& block) {
  ShaderSource source;
  source.file = page_name;
  source.text = block.text;
  source.first_line = block.first_line;
  source.first_column = block.first_column;
  source.id = block.id;
  return source;
}

std::string trimmed(const std::string& value) {
  size_t begin = value.find_first_not_of(" \t");
  size_t end = value.find_last_not_of(" \t");
  return begin == std::string::npos ? "" : value.substr(begin, end - begin + 1);
}

}  // namespace

ShaderPair load_page(const std::string& page_with_ids) {
  // The ids follow the last '#' after the last '/', so a directory name may hold a '#'.
  size_t slash = page_with_ids.find_last_of('/');
  size_t hash = page_with_ids.find('#', slash == std::string::npos ? 0 : slash + 1);
  std::string page_name = page_with_ids.substr(0, hash);
  std::string page = normalize_text(read_file_bytes(page_name), page_name);
  std::vector<ScriptBlock> blocks = find_script_blocks(page);

  std::vector<const ScriptBlock*> vertex_blocks, fragment_blocks;
  for (const ScriptBlock& block : blocks) {
    if (is_vertex_block(block)) {
      vertex_blocks.push_back(&block);
    } else if (is_fragment_block(block)) {
      fragment_blocks.push_back(&block);
    }
  }
  std::string inventory = page_name + " has " + count_phrase(vertex_blocks.size(), "vertex", vertex_blocks) + " and " +
                          count_phrase(fragment_blocks.size(), "fragment", fragment_blocks);

  if (hash == std::string::npos) {
    if (vertex_blocks.size() == 1 && fragment_blocks.size() == 1) {
      return ShaderPair{source_from_block(page_name, *vertex_blocks[0]), source_from_block(page_name, *fragment_blocks[0])};
    }
    if (vertex_blocks.empty() && fragment_blocks.empty()) {
      throw SourceError(page_name +
                        " has no <script type=\"x-shader/x-vertex\"> or <script type=\"x-shader/x-fragment\"> block");
    }
    if (vertex_blocks.empty() || fragment_blocks.empty()) {
      throw SourceError(inventory + ": a page needs one vertex and one fragment shader");
    }
    throw SourceError(inventory + ": choose one pair with " + page_name + "#VERT_ID,FRAG_ID");
  }

  std::string ids = page_with_ids.substr(hash + 1);
  size_t comma = ids.find(',');
  if (comma == std::string::npos || trimmed(ids.substr(0, comma)).empty() || trimmed(ids.substr(comma + 1)).empty()) {
    throw SourceError("'" + page_with_ids + "': name two script ids, " + page_name + "#VERT_ID,FRAG_ID (" + inventory + ")");
  }
  std::string first_id = trimmed(ids.substr(0, comma));
  std::string second_id = trimmed(ids.substr(comma + 1));

  // getElementById returns the first element with the id.
  auto find_block = [&](const std::string& id) -> const ScriptBlock* {
    for (const ScriptBlock& block : blocks) {
      if (block.id == id) {
        return &block;
      }
    }
    throw SourceError(page_name + " has no script with id '" + printable(id) + "' (" + inventory + ")");
  };
  const ScriptBlock* vertex = find_block(first_id);
  const ScriptBlock* fragment = find_block(second_id);
  // Accept the ids in either order: the script types say which is which.
  if (is_fragment_block(*vertex) && is_vertex_block(*fragment)) {
    std::swap(vertex, fragment);
  }
  for (const ScriptBlock* block : {vertex, fragment}) {
    if (!is_vertex_block(*block) && !is_fragment_block(*block)) {
      throw SourceError("script '" + printable(block->id) + "' in " + page_name + " is not a shader (type '" + printable(block->type) +
                        "'; expected x-shader/x-vertex or x-shader/x-fragment)");
    }
  }
  if (!is_vertex_block(*vertex) || !is_fragment_block(*fragment)) {
    const ScriptBlock* odd = is_vertex_block(*vertex) ? fragment : vertex;
    throw SourceError("'" + printable(first_id) + "' and '" + printable(second_id) + "' in " + page_name + " are both " +
                      (is_vertex_block(*odd) ? "vertex" : "fragment") + " shaders (" + inventory + ")");
  }
  return ShaderPair{source_from_block(page_name, *vertex), source_from_block(page_name, *fragment)};
}

ShaderSource load_page_block(const std::string& page_name, const std::string& id) {
  std::string page = normalize_text(read_file_bytes(page_name), page_name);
  std::vector<ScriptBlock> blocks = find_script_blocks(page);
  std::vector<const ScriptBlock*> shader_blocks;
  for (const ScriptBlock& block : blocks) {
    if (is_vertex_block(block) || is_fragment_block(block)) shader_blocks.push_back(&block);
  }
  // getElementById returns the first element with the id.
  for (const ScriptBlock* block : shader_blocks) {
    if (block->id == id) return source_from_block(page_name, *block);
  }
  throw SourceError(page_name + " has no shader script with id '" + printable(id) + "' (its shader ids: " +
                    (shader_blocks.empty() ? std::string("none") : quoted_ids(shader_blocks)) + ")");
}

}  // namespace glint
