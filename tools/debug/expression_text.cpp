#include "tools/debug/expression_text.h"

#include <cctype>

#include "frontend/source_tokens.h"

namespace glint {

namespace {

bool identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool identifier_part(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string trimmed(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// One identifier of an expression: the bytes [begin, end), and whether a '.' precedes it.
struct Word {
  size_t begin = 0, end = 0;
  bool after_dot = false;
};

// Identifiers outside numbers (1.5e3 holds an 'e'), in order.
std::vector<Word> words(const std::string& text) {
  std::vector<Word> found;
  char previous = 0;  // the last character that is not a blank
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < text.size() &&
                                                        std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      // A number, exponent and suffix included.
      while (i < text.size() && (identifier_part(text[i]) || text[i] == '.' ||
                                 ((text[i] == '+' || text[i] == '-') && (text[i - 1] == 'e' || text[i - 1] == 'E')))) {
        ++i;
      }
      previous = '0';
      continue;
    }
    if (identifier_start(c)) {
      Word word;
      word.begin = i;
      while (i < text.size() && identifier_part(text[i])) ++i;
      word.end = i;
      word.after_dot = previous == '.';
      found.push_back(word);
      previous = 'a';
      continue;
    }
    if (c != ' ' && c != '\t') previous = c;
    ++i;
  }
  return found;
}

// The index of the bracket closing the one at `open`, or npos.
size_t closing(const std::string& text, size_t open) {
  int depth = 0;
  for (size_t i = open; i < text.size(); ++i) {
    if (text[i] == '(' || text[i] == '[') ++depth;
    if (text[i] == ')' || text[i] == ']') {
      if (--depth == 0) return i;
    }
  }
  return std::string::npos;
}

// Splits at the commas outside brackets.
std::vector<std::string> split_arguments(const std::string& text) {
  std::vector<std::string> parts;
  int depth = 0;
  size_t start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '(' || text[i] == '[') ++depth;
    if (text[i] == ')' || text[i] == ']') --depth;
    if (text[i] == ',' && depth == 0) {
      parts.push_back(trimmed(text.substr(start, i - start)));
      start = i + 1;
    }
  }
  const std::string last = trimmed(text.substr(start));
  if (!last.empty() || !parts.empty()) parts.push_back(last);
  return parts;
}

}  // namespace

std::vector<CallText> find_calls(const std::string& expression,
                                 const std::function<bool(const std::string&)>& is_function) {
  std::vector<CallText> calls;
  size_t covered = 0;  // calls inside an earlier call's arguments are its own
  for (const Word& word : words(expression)) {
    if (word.begin < covered || word.after_dot) continue;
    const std::string name = expression.substr(word.begin, word.end - word.begin);
    size_t open = word.end;
    while (open < expression.size() && (expression[open] == ' ' || expression[open] == '\t')) ++open;
    if (open >= expression.size() || expression[open] != '(' || !is_function(name)) continue;
    const size_t close = closing(expression, open);
    if (close == std::string::npos) continue;  // glslang names the missing parenthesis
    CallText call;
    call.begin = word.begin;
    call.end = close + 1;
    call.name = name;
    call.arguments = split_arguments(expression.substr(open + 1, close - open - 1));
    calls.push_back(call);
    covered = call.end;
  }
  return calls;
}

bool split_assignment(const std::string& expression, AssignmentText& assignment) {
  int depth = 0;
  for (size_t i = 0; i < expression.size(); ++i) {
    const char c = expression[i];
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (c != '=' || depth != 0) continue;
    const char before = i > 0 ? expression[i - 1] : 0;
    const char after = i + 1 < expression.size() ? expression[i + 1] : 0;
    if (after == '=') {
      ++i;  // ==
      continue;
    }
    if (before == '=' || before == '!' || before == '<' || before == '>') continue;
    const bool compound = before == '+' || before == '-' || before == '*' || before == '/';
    assignment.target = trimmed(expression.substr(0, compound ? i - 1 : i));
    assignment.operation = compound ? std::string(1, before) + "=" : "=";
    assignment.value = trimmed(expression.substr(i + 1));
    return true;
  }
  return false;
}

