// Specialisation follows glsShaderLibraryCase.cpp (FORMAT.md §3); the
// execution and the white-pixel check follow its execute() (FORMAT.md §4).
#include "tools/conform/case_runner.h"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include "runtime/pipeline/render.h"
#include "runtime/scene.h"

namespace glint {

namespace {

using Parameters = std::vector<std::pair<std::string, std::string>>;

bool is_float_typed(const DeqpValue& value) { return deqp_type_info(value.type).scalar == 'f'; }
bool is_int_typed(const DeqpValue& value) { return deqp_type_info(value.type).scalar == 'i'; }

std::vector<const DeqpValue*> values_of(const DeqpCase& spec, DeqpValue::Kind kind) {
  std::vector<const DeqpValue*> found;
  for (const DeqpValue& value : spec.values) {
    if (value.kind == kind) found.push_back(&value);
  }
  return found;
}

// genCompareFunctions: one isOk overload per output type. With
// `float_inputs` the first argument is the float varying the generated
// fragment shader reads, so ints and bools are compared after rounding.
std::string compare_functions(const DeqpCase& spec, bool float_inputs) {
  std::ostringstream out;
  std::set<std::string> done;
  for (const DeqpValue* output : values_of(spec, DeqpValue::Kind::Output)) {
    const std::string& type = output->type;
    if (!done.insert(type).second) continue;
    const DeqpTypeInfo info = deqp_type_info(type);
    const std::string float_type = deqp_float_type(type);
    if (info.scalar == 'f' && info.columns == 0) {
      // Relative-plus-absolute tolerance: abs(a - b) <= eps * abs(b) + eps.
      out << "bool isOk (" << type << " a, " << type << " b, float eps) { return ";
      if (info.components == 1) out << "(abs(a-b) <= (eps*abs(b) + eps));";
      else out << "all(lessThanEqual(abs(a-b), (eps*abs(b) + eps)));";
      out << " }\n";
    } else if (info.scalar == 'f') {
      // A matrix matches when every column is within eps, component-wise.
      const std::string column = "vec" + std::to_string(info.rows);
      out << "bool isOk (" << type << " a, " << type << " b, float eps) {\n";
      out << "\t" << column << " diff = abs(a[0] - b[0]);\n";
      for (int c = 1; c < info.columns; ++c) out << "\tdiff = max(diff, abs(a[" << c << "] - b[" << c << "]));\n";
      out << "\treturn all(lessThanEqual(diff, " << column << "(eps)));\n}\n";
    } else if (!float_inputs) {
      out << "bool isOk (" << type << " a, " << type << " b) { return (a == b); }\n";
    } else if (info.scalar == 'b') {
      if (info.components == 1) {
        out << "bool isOk (float a, bool b) { return ((a > 0.5) == b); }\n";
      } else {
        out << "bool isOk (" << float_type << " a, " << type << " b) { return (greaterThan(a, " << float_type
            << "(0.5)) == b); }\n";
      }
    } else {
      if (info.components == 1) {
        out << "bool isOk (float a, int b) { float atemp = a+0.5; return (float(b) <= atemp && atemp <= float(b+1)); }\n";
      } else {
        out << "bool isOk (" << float_type << " a, " << type << " b) { return (" << type << "(floor(a + 0.5)) == b); }\n";
      }
    }
  }
  return out.str();
}

// genCompareOp: RES is true when every output matches its ref_ uniform.
std::string compare_operation(const DeqpCase& spec, const std::string& color, const std::string& non_float_prefix) {
  std::ostringstream out;
  bool first = true;
  for (const DeqpValue* output : values_of(spec, DeqpValue::Kind::Output)) {
    out << (first ? "bool RES = " : "RES = RES && ");
    first = false;
    if (is_float_typed(*output)) out << "isOk(" << output->name << ", ref_" << output->name << ", 0.05);\n";
    else out << "isOk(" << non_float_prefix << output->name << ", ref_" << output->name << ");\n";
  }
  if (first) out << color << " = vec4(1.0);\n";
  else out << color << " = vec4(RES, RES, RES, 1.0);\n";
  return out.str();
}

// The uniform declarations complete cases get for free; a dotted name is a
// struct member the source declares itself.
std::string uniform_declarations(const DeqpCase& spec) {
  std::ostringstream out;
  for (const DeqpValue* uniform : values_of(spec, DeqpValue::Kind::Uniform)) {
    if (uniform->name.find('.') == std::string::npos) out << "uniform " << uniform->type << " " << uniform->name << ";\n";
  }
  return out.str();
}

// Inputs as the tested vertex shader declares them, and the conversions of
// int and bool inputs from their float attributes.
void vertex_inputs(const DeqpCase& spec, std::ostringstream& declarations, std::ostringstream& setup) {
  declarations << "attribute highp vec4 dEQP_Position;\n";
  for (const DeqpValue* input : values_of(spec, DeqpValue::Kind::Input)) {
    if (is_float_typed(*input)) {
      declarations << "attribute " << input->type << " " << input->name << ";\n";
    } else {
      declarations << "attribute " << deqp_float_type(input->type) << " a_" << input->name << ";\n";
      setup << input->type << " " << input->name << " = " << input->type << "(a_" << input->name << ");\n";
    }
  }
}

// genVertexShader: the partner of a fragment-variant test.
std::string generated_vertex_shader(const DeqpCase& spec) {
  std::ostringstream out;
  out << "#version 100\nprecision highp float;\nprecision highp int;\n\nattribute highp vec4 dEQP_Position;\n";
  std::ostringstream body;
  for (const DeqpValue* input : values_of(spec, DeqpValue::Kind::Input)) {
    const std::string float_type = deqp_float_type(input->type);
    const std::string varying = is_float_typed(*input) ? input->name : "v_" + input->name;
    out << "attribute " << float_type << " a_" << input->name << ";\n";
    out << "varying " << float_type << " " << varying << ";\n";
    body << "\t" << varying << " = a_" << input->name << ";\n";
  }
  out << "\nvoid main()\n{\n\tgl_Position = dEQP_Position;\n" << body.str() << "}\n";
  return out.str();
}

// genFragmentShader: the partner of a vertex-variant test.
std::string generated_fragment_shader(const DeqpCase& spec) {
  std::ostringstream out;
  // GLSL ES 1.00 fragment shaders need not support highp, so dEQP uses mediump.
  out << "#version 100\nprecision mediump float;\nprecision mediump int;\n\n";
  out << compare_functions(spec, true) << "\n";
  for (const DeqpValue* output : values_of(spec, DeqpValue::Kind::Output)) {
    const std::string float_type = deqp_float_type(output->type);
    out << "varying " << float_type << " " << (is_float_typed(*output) ? "" : "v_") << output->name << ";\n";
    out << "uniform " << output->type << " ref_" << output->name << ";\n";
  }
  out << "\nvoid main()\n{\n\t" << compare_operation(spec, "gl_FragColor", "v_") << "}\n";
  return out.str();
}

std::string specialise_vertex_source(const DeqpCase& spec) {
  std::ostringstream declarations, setup, output;
  output << "gl_Position = dEQP_Position;\n";
  vertex_inputs(spec, declarations, setup);
  for (const DeqpValue* value : values_of(spec, DeqpValue::Kind::Output)) {
    const std::string float_type = deqp_float_type(value->type);
    if (is_float_typed(*value)) {
      declarations << "varying " << value->type << " " << value->name << ";\n";
    } else {
      declarations << "varying " << float_type << " v_" << value->name << ";\n";
      declarations << value->type << " " << value->name << ";\n";
      output << "v_" << value->name << " = " << float_type << "(" << value->name << ");\n";
    }
  }
  return substitute_template(spec.both_source, {{"DECLARATIONS", declarations.str()},
                                                {"SETUP", setup.str()},
                                                {"OUTPUT", output.str()},
                                                {"POSITION_FRAG_COLOR", "gl_Position"}});
}

std::string specialise_fragment_source(const DeqpCase& spec) {
  std::ostringstream declarations, setup;
  declarations << compare_functions(spec, false);
  for (const DeqpValue* input : values_of(spec, DeqpValue::Kind::Input)) {
    if (is_float_typed(*input)) {
      declarations << "varying " << input->type << " " << input->name << ";\n";
    } else {
      declarations << "varying " << deqp_float_type(input->type) << " v_" << input->name << ";\n";
      // dEQP scales int varyings slightly so interpolation error cannot
      // truncate 3.0 to 2.99999 and then to 2.
      const char* offset = is_int_typed(*input) ? " * 1.0025" : "";
      setup << input->type << " " << input->name << " = " << input->type << "(v_" << input->name << offset << ");\n";
    }
  }
  for (const DeqpValue* output : values_of(spec, DeqpValue::Kind::Output)) {
    declarations << "uniform " << output->type << " ref_" << output->name << ";\n";
    declarations << output->type << " " << output->name << ";\n";
  }
  return substitute_template(spec.both_source, {{"DECLARATIONS", declarations.str()},
                                                {"SETUP", setup.str()},
                                                {"OUTPUT", compare_operation(spec, "gl_FragColor", "")},
                                                {"POSITION_FRAG_COLOR", "gl_FragColor"}});
}

Parameters complete_vertex_parameters(const DeqpCase& spec) {
  std::ostringstream declarations, setup;
  vertex_inputs(spec, declarations, setup);
  declarations << uniform_declarations(spec);
  return {{"VERTEX_DECLARATIONS", declarations.str()},
          {"VERTEX_SETUP", setup.str()},
          {"VERTEX_OUTPUT", "gl_Position = dEQP_Position;\n"}};
}

Parameters complete_fragment_parameters(const DeqpCase& spec) {
  std::ostringstream declarations;
  declarations << compare_functions(spec, false);
  for (const DeqpValue* output : values_of(spec, DeqpValue::Kind::Output)) {
    declarations << "uniform " << output->type << " ref_" << output->name << ";\n";
    declarations << output->type << " " << output->name << ";\n";
  }
  declarations << uniform_declarations(spec);
  return {{"FRAGMENT_DECLARATIONS", declarations.str()},
          {"FRAGMENT_OUTPUT", compare_operation(spec, "gl_FragColor", "")},
          {"FRAG_COLOR", "gl_FragColor"}};
}

ShaderSource make_source(const std::string& name, const std::string& text, uint32_t line) {
  ShaderSource source;
  source.file = name;
  source.text = text;
  source.first_line = line == 0 ? 1 : line;
  return source;
}

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  if (text.size() > 300) text = text.substr(0, 297) + "...";
  return text;
}

std::string first_error(const CompiledPair& compiled) {
  for (const Diagnostic& diagnostic : compiled.diagnostics) {
    if (diagnostic.severity != Diagnostic::Severity::Error) continue;
    std::string where = diagnostic.line > 0 ? diagnostic.file + ":" + std::to_string(diagnostic.line) + ": " : "";
    return one_line(where + diagnostic.message);
  }
  return "(no message)";
}

// A value's element for pass `row`: a single element applies to every pass.
const std::vector<double>& element_for(const DeqpValue& value, size_t row) {
  if (value.elements.size() == 1) return value.elements[0];
  if (row >= value.elements.size()) {
    throw std::runtime_error("value '" + value.name + "' has " + std::to_string(value.elements.size()) +
                             " elements but the case draws " + std::to_string(row + 1) + " passes");
  }
  return value.elements[row];
}

nlohmann::json json_of(const DeqpValue& value, const std::vector<double>& scalars) {
  const DeqpTypeInfo info = deqp_type_info(value.type);
  auto scalar = [&](double number) -> nlohmann::json {
    if (info.scalar == 'b') return number != 0.0;
    if (info.scalar == 'i' || info.scalar == 'u') return static_cast<int64_t>(number);
    return number;
  };
  if (scalars.size() == 1) return scalar(scalars[0]);
  nlohmann::json array = nlohmann::json::array();
  for (double number : scalars) array.push_back(scalar(number));
  return array;
}

// GL starts every uniform at zero; r92-style struct values must name every
// member, so a struct whose members dEQP sets one by one starts from this.
nlohmann::json zero_json(const Type& type) {
  if (type.is_array()) {
    Type element = type;
    element.array_size = 0;
    nlohmann::json array = nlohmann::json::array();
    for (uint32_t i = 0; i < type.array_size; ++i) array.push_back(zero_json(element));
    return array;
  }
  if (type.base == Type::Base::Struct) {
    nlohmann::json members = nlohmann::json::object();
    for (const Type::Field& field : type.fields) {
      if (!field.type.is_sampler()) members[field.name] = zero_json(field.type);
    }
    return members;
  }
  const nlohmann::json zero = type.base == Type::Base::Bool ? nlohmann::json(false) : nlohmann::json(0);
  const uint32_t count = type.register_count();
  if (count == 1) return zero;
  nlohmann::json array = nlohmann::json::array();
  for (uint32_t i = 0; i < count; ++i) array.push_back(zero);
  return array;
}

// Like glGetUniformLocation("val.b.c"): a dotted name sets one member of a struct uniform.
void set_uniform(nlohmann::json& uniforms, const std::string& name, const nlohmann::json& value) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : name) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  nlohmann::json& entry = uniforms[parts[0]];
  if (parts.size() == 1) {
    entry["value"] = value;
    return;
  }
  nlohmann::json* member = &entry["value"];
  for (size_t i = 1; i < parts.size(); ++i) member = &(*member)[parts[i]];
  *member = value;
}

