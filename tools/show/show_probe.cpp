#include "tools/show/show_probe.h"

#include <algorithm>
#include <cctype>

#include "frontend/probe_rewrite.h"
#include "interp/defined_values.h"
#include "frontend/source_tokens.h"

namespace glint {

namespace {

// How each GLSL type the encoding knows becomes the stored vec4, tried in
// this order; the first that compiles is the expression's type.
struct ShowOverload {
  ShowKind kind;
  int components;
  const char* glsl;
  const char* parameter;  // the parameter's declaration
  const char* stored;     // the vec4 stored, from `v`
};

constexpr ShowOverload kShowOverloads[] = {
    {ShowKind::Scalar, 1, "float", "highp float v", "vec4(v, 0.0, 0.0, 1.0)"},
    {ShowKind::Vector, 3, "vec3", "highp vec3 v", "vec4(v, 1.0)"},
    {ShowKind::Vector, 4, "vec4", "highp vec4 v", "v"},
    {ShowKind::Vector, 2, "vec2", "highp vec2 v", "vec4(v, 0.0, 1.0)"},
    {ShowKind::Bool, 1, "bool", "bool v", "vec4(v ? 1.0 : 0.0, 0.0, 0.0, 1.0)"},
    {ShowKind::Scalar, 1, "int", "highp int v", "vec4(float(v), 0.0, 0.0, 1.0)"},
    {ShowKind::Vector, 2, "ivec2", "highp ivec2 v", "vec4(vec2(v), 0.0, 1.0)"},
    {ShowKind::Vector, 3, "ivec3", "highp ivec3 v", "vec4(vec3(v), 1.0)"},
    {ShowKind::Vector, 4, "ivec4", "highp ivec4 v", "vec4(v)"},
    {ShowKind::Vector, 2, "bvec2", "bvec2 v", "vec4(vec2(v), 0.0, 1.0)"},
    {ShowKind::Vector, 3, "bvec3", "bvec3 v", "vec4(vec3(v), 1.0)"},
    {ShowKind::Vector, 4, "bvec4", "bvec4 v", "vec4(v)"},
};

constexpr const char* kShowFunction = "glint_show";
constexpr const char* kBranchFunction = "glint_branch";
// The varyings of --stage vertex.
constexpr const char* kVertexValue = "glint_show_value";
constexpr const char* kVertexReached = "glint_show_reached";

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}

// The declarations go in front of the first token of code, on its line, so
// that every line keeps its number and preprocessor lines stay first.
EditedText with_declarations(EditedText text, const std::string& declarations) {
  const std::vector<SourceToken> tokens = code_tokens(text.text());
  text.insert(tokens.empty() ? text.text().size() : tokens.front().start, one_line(declarations) + " ");
  return text;
}

// The compiled probe's positions read back in the student's text: the
// rewrite inserts code on the student's lines (and renames main), which
// would shift every later column on them.
void to_student_positions(Program& program, const EditedText& edited, const ShaderSource& source) {
  const auto convert = [&](SourceLocation& where) {
    if (where.file != 0 || where.line < source.first_line) return;
    uint32_t line = where.line - source.first_line + 1;
    uint32_t column = where.column;
    if (line == 1 && column != 0) column -= std::min(column - 1, source.first_column - 1);
    edited.original_position(line, column);
    if (line == 1 && column != 0) column += source.first_column - 1;
    where.line = line + source.first_line - 1;
    where.column = column;
  };
  for (SourceLocation& where : program.locations) convert(where);
  for (InlineCall& call : program.calls) convert(call.call_site);
}

std::string place(const ShaderSource& source, const ShowRequest& request) {
  if (request.line == 0) return source.file + " (end of main)";
  return source.file + ":" + std::to_string(request.line);
}

// The tokens of code on the student's line `line` of `source`, and the
// line's number in the text. Throws when the text has no such line.
struct LineTokens {
  uint32_t text_line = 0;
  size_t line_start = 0;
  std::vector<SourceToken> tokens;
};

LineTokens line_tokens(const ShaderSource& source, uint32_t student_line, const std::string& where) {
  if (student_line < source.first_line)
    throw ShowExpressionError(where + ": the fragment shader starts at line " + std::to_string(source.first_line));
  LineTokens found;
  found.text_line = student_line - source.first_line + 1;
  for (uint32_t line = 1; line < found.text_line; ++line) {
    found.line_start = source.text.find('\n', found.line_start);
    if (found.line_start == std::string::npos)
      throw ShowExpressionError(where + ": the fragment shader has no such line (it ends at line " +
                                std::to_string(source.first_line + line - 1) + ")");
    ++found.line_start;
  }
  const size_t line_end = std::min(source.text.find('\n', found.line_start), source.text.size());
  for (const SourceToken& token : code_tokens(source.text))
    if (token.start >= found.line_start && token.start < line_end) found.tokens.push_back(token);
  return found;
}

// The probe point of the request in the fragment text: LINE's first statement.
ProbePoint probe_point(const ShaderSource& source, const ShowRequest& request, const std::string& capture) {
  ProbePoint point;
  point.capture = capture;
  if (request.line == 0) {
    point.at_end_of_main = true;
    return point;
  }
  const std::string where = place(source, request);
  const LineTokens line = line_tokens(source, request.line, where);
  point.line = line.text_line;
  if (!line.tokens.empty()) {
    point.column = static_cast<uint32_t>(line.tokens.front().start - line.line_start + 1);
    return point;
  }
  throw ShowExpressionError(where +
                            ": the line holds no statement to show a value after (a comment or a blank line); "
                            "give --at a line with a statement, such as an assignment");
}

// Where statements start on the point's line: its first token, then each
// token after a '{', ';', '}' or 'else' on it, so that the line
// `if (c) { x = 0.0; }` is probed after `x = 0.0;`.
std::vector<uint32_t> statement_columns(const ShaderSource& source, const ShowRequest& request) {
  const LineTokens line = line_tokens(source, request.line, place(source, request));
  std::vector<uint32_t> columns;
  for (size_t i = 0; i < line.tokens.size(); ++i) {
    const std::string before =
        i == 0 ? "" : source.text.substr(line.tokens[i - 1].start, line.tokens[i - 1].end - line.tokens[i - 1].start);
    if (i == 0 || before == "{" || before == ";" || before == "}" || before == "else")
      columns.push_back(static_cast<uint32_t>(line.tokens[i].start - line.line_start + 1));
  }
  return columns;
}

// Each statement on the point's line that the rewrite can probe after, in order.
std::vector<EditedText> rewritten_each(const ShaderSource& source, const ProbePoint& point,
                                       const ShowRequest& request) {
  if (find_version_directive(source.text).version >= 300)
    throw ShowExpressionError(source.file +
                              ": --show supports GLSL ES 1.00 shaders only (this one is #version 300 es)");
  const std::vector<uint32_t> columns =
      point.line == 0 ? std::vector<uint32_t>{point.column} : statement_columns(source, request);
  std::string first_error;
  std::vector<EditedText> texts;
  for (uint32_t column : columns) {
    ProbePoint at = point;
    at.column = column;
    try {
      EditedText text(source.text);
      rewrite_for_probe(text, at);
      texts.push_back(std::move(text));
    } catch (const ProbeRewriteError& error) {
      if (first_error.empty()) first_error = error.what();
    }
  }
  if (!texts.empty()) return texts;
  // The rewrite counts lines in the shader's text; the student counts them in the file.
  if (request.line >= source.first_line) {
    const std::string text_line = "line " + std::to_string(request.line - source.first_line + 1);
    for (size_t at = first_error.find(text_line); at != std::string::npos; at = first_error.find(text_line, at + 1))
      if (at + text_line.size() == first_error.size() ||
          !std::isdigit(static_cast<unsigned char>(first_error[at + text_line.size()])))
        first_error.replace(at, text_line.size(), "line " + std::to_string(request.line));
  }
  throw ShowExpressionError(place(source, request) + ": " + first_error +
                            "; give --at the line of an assignment or a call that ends in ';'");
}

EditedText rewritten(const ShaderSource& source, const ProbePoint& point, const ShowRequest& request) {
  return rewritten_each(source, point, request).front();
}

MaterialOptions material_options(const CompiledMaterial& material) {
  MaterialOptions options;
  options.raw = material.material->raw;
  options.vertex_colors = material.material->vertex_colors;
  return options;
}

const Variable* find_global(const Program& program, const std::string& name) {
  for (const Variable& variable : program.globals)
    if (variable.name == name) return &variable;
  return nullptr;
}

// Compiles the probed fragment text (and vertex text, when not empty); on
// success finds the probe's registers. A compile error is left in the
// programs' diagnostics.
ShowProbe compile_probe(const CompiledMaterial& material, const EditedText& text, const std::string& declarations,
                        const std::string& where, const EditedText* vertex_text = nullptr) {
  ShowProbe probe;
  const EditedText fragment = with_declarations(text, declarations);
  probe.text = fragment.text();
  ShaderPair pair = material.sources;
  pair.fragment.text = probe.text;
  if (vertex_text != nullptr) pair.vertex.text = vertex_text->text();
  probe.programs = compile_pair(pair, material_options(material));
  if (!probe.programs.ok()) return probe;
  to_student_positions(probe.programs.fragment, fragment, material.sources.fragment);
  if (vertex_text != nullptr) to_student_positions(probe.programs.vertex, *vertex_text, material.sources.vertex);
  const Variable* value = find_global(probe.programs.fragment, kProbeVariable);
  const Variable* executions = find_global(probe.programs.fragment, kProbeExecutions);
  if (value == nullptr || executions == nullptr || value->first_register == kNoRegister ||
      executions->first_register == kNoRegister)
    throw ShowExpressionError(where + ": the probe's value is not kept by the compiled shader");
  probe.value_register = value->first_register;
  probe.executions_register = executions->first_register;
  probe.may_read_unassigned = !always_defined_where_written(probe.programs.fragment, probe.value_register, 4);
  // A vertex-stage value arrives as a varying: what matters is whether the vertex shader assigned it.
  if (vertex_text != nullptr) {
    const Variable* shown = probe.programs.vertex.find_varying(kVertexValue);
    probe.vertex_may_read_unassigned =
        shown == nullptr || shown->first_register == kNoRegister ||
        !always_defined_where_written(probe.programs.vertex, shown->first_register, 4);
  }
  return probe;
}

const Diagnostic* first_error(const CompiledPair& programs, const char* unless_about) {
  for (const Diagnostic& diagnostic : programs.diagnostics) {
    if (diagnostic.severity != Diagnostic::Severity::Error) continue;
    if (unless_about != nullptr && diagnostic.message.find(unless_about) != std::string::npos) continue;
    return &diagnostic;
  }
  return nullptr;
}

}  // namespace

