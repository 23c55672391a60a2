// compile_pair: glslang parses and checks each stage (the prelude as its own
// string, so the student's lines are never shifted), then the AST is lowered
// and the two stages' interfaces are checked against each other.
#include <chrono>
#include <span>
#include <sstream>

#include <glslang/Public/ShaderLang.h>

#include "frontend/character_set.h"
#include "frontend/defined_macros.h"
#include "frontend/diagnostics.h"
#include "frontend/frontend.h"
#include "frontend/identifier_aliases.h"
#include "frontend/lowering.h"
#include "frontend/parsed_stage.h"
#include "frontend/prelude.h"

namespace glint {

VersionDirective find_version_directive(const std::string& text) {
  VersionDirective directive;
  size_t i = 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
    } else if (text.compare(i, 2, "//") == 0) {
      i = text.find('\n', i);
      if (i == std::string::npos) return directive;
    } else if (text.compare(i, 2, "/*") == 0) {
      i = text.find("*/", i + 2);
      if (i == std::string::npos) return directive;
      i += 2;
    } else {
      break;
    }
  }
  if (i >= text.size() || text[i] != '#') return directive;
  size_t hash = i++;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  if (text.compare(i, 7, "version") != 0) return directive;
  i += 7;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  int version = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) version = version * 10 + (text[i++] - '0');
  directive.version = version == 0 ? 100 : version;
  size_t end = text.find('\n', hash);
  directive.line_length = end == std::string::npos ? text.size() : end + 1;
  return directive;
}

namespace {

std::string source_line(const ShaderSource& source, uint32_t line) {
  if (line < source.first_line) return "";
  std::istringstream lines(source.text);
  std::string text;
  for (uint32_t i = source.first_line; std::getline(lines, text); ++i) {
    if (i == line) return text;
  }
  return "";
}

void append(std::vector<Diagnostic>& to, std::vector<Diagnostic> from) {
  to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
}

bool has_error(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& diagnostic : diagnostics) {
    if (diagnostic.severity == Diagnostic::Severity::Error) return true;
  }
  return false;
}

// Time spent in lower_shader by this thread's current compile_pair call.
thread_local double lowering_milliseconds = 0;

// One stage through glslang and the lowering. Returns false on any error.
bool compile_aliased_stage(const ShaderSource& source, Stage stage, const MaterialOptions& options, Program& program,
                   StageQualifiers& qualifiers, std::vector<Diagnostic>& diagnostics) {
  ParsedStage parsed(source.text, stage, options);
  const EShLanguage language = stage == Stage::Vertex ? EShLangVertex : EShLangFragment;
  const int student_string = parsed.student_string();
  const EShMessages messages = EShMsgDefault;
  std::vector<Diagnostic> stage_diagnostics;
  std::string log = parsed.log();
  if (!log.empty()) stage_diagnostics = parse_glslang_log(log, source, stage, student_string);
  if (!parsed.ok()) {
    // glslang failed, so there must be an error even if its log was not understood.
    if (!has_error(stage_diagnostics)) {
      Diagnostic diagnostic;
      diagnostic.file = source.file;
      diagnostic.message = std::string(stage_name(stage)) + " shader does not compile: " + log;
      stage_diagnostics.push_back(diagnostic);
    }
    add_hints(stage_diagnostics, source, stage);
    append(diagnostics, std::move(stage_diagnostics));
    return false;
  }
  glslang::TProgram linker;
  linker.addShader(&parsed.shader());
  if (!linker.link(messages)) {
    append(stage_diagnostics, parse_glslang_log(linker.getInfoLog(), source, stage, student_string));
    if (!has_error(stage_diagnostics)) {
      Diagnostic diagnostic;
      diagnostic.file = source.file;
      diagnostic.message = std::string(stage_name(stage)) + " shader does not link: " + linker.getInfoLog();
      stage_diagnostics.push_back(diagnostic);
    }
    add_hints(stage_diagnostics, source, stage);
    append(diagnostics, std::move(stage_diagnostics));
    return false;
  }
  append(diagnostics, std::move(stage_diagnostics));

  qualifiers = stage_qualifiers(*linker.getIntermediate(language));
  LoweringInput input;
  input.intermediate = linker.getIntermediate(language);
  input.stage = stage;
  input.source = &source;
  input.student_string = student_string;
  input.prelude = parsed.prelude();
  try {
    const auto lowering_started = std::chrono::steady_clock::now();
    program = lower_shader(input);
    lowering_milliseconds +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - lowering_started).count();
  } catch (const LoweringError& error) {
    Diagnostic diagnostic;
    diagnostic.file = source.file;
    diagnostic.message = error.what();
    if (error.where.string == student_string && error.where.line > 0) {
      diagnostic.line = static_cast<uint32_t>(error.where.line) + source.first_line - 1;
      diagnostic.column = error.where.column > 0 ? static_cast<uint32_t>(error.where.column) : 0;
      if (error.where.line == 1 && diagnostic.column > 0) diagnostic.column += source.first_column - 1;
      diagnostic.source_line = source_line(source, diagnostic.line);
    } else if (error.where.line > 0) {
      diagnostic.message += " (in the three.js prelude, line " + std::to_string(error.where.line) + ")";
    }
    diagnostics.push_back(diagnostic);
    return false;
  } catch (const std::exception& error) {
    // Never a crash: whatever went wrong is reported against the whole shader.
    Diagnostic diagnostic;
    diagnostic.file = source.file;
    diagnostic.message = std::string("internal error while lowering the ") + stage_name(stage) +
                         " shader: " + error.what();
    diagnostics.push_back(diagnostic);
    return false;
  }
  return true;
}