std::string pixel_text(const std::vector<uint8_t>& rgba, size_t at) {
  return "(" + std::to_string(rgba[at]) + "," + std::to_string(rgba[at + 1]) + "," + std::to_string(rgba[at + 2]) + ")";
}

// Draws the quad once per value row; returns an empty string when every
// checked pixel is white, else why not.
std::string render_and_check(const DeqpCase& spec, const CompiledPair& compiled, const ConformOptions& options) {
  const int size = std::max(3, options.viewport_size);
  auto geometry = std::make_shared<Geometry>();
  geometry->type = "BufferGeometry";
  geometry->vertex_count = 4;
  geometry->index = {0, 1, 2, 1, 3, 2};
  geometry->attributes.push_back({"dEQP_Position", 4, {-1, -1, 0, 1, -1, 1, 0, 1, 1, -1, 0, 1, 1, 1, 0, 1}});
  auto material = std::make_shared<Material>();
  material->type = "RawShaderMaterial";
  material->raw = true;
  // GL's defaults: no culling, no depth test.
  material->side = Side::Double;
  material->depth_test = false;
  material->depth_write = false;
  Scene scene;
  scene.geometries.push_back(geometry);
  scene.materials.push_back(material);
  Mesh mesh;
  mesh.geometry = geometry;
  mesh.material = material;
  scene.meshes.push_back(mesh);
  const Camera camera;
  const std::vector<MeshPrograms> programs = {{&compiled.vertex, &compiled.fragment}};
  RenderOptions render_options;
  render_options.width = size;
  render_options.height = size;
  render_options.execution.step_budget = options.step_budget;

  const std::vector<const DeqpValue*> outputs = values_of(spec, DeqpValue::Kind::Output);
  const size_t passes = outputs.empty() ? 1 : outputs[0]->elements.size();
  for (size_t row = 0; row < passes; ++row) {
    geometry->attributes.resize(1);
    material->uniforms = nlohmann::json::object();
    for (const DeqpValue* uniform : values_of(spec, DeqpValue::Kind::Uniform)) {
      const std::string root = uniform->name.substr(0, uniform->name.find('.'));
      if (root.size() == uniform->name.size() || material->uniforms.contains(root)) continue;
      const Variable* declared = compiled.fragment.find_uniform(root);
      if (declared == nullptr) declared = compiled.vertex.find_uniform(root);
      if (declared != nullptr) material->uniforms[root]["value"] = zero_json(declared->type);
    }
    for (const DeqpValue& value : spec.values) {
      if (value.kind == DeqpValue::Kind::Output && value.elements.empty()) continue;
      const std::vector<double>& scalars = element_for(value, row);
      if (value.kind == DeqpValue::Kind::Input) {
        // Each input is the same on all four vertices; the tested shader reads
        // `name` (float types) or `a_name`, the generated one always `a_name`.
        VertexAttribute attribute;
        attribute.item_size = static_cast<int>(std::min<size_t>(16, scalars.size()));
        for (int v = 0; v < 4; ++v) {
          for (int c = 0; c < attribute.item_size; ++c) attribute.data.push_back(static_cast<float>(scalars[c]));
        }
        attribute.name = value.name;
        geometry->attributes.push_back(attribute);
        attribute.name = "a_" + value.name;
        geometry->attributes.push_back(attribute);
      } else if (value.kind == DeqpValue::Kind::Uniform) {
        set_uniform(material->uniforms, value.name, json_of(value, scalars));
      } else {
        set_uniform(material->uniforms, "ref_" + value.name, json_of(value, scalars));
      }
    }
    const RenderResult result = render(scene, camera, programs, render_options);
    const std::string pass = passes > 1 ? "pass " + std::to_string(row + 1) + "/" + std::to_string(passes) + ": " : "";
    if (result.error.failed()) return pass + one_line(result.error.message);
    const std::vector<uint8_t> rgba = result.frame.rgba8();
    // dEQP checks x, y in [ceil(1.0), floor(size - 0.5)): the edge row and column may be partial.
    int wrong = 0;
    size_t first_wrong = 0;
    for (int y = 1; y < size - 1; ++y) {
      for (int x = 1; x < size - 1; ++x) {
        const size_t at = (static_cast<size_t>(y) * size + x) * 4;
        if (rgba[at] != 255 || rgba[at + 1] != 255 || rgba[at + 2] != 255) {
          if (wrong++ == 0) first_wrong = at;
        }
      }
    }
    if (wrong > 0) {
      std::string reason = pass + std::to_string(wrong) + " of " + std::to_string((size - 2) * (size - 2)) +
                           " pixels not white, e.g. " + pixel_text(rgba, first_wrong);
      for (const Variable& attribute : compiled.vertex.attributes) {
        if (attribute.type.is_matrix() && attribute.first_register != kNoRegister) {
          reason += " (matrix attribute '" + attribute.name + "': render() binds only its first column)";
          break;
        }
      }
      for (const std::string& warning : result.warnings) {
        if (warning.find("uniform") != std::string::npos || warning.find("attribute") != std::string::npos) {
          reason += "; warning: " + one_line(warning);
          break;
        }
      }
      return reason;
    }
  }
  return "";
}