ShowProbe make_show_probe(const CompiledMaterial& material, const ShowRequest& request) {
  const bool vertex = request.stage == Stage::Vertex;
  const ShaderSource& source = vertex ? material.sources.vertex : material.sources.fragment;
  ProbePoint point = probe_point(source, request, std::string(kShowFunction) + "(" + request.expression + ")");
  point.keep_discard = true;
  // The storing function's body before its return, and what the stage
  // the value is shown from declares besides.
  std::string counted = std::string(kProbeExecutions) + " += 1;";
  std::string extra_declarations, fragment_declarations = kProbeDeclaration;
  EditedText fragment_text(material.sources.fragment.text);
  if (vertex) {
    // The vertex shader hands the value, and whether it was reached, to the
    // fragment shader as varyings; the fragment shader stores them as its main starts.
    extra_declarations =
        std::string("varying highp vec4 ") + kVertexValue + "; varying highp float " + kVertexReached + "; ";
    fragment_declarations += extra_declarations + "vec4 glint_show_vertex() { if (" + kVertexReached + " > 0.999) " +
                             kProbeExecutions + " += 1; return " + kVertexValue + "; }";
    ProbePoint fragment_point;
    fragment_point.capture = "glint_show_vertex()";
    fragment_point.keep_discard = true;
    fragment_text = rewritten(material.sources.fragment, fragment_point, request);
    point.output = kVertexValue;
    point.prologue = std::string(kVertexReached) + " = 0.0;";
    counted += std::string(" ") + kVertexReached + " = 1.0;";
  }
  // On a line of several statements (a shader written on one line), the
  // value is taken after the first at which the expression compiles.
  std::string expression_error;
  for (const EditedText& text : rewritten_each(source, point, request)) {
    bool typed = false;
    for (const ShowOverload& overload : kShowOverloads) {
      const std::string declarations = std::string(kProbeDeclaration) + extra_declarations + "vec4 " + kShowFunction +
                                       "(" + overload.parameter + ") { " + counted + " return " + overload.stored + "; }";
      const EditedText vertex_text = with_declarations(text, declarations);
      ShowProbe probe = vertex ? compile_probe(material, fragment_text, fragment_declarations, place(source, request),
                                               &vertex_text)
                               : compile_probe(material, text, declarations, place(source, request));
      probe.type = ShowType{overload.kind, overload.components, overload.glsl};
      if (probe.programs.ok()) return probe;
      // An error that is not about the overload is the expression's own.
      if (const Diagnostic* error = first_error(probe.programs, kShowFunction)) {
        if (expression_error.empty()) expression_error = error->message;
        typed = true;
        break;
      }
    }
    if (!typed) break;  // it compiles, but as no type with a colour
  }
  if (!expression_error.empty())
    throw ShowExpressionError(place(source, request) + ": --show '" + request.expression +
                              "' does not compile there: " + expression_error);
  throw ShowExpressionError(place(source, request) + ": --show '" + request.expression +
                            "' is not a float, int, bool or vector there, so it has no colour; show one component or "
                            "a vector of it");
}

