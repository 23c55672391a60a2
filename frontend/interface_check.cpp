// The link step WebGL runs on a vertex/fragment pair (GLSL ES 1.00 §4.3.5
// varyings, §4.3.4 uniforms, §4.5.3 uniform precision), with hints, and the
// hint for a varying that only the other stage declares.
#include <span>
#include <string>
#include <vector>

#include "frontend/diagnostics.h"
#include "frontend/hint_names.h"

namespace glint {

namespace {

// Spelled here, not with Type::glsl_name, so the check needs nothing but the fields.
std::string type_spelling(const Type& type) {
  std::string name;
  std::string size = std::to_string(type.vector_size);
  switch (type.base) {
    case Type::Base::Void: name = "void"; break;
    case Type::Base::Float:
      name = type.is_matrix() ? (type.matrix_columns == type.vector_size ? "mat" + size
                                                                          : "mat" + std::to_string(type.matrix_columns) + "x" + size)
             : type.vector_size > 1 ? "vec" + size : "float";
      break;
    case Type::Base::Int: name = type.vector_size > 1 ? "ivec" + size : "int"; break;
    case Type::Base::Bool: name = type.vector_size > 1 ? "bvec" + size : "bool"; break;
    case Type::Base::Sampler2D: name = "sampler2D"; break;
    case Type::Base::SamplerCube: name = "samplerCube"; break;
    case Type::Base::Struct: name = type.struct_name; break;
  }
  if (type.is_array()) {
    name += "[" + std::to_string(type.array_size) + "]";
  }
  return name;
}

bool same_type(const Type& a, const Type& b) {
  if (a.base != b.base || a.vector_size != b.vector_size || a.matrix_columns != b.matrix_columns ||
      a.array_size != b.array_size || a.struct_name != b.struct_name || a.fields.size() != b.fields.size()) {
    return false;
  }
  for (size_t i = 0; i < a.fields.size(); ++i) {
    if (a.fields[i].name != b.fields[i].name || !same_type(a.fields[i].type, b.fields[i].type)) {
      return false;
    }
  }
  return true;
}

const char* precision_name(Precision precision) {
  switch (precision) {
    case Precision::Low: return "lowp";
    case Precision::Medium: return "mediump";
    case Precision::High: return "highp";
    case Precision::None: break;
  }
  return "";
}

const Variable* find_named(const std::vector<Variable>& variables, const std::string& name) {
  for (const Variable& variable : variables) {
    if (variable.name == name) {
      return &variable;
    }
  }
  return nullptr;
}

// A diagnostic at a variable's declaration, in the student's file.
Diagnostic at_declaration(Diagnostic::Severity severity, const Variable& variable, const Program& program,
                          const ShaderSource& source) {
  Diagnostic diagnostic;
  diagnostic.severity = severity;
  diagnostic.file = variable.declared.file < program.files.size() && !program.files[variable.declared.file].empty()
                        ? program.files[variable.declared.file]
                        : source.file;
  if (!variable.from_prelude) {
    diagnostic.line = variable.declared.line;
    diagnostic.column = variable.declared.column;
    diagnostic.source_line = student_line_text(source, variable.declared.line);
  }
  return diagnostic;
}

std::string where(const ShaderSource& source, const Variable& variable) {
  std::string id = source.id.empty() ? "" : " '" + source.id + "'";
  if (variable.from_prelude || variable.declared.line == 0) {
    return id;
  }
  return id + " (line " + std::to_string(variable.declared.line) + ")";
}

// The precision qualifier the declaration of `variable` spells, or "" when
// it takes the default: the resolved precision says nothing about the text.
std::string written_precision(const ShaderSource& source, const Variable& variable) {
  const std::string line = blank_comments(student_line_text(source, variable.declared.line));
  size_t at = line.find(variable.name);
  while (at != std::string::npos && !is_whole_word(line, at, variable.name.size())) at = line.find(variable.name, at + 1);
  if (at == std::string::npos) return "";
  // Only this declaration's words count: "varying highp vec3 a; varying vec3 b;".
  const size_t semicolon = line.rfind(';', at);
  const size_t statement = semicolon == std::string::npos ? 0 : semicolon + 1;
  for (const std::string precision : {"lowp", "mediump", "highp"}) {
    const size_t found = line.find(precision, statement);
    if (found < at && is_whole_word(line, found, precision.size())) return precision;
  }
  return "";
}

}  // namespace

void hint_varyings_of_other_stage(std::span<Diagnostic> diagnostics, Stage stage, const ShaderSource& source,
                                  const Program& other, const ShaderSource& other_source) {
  const bool version_300 = find_version_directive(source.text).version >= 300;
  for (Diagnostic& diagnostic : diagnostics) {
    if (diagnostic.severity != Diagnostic::Severity::Error ||
        diagnostic.message.find("undeclared identifier") == std::string::npos) {
      continue;
    }
    const Variable* varying = find_named(other.varyings, quoted_name(diagnostic.message));
    if (varying == nullptr || varying->from_prelude) {
      continue;
    }
    // GLSL ES 3.00 spells a varying 'out' in the vertex shader and 'in' in the fragment shader.
    const std::string qualifier = !version_300 ? "varying" : stage == Stage::Fragment ? "in" : "out";
    const std::string precision = written_precision(other_source, *varying);
    Type element = varying->type;
    element.array_size = 0;
    const std::string declaration =
        qualifier + " " + (precision.empty() ? "" : precision + " ") + type_spelling(element) + " " + varying->name +
        (varying->type.is_array() ? "[" + std::to_string(varying->type.array_size) + "]" : "") + ";";
    diagnostic.hint = "declare `" + declaration + "` here too, at the top: the " +
                      (stage == Stage::Fragment ? "vertex" : "fragment") + " shader" + where(other_source, *varying) +
                      " declares it, and a varying is declared in both shaders (GLSL ES 1.00 §4.3.5)";
  }
}

std::vector<Diagnostic> check_interface(const Program& vertex, const Program& fragment, const ShaderPair& sources) {
  std::vector<Diagnostic> diagnostics;

  for (const Variable& input : fragment.varyings) {
    const Variable* output = find_named(vertex.varyings, input.name);
    std::string declaration = "varying " + type_spelling(input.type) + " " + input.name + ";";
    bool read = input.first_register != kNoRegister;
    if (output == nullptr) {
      // WebGL fails to link only when the fragment shader uses it (§4.3.5).
      Diagnostic diagnostic = at_declaration(read ? Diagnostic::Severity::Error : Diagnostic::Severity::Warning, input,
                                             fragment, sources.fragment);
      diagnostic.message = "varying '" + input.name + "' is declared in the fragment shader but not in the vertex shader" +
                           (sources.vertex.id.empty() ? std::string() : " '" + sources.vertex.id + "'") + (read ? ": WebGL cannot link the program" : "");
      diagnostic.hint = read ? "declare '" + declaration + "' in the vertex shader too and write it in its main()"
                             : "the fragment shader never reads it: remove the declaration, or declare '" + declaration +
                                   "' in the vertex shader";
      diagnostics.push_back(std::move(diagnostic));
      continue;
    }
    if (!same_type(input.type, output->type)) {
      Diagnostic diagnostic = at_declaration(Diagnostic::Severity::Error, input, fragment, sources.fragment);
      diagnostic.message = "varying '" + input.name + "' is " + type_spelling(input.type) +
                           " in the fragment shader but " + type_spelling(output->type) + " in the vertex shader" +
                           where(sources.vertex, *output) + ": WebGL cannot link the program";
      diagnostic.hint = "declare it with the same type in both shaders, e.g. 'varying " + type_spelling(output->type) +
                        " " + input.name + ";'";
      diagnostics.push_back(std::move(diagnostic));
      continue;
    }
    if (read && output->first_register == kNoRegister) {
      Diagnostic diagnostic = at_declaration(Diagnostic::Severity::Warning, *output, vertex, sources.vertex);
      diagnostic.message = "varying '" + input.name + "' is read by the fragment shader but the vertex shader never writes it";
      diagnostic.hint = "assign it in the vertex shader's main(), e.g. " + input.name + " = ...;";
      diagnostics.push_back(std::move(diagnostic));
    }
  }

  for (const Variable& output : vertex.varyings) {
    if (output.from_prelude || output.first_register == kNoRegister || find_named(fragment.varyings, output.name) != nullptr) {
      continue;
    }
    Diagnostic diagnostic = at_declaration(Diagnostic::Severity::Warning, output, vertex, sources.vertex);
    diagnostic.message = "varying '" + output.name + "' is written by the vertex shader but the fragment shader never declares it";
    diagnostic.hint = "to use it, declare 'varying " + type_spelling(output.type) + " " + output.name +
                      ";' in the fragment shader; otherwise the computation is wasted";
    diagnostics.push_back(std::move(diagnostic));
  }

  // A uniform both stages declare is one uniform: same type, same precision (§4.5.3).
  for (const Variable& uniform : fragment.uniforms) {
    const Variable* other = find_named(vertex.uniforms, uniform.name);
    if (other == nullptr || (uniform.from_prelude && other->from_prelude)) {
      continue;
    }
    if (!same_type(uniform.type, other->type)) {
      Diagnostic diagnostic = at_declaration(Diagnostic::Severity::Error, uniform, fragment, sources.fragment);
      diagnostic.message = "uniform '" + uniform.name + "' is " + type_spelling(uniform.type) + " in the fragment shader but " +
                           type_spelling(other->type) + " in the vertex shader: WebGL cannot link the program";
      diagnostic.hint = "declare it with the same type in both shaders";
      diagnostics.push_back(std::move(diagnostic));
    } else if (uniform.precision != Precision::None && other->precision != Precision::None &&
               uniform.precision != other->precision && !uniform.type.is_sampler()) {
      Diagnostic diagnostic = at_declaration(Diagnostic::Severity::Error, uniform, fragment, sources.fragment);
      diagnostic.message = "uniform '" + uniform.name + "' is " + precision_name(uniform.precision) +
                           " in the fragment shader but " + precision_name(other->precision) +
                           " in the vertex shader: WebGL cannot link the program";
      diagnostic.hint = std::string("give it the same precision in both, e.g. 'uniform ") + precision_name(other->precision) +
                        " " + type_spelling(uniform.type) + " " + uniform.name + ";'";
      diagnostics.push_back(std::move(diagnostic));
    }
  }
  return diagnostics;
}

}  // namespace glint