CaseResult judge(const DeqpCase& spec, const CompiledPair& compiled, const ConformOptions& options) {
  CaseResult result;
  const bool compiled_both = !compiled.vertex.files.empty() && !compiled.fragment.files.empty();
  const bool built = compiled.ok();
  auto verdict = [&](bool pass, const std::string& reason) {
    result.status = pass ? CaseStatus::Pass : CaseStatus::Fail;
    if (!pass) result.reason = reason;
    return result;
  };
  switch (spec.expect) {
    case DeqpExpect::CompileFail:
      // dEQP counts a link failure after clean compiles as a quality warning, not a failure.
      return verdict(!built, "expected a compile error, but the program compiled and linked");
    case DeqpExpect::LinkFail:
      if (built) return verdict(false, "expected a link error, but the program linked");
      return verdict(compiled_both, "expected a link error, but a shader did not compile: " + first_error(compiled));
    case DeqpExpect::CompileOrLinkFail:
      return verdict(!built, "expected a compile or link error, but the program built");
    case DeqpExpect::BuildSuccessful:
      return verdict(built, "expected the program to build: " + first_error(compiled));
    case DeqpExpect::Pass:
    case DeqpExpect::ValidationFail:
      break;
  }
  if (!built) {
    if (spec.has_requirement("full_glsl_es_100_support")) {
      result.status = CaseStatus::Skip;
      result.reason = "needs full GLSL ES 1.00 support (not supported: " + first_error(compiled) + ")";
      return result;
    }
    return verdict(false, "build failed: " + first_error(compiled));
  }
  const std::string problem = render_and_check(spec, compiled, options);
  return verdict(problem.empty(), problem);
}

}  // namespace

