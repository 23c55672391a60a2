// compile_expression: the debugger's `print EXPR`. The expression is placed
// in a tiny shader that declares every variable in scope as a uniform, so
// glslang checks it exactly as it would in the student's shader, and the
// usual lowering turns it into a Program the Executor runs.
#include <set>
#include <sstream>

#include <glslang/Public/ShaderLang.h>

#include "frontend/frontend.h"
#include "frontend/lowering.h"
#include "frontend/parsed_stage.h"

namespace glint {

namespace {

constexpr const char* kResultName = "glint_debug_result";

Type without_array(const Type& type) {
  Type element = type;
  element.array_size = 0;
  return element;
}

// "name" or "name[N]" after a type, as a declaration spells it.
void append_declarator(const Type& type, const std::string& name, std::string& text) {
  // Appended piece by piece: GCC 12 gives a false -Wrestrict for "literal" + std::string at -O2.
  text += without_array(type).glsl_name();
  text += ' ';
  text += name;
  if (type.is_array()) {
    text += '[';
    text += std::to_string(type.array_size);
    text += ']';
  }
}

// Struct definitions in an order where each follows the structs it contains.
void declare_structs(const Type& type, std::set<std::string>& declared, std::string& text) {
  if (type.base != Type::Base::Struct || declared.count(type.struct_name) != 0) return;
  for (const Type::Field& field : type.fields) declare_structs(without_array(field.type), declared, text);
  declared.insert(type.struct_name);
  text += "struct ";
  text += type.struct_name;
  text += " {";
  for (const Type::Field& field : type.fields) {
    text += ' ';
    append_declarator(field.type, field.name, text);
    text += ';';
  }
  text += " };\n";
}

std::string declarations(const std::vector<ScopeVariable>& scope, Stage stage) {
  // GLSL ES 1.00 has dFdx and dFdy only through OES_standard_derivatives; `quad` always needs them.
  std::string text = stage == Stage::Fragment ? "#extension GL_OES_standard_derivatives : enable\n" : "";
  text += "precision highp float;\nprecision highp int;\n";
  std::set<std::string> structs;
  for (const ScopeVariable& variable : scope) declare_structs(without_array(variable.type), structs, text);
  for (const ScopeVariable& variable : scope) {
    text += "uniform ";
    append_declarator(variable.type, variable.name, text);
    text += ";\n";
  }
  return text;
}

// glslang's first error without its "ERROR: 0:12: " prefix: the line is
// the synthetic shader's, which would only confuse.
std::string first_error(const std::string& log) {
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("ERROR: ", 0) != 0) continue;
    std::string message = line.substr(7);
    // Skips "0:12: " (string:line:) when present.
    for (int colons = 0, i = 0; i < static_cast<int>(message.size()); ++i) {
      if (message[i] == ':' && ++colons == 2) {
        message = message.substr(static_cast<size_t>(i) + 1);
        break;
      }
      if (!std::isdigit(static_cast<unsigned char>(message[i])) && message[i] != ':') break;
    }
    while (!message.empty() && message.front() == ' ') message.erase(0, 1);
    while (!message.empty() && message.back() == ' ') message.pop_back();
    if (message.find("compilation errors") != std::string::npos) continue;
    return message;
  }
  return log.empty() ? "the expression does not compile" : log;
}

// Links `parsed`, the raw `text` of an expression's wrapper; on failure returns false with `error` set.
bool link(ParsedStage& parsed, glslang::TProgram& linker, std::string& error) {
  if (!parsed.ok()) {
    error = first_error(parsed.log());
    return false;
  }
  linker.addShader(&parsed.shader());
  if (!linker.link(EShMsgDefault)) {
    error = first_error(linker.getInfoLog());
    return false;
  }
  return true;
}

// An expression's wrapper declares its own scope: no prelude.
MaterialOptions raw_material() {
  MaterialOptions raw;
  raw.raw = true;
  return raw;
}

// The type of the expression statement that is main's first statement.
class ExpressionTypeFinder : public glslang::TIntermTraverser {
 public:
  const glslang::TIntermTyped* expression = nullptr;

