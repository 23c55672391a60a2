#include "frontend/probe_rewrite.h"

#include <map>
#include <vector>

#include "frontend/source_tokens.h"

namespace glint {

namespace {

size_t offset_of(const std::string& text, uint32_t line, uint32_t column) {
  size_t offset = 0;
  for (uint32_t current = 1; current < line; ++current) {
    offset = text.find('\n', offset);
    if (offset == std::string::npos) throw ProbeRewriteError("line " + std::to_string(line) + " is past the shader");
    ++offset;
  }
  offset += column > 0 ? column - 1 : 0;
  if (offset >= text.size()) throw ProbeRewriteError("line " + std::to_string(line) + " column " +
                                                     std::to_string(column) + " is past the shader");
  return offset;
}

}  // namespace

void rewrite_for_probe(EditedText& edited, const ProbePoint& point) {
  const std::string text = edited.text();
  const std::vector<SourceToken> tokens = code_tokens(text);
  const auto spelled = [&](size_t index) {
    return text.substr(tokens[index].start, tokens[index].end - tokens[index].start);
  };

  // The student's main: `void main (`, then its body's braces.
  size_t main_token = tokens.size();
  for (size_t i = 1; i + 1 < tokens.size(); ++i)
    if (spelled(i) == "main" && spelled(i - 1) == "void" && spelled(i + 1) == "(") main_token = i;
  if (main_token == tokens.size()) throw ProbeRewriteError("the shader has no 'void main(' to run the probe from");
  size_t body_open = main_token + 1;
  while (body_open < tokens.size() && spelled(body_open) != "{" && spelled(body_open) != ";") ++body_open;
  if (body_open == tokens.size() || spelled(body_open) != "{")
    throw ProbeRewriteError("main has no body the probe can find");
  size_t body_close = body_open;
  for (int depth = 0; body_close < tokens.size(); ++body_close) {
    const std::string token = spelled(body_close);
    if (token == "{") ++depth;
    if (token == "}" && --depth == 0) break;
  }

  // Edits by offset in the original text; applied from the end backwards.
  std::multimap<size_t, std::pair<size_t, std::string>, std::greater<size_t>> edits;  // offset -> (erase, insert)
  edits.emplace(tokens[main_token].start, std::make_pair(4, std::string("glint_student_main")));
  for (size_t i = body_open; i < body_close && i < tokens.size() && !point.keep_discard; ++i)
    if (spelled(i) == "discard") edits.emplace(tokens[i].start, std::make_pair(7, std::string("return")));

  const std::string executions = kProbeExecutions;
  std::string store = std::string(" ") + kProbeVariable + " = " + point.capture + ";";
  if (point.execution > 0 && point.line != 0)
    store = " { " + executions + " += 1; if (" + executions + " == " + std::to_string(point.execution) + ")" + store +
            " }";
  std::string new_main = "\nvoid main() { " + std::string(kProbeVariable) + " = vec4(0.0); " + executions + " = 0;";
  if (!point.prologue.empty()) new_main += " " + point.prologue;
  if (point.at_end_of_main) {
    if (point.line != 0) throw ProbeRewriteError("a probe at the end of main names no line");
    if (body_close == tokens.size()) throw ProbeRewriteError("main has no closing brace the probe can find");
    edits.emplace(tokens[body_close].start, std::make_pair(0, store + " "));
  } else if (point.line == 0) {
    new_main += store;
  }
  new_main += " glint_student_main(); " + point.output + " = " + std::string(kProbeVariable) + "; }\n";

  if (point.line != 0) {
    const size_t start = offset_of(text, point.line, point.column);
    size_t first = 0;
    while (first < tokens.size() && tokens[first].end <= start) ++first;
    if (first == tokens.size() || tokens[first].start > start)
      throw ProbeRewriteError("no statement starts at line " + std::to_string(point.line) + " column " +
                              std::to_string(point.column));
    // Inside a for header's parentheses the capture has no place to go.
    int depth = 0;
    for (size_t i = first; i-- > 0;) {
      const std::string token = spelled(i);
      if (token == "{" || token == "}") break;
      if (token == ")") ++depth;
      if (token == "(" && --depth < 0)
        throw ProbeRewriteError("the statement at line " + std::to_string(point.line) + " is part of a loop header");
    }
    size_t last = first;
    depth = 0;
    for (; last < tokens.size(); ++last) {
      const std::string token = spelled(last);
      if (token == "(" || token == "[") ++depth;
      if (token == ")" || token == "]") --depth;
      if (depth == 0 && token == ";") break;
      if (depth == 0 && (token == "{" || token == "}"))
        throw ProbeRewriteError("the statement at line " + std::to_string(point.line) + " is not a simple statement");
    }
    if (last == tokens.size()) throw ProbeRewriteError("the statement at line " + std::to_string(point.line) + " has no ';'");
    // A statement right after `)`, `else` or `do` is a brace-less body: a
    // second statement after it would run outside the if or loop.
    const std::string before = first > 0 ? spelled(first - 1) : "";
    const bool body = before == ")" || before == "else" || before == "do";
    if (body) edits.emplace(tokens[first].start, std::make_pair(0, std::string("{ ")));
    edits.emplace(tokens[last].end, std::make_pair(0, store + (body ? " }" : "")));
  }

  for (const auto& [offset, edit] : edits) edited.replace(offset, edit.first, edit.second);
  edited.insert(edited.text().size(), new_main);
}

std::string rewrite_for_probe(const std::string& text, const ProbePoint& point) {
  EditedText edited(text);
  rewrite_for_probe(edited, point);
  return edited.text();
}

}  // namespace glint