std::vector<ShaderVariant> case_variants(const DeqpCase& spec) {
  if (spec.has_both) return {ShaderVariant::Vertex, ShaderVariant::Fragment};
  return {ShaderVariant::Complete};
}

std::string variant_test_name(const DeqpCase& spec, ShaderVariant variant) {
  const std::string name = spec.full_name();
  if (variant == ShaderVariant::Vertex) return name + "_vertex";
  if (variant == ShaderVariant::Fragment) return name + "_fragment";
  return name;
}

std::string substitute_template(const std::string& source, const Parameters& parameters) {
  std::string result;
  size_t at = 0;
  while (at < source.size()) {
    const size_t open = source.find("${", at);
    if (open == std::string::npos) {
      result.append(source, at, std::string::npos);
      break;
    }
    result.append(source, at, open - at);
    const size_t close = source.find('}', open + 2);
    if (close == std::string::npos) throw DeqpTemplateError("unterminated ${ in a shader source");
    // tcuStringTemplate's flags: ${NAME:single-line} joins the value's lines,
    // ${NAME:opt} may be left undefined.
    std::string name = source.substr(open + 2, close - open - 2);
    bool single_line = false, optional = false;
    const size_t colon = name.find(':');
    if (colon != std::string::npos) {
      const std::string flag = name.substr(colon + 1);
      if (flag == "single-line") single_line = true;
      else if (flag == "opt") optional = true;
      else throw DeqpTemplateError("unknown template flag in ${" + name + "}");
      name.resize(colon);
    }
    bool found = false;
    for (const auto& [key, value] : parameters) {
      if (key == name) {
        std::string text = value;
        if (single_line) std::replace(text.begin(), text.end(), '\n', ' ');
        result += text;
        found = true;
        break;
      }
    }
    if (!found && !optional) throw DeqpTemplateError("unknown template parameter ${" + name + "}");
    at = close + 1;
  }
  return result;
}