bool parse_target(const std::string& target, std::string& name, std::vector<Accessor>& accessors,
                  std::string& error) {
  const std::string text = trimmed(target);
  size_t i = 0;
  if (text.empty() || !identifier_start(text[0])) {
    error = "'" + text + "' is not a variable: set var NAME = EXPR (NAME.x, NAME[i] and NAME.field too).";
    return false;
  }
  while (i < text.size() && identifier_part(text[i])) ++i;
  name = text.substr(0, i);
  accessors.clear();
  while (i < text.size()) {
    if (text[i] == ' ' || text[i] == '\t') {
      ++i;
      continue;
    }
    if (text[i] == '.') {
      size_t end = ++i;
      while (end < text.size() && (text[end] == ' ' || text[end] == '\t')) ++end;
      i = end;
      while (end < text.size() && identifier_part(text[end])) ++end;
      if (end == i) break;
      accessors.push_back(Accessor{false, text.substr(i, end - i)});
      i = end;
      continue;
    }
    if (text[i] == '[') {
      const size_t close = closing(text, i);
      if (close == std::string::npos) break;
      accessors.push_back(Accessor{true, trimmed(text.substr(i + 1, close - i - 1))});
      i = close + 1;
      continue;
    }
    break;
  }
  if (i < text.size()) {
    error = "'" + text + "' is not a variable or a part of one (NAME, NAME.x, NAME[i], NAME.field), so it cannot be set.";
    return false;
  }
  return true;
}

std::vector<FileConstant> file_constants(const std::string& shader_text) {
  std::vector<FileConstant> constants;
  const std::vector<SourceToken> tokens = code_tokens(shader_text);
  const auto spelled = [&](size_t k) { return shader_text.substr(tokens[k].start, tokens[k].end - tokens[k].start); };
  int depth = 0;
  for (size_t k = 0; k < tokens.size(); ++k) {
    const std::string token = spelled(k);
    if (token == "{") ++depth;
    if (token == "}") --depth;
    if (depth != 0 || token != "const") continue;
    // const [precision] TYPE NAME = INITIALIZER (, NAME = INITIALIZER)* ;
    size_t end = k;
    int nesting = 0;
    while (end < tokens.size() && !(spelled(end) == ";" && nesting == 0)) {
      const std::string part = spelled(end);
      if (part == "(" || part == "[" || part == "{") ++nesting;
      if (part == ")" || part == "]" || part == "}") --nesting;
      ++end;
    }
    size_t at = k + 1;
    while (at < end && (spelled(at) == "highp" || spelled(at) == "mediump" || spelled(at) == "lowp")) ++at;
    ++at;  // the type
    while (at + 1 < end && spelled(at + 1) == "=") {
      FileConstant constant;
      constant.name = spelled(at);
      size_t last = at + 2;
      nesting = 0;
      while (last < end && !(spelled(last) == "," && nesting == 0)) {
        const std::string part = spelled(last);
        if (part == "(" || part == "[") ++nesting;
        if (part == ")" || part == "]") --nesting;
        ++last;
      }
      if (last == at + 2) break;
      constant.initializer = shader_text.substr(tokens[at + 2].start, tokens[last - 1].end - tokens[at + 2].start);
      constants.push_back(constant);
      at = last + 1;
    }
    k = end;
  }
  return constants;
}

std::string substitute_constants(const std::string& expression, const std::vector<FileConstant>& constants,
                                 const std::function<bool(const std::string&)>& shadowed) {
  std::string text = expression;
  // A constant's initializer names only constants declared before it, so a few rounds reach the bottom.
  for (int round = 0; round < 16; ++round) {
    std::string rewritten;
    size_t copied = 0;
    bool changed = false;
    for (const Word& word : words(text)) {
      if (word.after_dot) continue;
      const std::string name = text.substr(word.begin, word.end - word.begin);
      const FileConstant* found = nullptr;
      for (const FileConstant& constant : constants) {
        if (constant.name == name) found = &constant;
      }
      if (found == nullptr || shadowed(name)) continue;
      rewritten += text.substr(copied, word.begin - copied) + "(" + found->initializer + ")";
      copied = word.end;
      changed = true;
    }
    if (!changed) break;
    text = rewritten + text.substr(copied);
  }
  return text;
}

std::vector<std::string> expression_names(const std::string& expression) {
  std::vector<std::string> names;
  for (const Word& word : words(expression)) {
    if (!word.after_dot) names.push_back(expression.substr(word.begin, word.end - word.begin));
  }
  return names;
}

}  // namespace glint