  bool visitAggregate(glslang::TVisit, glslang::TIntermAggregate* node) override {
    if (node->getOp() != glslang::EOpFunction || std::string(node->getName().c_str()) != "main(") return true;
    glslang::TIntermSequence& parts = node->getSequence();
    if (parts.size() < 2 || parts[1] == nullptr) return false;
    TIntermNode* body = parts[1];
    glslang::TIntermAggregate* sequence = body->getAsAggregate();
    if (sequence != nullptr && sequence->getOp() == glslang::EOpSequence) {
      body = sequence->getSequence().empty() ? nullptr : sequence->getSequence()[0];
    }
    if (body != nullptr) expression = body->getAsTyped();
    return false;
  }
};

}  // namespace

CompiledExpression compile_expression(const std::string& expression, Stage stage,
                                      const std::vector<ScopeVariable>& scope) {
  CompiledExpression result;
  if (expression.find_first_not_of(" \t") == std::string::npos) {
    result.error = "an expression is needed";
    return result;
  }
  const std::string header = declarations(scope, stage);
  const EShLanguage language = stage == Stage::Vertex ? EShLangVertex : EShLangFragment;

  // First pass: what type is it? GLSL has no `auto`, so glslang is asked.
  {
    ParsedStage parsed(header + "void main() {\n(" + expression + "\n);\n}\n", stage, raw_material());
    glslang::TProgram linker;
    if (!link(parsed, linker, result.error)) return result;
    ExpressionTypeFinder finder;
    linker.getIntermediate(language)->getTreeRoot()->traverse(&finder);
    if (finder.expression == nullptr) {
      result.error = "the expression has no value";
      return result;
    }
    const glslang::TType& type = finder.expression->getType();
    if (type.getBasicType() == glslang::EbtVoid) {
      result.error = "the expression has no value (it is void)";
      return result;
    }
    if (type.getBasicType() == glslang::EbtSampler) {
      result.error = "a sampler has no value to print; print a texture2D() lookup instead";
      return result;
    }
    try {
      result.type = glint_type(type, finder.expression->getLoc());
    } catch (const LoweringError& error) {
      result.error = error.what();
      return result;
    }
  }

  // Second pass: the value stored in locals the Program lists, element by
  // element for an array (GLSL ES 1.00 §4.1.9: arrays have no initializers).
  const Type element = without_array(result.type);
  const uint32_t elements = result.type.is_array() ? result.type.array_size : 0;
  std::string body;
  if (elements == 0) {
    body = element.glsl_name() + " " + kResultName + " = (" + expression + ");\n";
  } else {
    for (uint32_t i = 0; i < elements; ++i) {
      body += element.glsl_name() + " " + kResultName + std::to_string(i) + " = (" + expression + ")[" +
              std::to_string(i) + "];\n";
    }
  }
  ShaderSource source;
  source.file = "<expression>";
  source.text = header + "void main() {\n" + body + "}\n";
  ParsedStage parsed(source.text, stage, raw_material());
  glslang::TProgram linker;
  if (!link(parsed, linker, result.error)) return result;
  LoweringInput input;
  input.intermediate = linker.getIntermediate(language);
  input.stage = stage;
  input.source = &source;
  try {
    result.program = lower_shader(input);
  } catch (const std::exception& error) {
    result.error = error.what();
    return result;
  }
  for (uint32_t i = 0; i < std::max<uint32_t>(1, elements); ++i) {
    const std::string name = elements == 0 ? std::string(kResultName) : kResultName + std::to_string(i);
    const LocalVariable* found = nullptr;
    for (const LocalVariable& local : result.program.locals) {
      if (local.variable.name == name) found = &local;
    }
    if (found == nullptr || found->variable.first_register == kNoRegister) {
      result.error = "internal error: the expression's value was not kept";
      return result;
    }
    for (uint32_t k = 0; k < element.register_count(); ++k) {
      result.result_registers.push_back(found->variable.first_register + k);
    }
  }
  return result;
}

}  // namespace glint