ShaderPair specialise_variant(const DeqpCase& spec, ShaderVariant variant, const std::string& file_label) {
  // The substitutions add lines, so diagnostics count lines of the
  // specialised text; its name says where in the .test file it began.
  auto from_file = [&](const char* stage, uint32_t line) {
    return std::string(stage) + " shader (" + file_label + ":" + std::to_string(line) + ", specialised)";
  };
  ShaderPair pair;
  switch (variant) {
    case ShaderVariant::Vertex:
      pair.vertex = make_source(from_file("vertex", spec.both_line), specialise_vertex_source(spec), 1);
      pair.fragment = make_source("generated fragment shader", generated_fragment_shader(spec), 1);
      break;
    case ShaderVariant::Fragment:
      pair.vertex = make_source("generated vertex shader", generated_vertex_shader(spec), 1);
      pair.fragment = make_source(from_file("fragment", spec.both_line), specialise_fragment_source(spec), 1);
      break;
    case ShaderVariant::Complete:
      if (spec.vertex_sources.size() != 1 || spec.fragment_sources.size() != 1) {
        throw DeqpTemplateError("more than one source per stage is not supported");
      }
      pair.vertex = make_source(from_file("vertex", spec.vertex_line),
                                substitute_template(spec.vertex_sources[0], complete_vertex_parameters(spec)), 1);
      pair.fragment = make_source(from_file("fragment", spec.fragment_line),
                                  substitute_template(spec.fragment_sources[0], complete_fragment_parameters(spec)), 1);
      break;
  }
  return pair;
}