ShowProbe make_branch_probe(const CompiledMaterial& material, uint32_t line) {
  const ShaderSource& source = material.sources.fragment;
  const ShowRequest request{"", line};
  const std::string where = place(source, request);
  const LineTokens tokens = line_tokens(source, line, where);
  const auto spelled = [&](const SourceToken& token) {
    return source.text.substr(token.start, token.end - token.start);
  };
  size_t if_token = tokens.tokens.size();
  for (size_t i = 0; i < tokens.tokens.size(); ++i)
    if (spelled(tokens.tokens[i]) == "if") {
      if_token = i;
      break;
    }
  if (if_token + 1 >= tokens.tokens.size() || spelled(tokens.tokens[if_token + 1]) != "(")
    throw ShowExpressionError(where +
                              ": --map branch needs the line of an 'if (' (the condition's opening "
                              "parenthesis on the same line)");
  // The condition's closing parenthesis may be on a later line.
  const std::vector<SourceToken> all = code_tokens(source.text);
  size_t open = 0;
  while (all[open].start != tokens.tokens[if_token + 1].start) ++open;
  size_t close = open;
  for (int depth = 0; close < all.size(); ++close) {
    const std::string token = spelled(all[close]);
    if (token == "(") ++depth;
    if (token == ")" && --depth == 0) break;
  }
  if (close == all.size()) throw ShowExpressionError(where + ": the if's condition has no closing parenthesis");
  EditedText text(source.text);
  text.insert(all[close].start, ")");
  text.insert(all[open].end, std::string(kBranchFunction) + "(");
  ProbePoint point;
  point.at_end_of_main = true;
  point.capture = kProbeVariable;
  point.keep_discard = true;
  try {
    rewrite_for_probe(text, point);
  } catch (const ProbeRewriteError& error) {
    throw ShowExpressionError(where + ": " + error.what());
  }
  const std::string declarations = std::string(kProbeDeclaration) + "bool " + kBranchFunction + "(bool c) { " +
                                   kProbeExecutions + " += 1; if (c) " + kProbeVariable + ".x = 1.0; else " +
                                   kProbeVariable + ".y = 1.0; return c; }";
  ShowProbe probe = compile_probe(material, text, declarations, where);
  probe.type = ShowType{ShowKind::Vector, 2, "branch"};
  if (const Diagnostic* error = first_error(probe.programs, nullptr))
    throw ShowExpressionError(where + ": --map branch cannot follow this if: " + error->message);
  return probe;
}

std::string driver_probe_text(const CompiledMaterial& material, const ShowRequest& request,
                              const std::string& capture) {
  const ShaderSource& source = material.sources.fragment;
  return with_declarations(rewritten(source, probe_point(source, request, capture), request), kProbeDeclaration)
      .text();
}

}  // namespace glint