// compile_aliased_stage after the checks and rewrites glslang needs to
// behave as GLSL ES 1.00 says: the character set is checked first, comments
// lose their backslashes, `defined` produced by a macro in #if is expanded,
// and IdentifierAliases renames words GLSL ES 1.00 allows but glslang
// rejects. The student's spelling is put back in the diagnostics and the
// program.
bool compile_stage(const ShaderSource& source, Stage stage, const MaterialOptions& options, Program& program,
                   StageQualifiers& qualifiers, std::vector<Diagnostic>& diagnostics) {
  int version = find_version_directive(source.text).version;
  std::vector<Diagnostic> source_errors = check_character_set(source, version);
  if (version < 300) append(source_errors, check_extension_placement(source));
  append(source_errors, check_webgl_identifiers(source));
  append(source_errors, check_version(source));
  if (!source_errors.empty()) {
    append(diagnostics, std::move(source_errors));
    return false;
  }
  ShaderSource rewritten = source;
  if (version < 300) rewritten.text = without_comment_backslashes(source.text);
  if (version < 300) rewritten.text = expand_defined_macros_in_conditions(rewritten.text);
  // GLSL ES 3.00 makes most of the aliased words keywords: they stay as written.
  IdentifierAliases aliases(version < 300 ? rewritten.text : std::string());
  rewritten.text = aliases.apply(rewritten.text);
  if (rewritten.text == source.text) {
    bool compiled = compile_aliased_stage(source, stage, options, program, qualifiers, diagnostics);
    qualifiers.invariant_all = qualifiers.invariant_all || has_invariant_all_pragma(source.text);
    return compiled;
  }
  size_t first_new = diagnostics.size();
  bool compiled = compile_aliased_stage(rewritten, stage, options, program, qualifiers, diagnostics);
  for (size_t i = first_new; i < diagnostics.size(); ++i) {
    aliases.restore(diagnostics[i]);
    if (!diagnostics[i].source_line.empty() && diagnostics[i].line != 0) {
      diagnostics[i].source_line = student_line_text(source, diagnostics[i].line);
    }
  }
  aliases.restore(program);
  StageQualifiers restored;
  restored.invariant_all = qualifiers.invariant_all || has_invariant_all_pragma(source.text);
  for (auto& [name, members] : qualifiers.struct_uniforms) {
    for (MemberPrecision& member : members) member.path = aliases.restore(member.path);
    restored.struct_uniforms[aliases.restore(name)] = std::move(members);
  }
  for (const std::string& name : qualifiers.invariant) restored.invariant.insert(aliases.restore(name));
  for (const std::string& name : qualifiers.varyings) restored.varyings.insert(aliases.restore(name));
  qualifiers = std::move(restored);
  return compiled;
}

}  // namespace

bool CompiledPair::ok() const { return !has_error(diagnostics); }

CompiledPair compile_pair(const ShaderPair& sources, const MaterialOptions& options) {
  CompiledPair result;
  const auto started = std::chrono::steady_clock::now();
  lowering_milliseconds = 0;
  StageQualifiers vertex_qualifiers, fragment_qualifiers;
  bool vertex_ok =
      compile_stage(sources.vertex, Stage::Vertex, options, result.vertex, vertex_qualifiers, result.diagnostics);
  const size_t first_fragment_diagnostic = result.diagnostics.size();
  bool fragment_ok =
      compile_stage(sources.fragment, Stage::Fragment, options, result.fragment, fragment_qualifiers, result.diagnostics);
  // A varying one stage uses without declaring it is best fixed by copying the other stage's declaration.
  std::span<Diagnostic> all(result.diagnostics);
  if (vertex_ok && !fragment_ok) {
    hint_varyings_of_other_stage(all.subspan(first_fragment_diagnostic), Stage::Fragment, sources.fragment,
                                 result.vertex, sources.vertex);
  }
  if (fragment_ok && !vertex_ok) {
    hint_varyings_of_other_stage(all.first(first_fragment_diagnostic), Stage::Vertex, sources.vertex, result.fragment,
                                 sources.fragment);
  }
  if (vertex_ok && fragment_ok) {
    append(result.diagnostics, check_interface(result.vertex, result.fragment, sources));
    append(result.diagnostics,
           check_stage_qualifiers(vertex_qualifiers, fragment_qualifiers, result.fragment, sources));
  }
  result.lowering_ms = lowering_milliseconds;
  result.parse_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count() - lowering_milliseconds;
  return result;
}

std::string glslang_version() {
  const glslang::Version version = glslang::GetVersion();
  std::string text = std::to_string(version.major) + "." + std::to_string(version.minor) + "." +
                     std::to_string(version.patch);
  if (version.flavor != nullptr && version.flavor[0] != '\0') text += std::string("-") + version.flavor;
  return text;
}

}  // namespace glint