CaseResult run_variant(const DeqpCase& spec, ShaderVariant variant, const std::string& file_label,
                       const ConformOptions& options) {
  CaseResult result;
  result.name = variant_test_name(spec, variant);
  try {
    if (spec.version != "100" && spec.version != "100 es") {
      result.status = CaseStatus::Skip;
      result.reason = "GLSL ES " + spec.version + " is not supported (glint runs GLSL ES 1.00)";
      return result;
    }
    const ShaderPair sources = specialise_variant(spec, variant, file_label);
    MaterialOptions material;
    material.raw = true;
    const CompiledPair compiled = compile_pair(sources, material);
    CaseResult judged = judge(spec, compiled, options);
    judged.name = result.name;
    return judged;
  } catch (const std::exception& error) {
    result.status = CaseStatus::Fail;
    result.reason = "internal error: " + one_line(error.what());
  } catch (...) {
    result.status = CaseStatus::Fail;
    result.reason = "internal error: unknown exception";
  }
  return result;
}

std::vector<CaseResult> run_deqp_case(const DeqpCase& spec, const std::string& file_label,
                                      const ConformOptions& options) {
  std::vector<CaseResult> results;
  for (ShaderVariant variant : case_variants(spec)) results.push_back(run_variant(spec, variant, file_label, options));
  return results;
}

bool matches_glob(const std::string& name, const std::string& glob) {
  return fnmatch(glob.c_str(), name.c_str(), 0) == 0;
}

FileResult run_deqp_file(const std::string& path, const std::string& filter, const ConformOptions& options) {
  FileResult file;
  const std::filesystem::path file_path(path);
  file.file = file_path.filename().string();
  const std::string stem = file_path.stem().string();
  DeqpFile parsed;
  try {
    parsed = parse_deqp_file(path);
  } catch (const std::exception& error) {
    file.cases.push_back({"(parse)", CaseStatus::Fail, one_line(error.what())});
    file.failed = 1;
    return file;
  }
  for (const DeqpCase& spec : parsed.cases) {
    for (ShaderVariant variant : case_variants(spec)) {
      const std::string name = variant_test_name(spec, variant);
      if (!filter.empty() && !matches_glob(name, filter) && !matches_glob(stem + "." + name, filter)) continue;
      CaseResult result = run_variant(spec, variant, file.file, options);
      if (result.status == CaseStatus::Pass) ++file.passed;
      else if (result.status == CaseStatus::Fail) ++file.failed;
      else ++file.skipped;
      file.cases.push_back(std::move(result));
    }
  }
  return file;
}

}  // namespace glint
