#include "tools/grade/function_check.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "interp/dynamic_checks.h"
#include "interp/executor.h"
#include "tools/grade/discovery.h"
#include "tools/grade/function_listings.h"
#include "tools/scene/lowercase.h"

namespace glint::grade {

namespace {

int component_count(const std::string& type) {
  if (type == "float") return 1;
  if (type == "vec2") return 2;
  if (type == "vec3") return 3;
  return 4;
}

MaterialOptions grading_options() {
  MaterialOptions options;
  options.vertex_colors = true;
  return options;
}

std::string first_errors(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  int shown = 0;
  for (const Diagnostic& diagnostic : diagnostics) {
    if (diagnostic.severity != Diagnostic::Severity::Error || shown == 3) continue;
    text += (shown++ ? "\n" : "") + format_diagnostic(diagnostic);
  }
  return text;
}

// The functions main reaches, by name (GLSL has no recursion).
std::set<std::string> reached_from_main(const FunctionListing& listing, std::map<std::string, uint32_t>& call_lines) {
  std::set<std::string> reached;
  std::vector<std::string> pending = {"main"};
  while (!pending.empty()) {
    const std::string name = pending.back();
    pending.pop_back();
    if (!reached.insert(name).second) continue;
    for (const FunctionDefinition& function : listing.functions) {
      if (function.name != name) continue;
      for (const FunctionCall& call : function.calls) {
        if (name == "main" && !call_lines.count(call.name)) call_lines[call.name] = call.line;
        pending.push_back(call.name);
      }
    }
  }
  return reached;
}

}  // namespace

char role_by_name(const std::string& name) {
  const std::string folded = ascii_lowercase(name);
  if (folded == "c" || folded.find("col") != std::string::npos || folded == "albedo" || folded == "k") return 'C';
  if (folded == "l" || folded.find("light") != std::string::npos || folded == "ldir") return 'L';
  if (folded == "n" || folded.find("norm") != std::string::npos || folded == "nor") return 'N';
  if (folded == "v" || folded == "e" || folded.find("view") != std::string::npos || folded.find("eye") != std::string::npos ||
      folded.find("cam") != std::string::npos)
    return 'V';
  if (folded == "h" || folded.find("half") != std::string::npos) return 'H';
  return 0;
}

namespace {

// C, L, N, V for each parameter: by name when every name says one, else by
// the lecture's order. Empty when a parameter is none of them.
std::vector<char> parameter_roles(const FunctionDefinition& function, std::string& failure) {
  std::vector<char> roles;
  std::set<char> seen;
  bool by_name = true;
  for (const FunctionParameter& parameter : function.parameters) {
    const char role = role_by_name(parameter.name);
    by_name = by_name && role != 0 && seen.insert(role).second;
    roles.push_back(role);
  }
  if (!by_name) {
    static const char order[] = {'C', 'L', 'N', 'V'};
    roles.clear();
    for (size_t i = 0; i < function.parameters.size() && i < 4; ++i) roles.push_back(order[i]);
  }
  for (size_t i = 0; i < function.parameters.size(); ++i) {
    const FunctionParameter& parameter = function.parameters[i];
    const bool vector = parameter.type == "vec3" || (parameter.type == "vec4" && i < roles.size() && roles[i] == 'C');
    if (i >= roles.size() || !vector || parameter.qualifier == "out" || parameter.qualifier == "inout") {
      failure = "cannot call " + function.signature() + " (line " + std::to_string(function.line) +
                "): parameter '" + parameter.type + " " + parameter.name +
                "' is none of the lecture's inputs (vec3 C, L, N, V)";
      return {};
    }
  }
  return roles;
}

bool is_reflection_like(const FunctionDefinition& function) {
  if (function.return_type != "vec3" || function.parameters.size() < 3 || function.parameters.size() > 4) return false;
  for (const FunctionParameter& parameter : function.parameters)
    if (parameter.type != "vec3") return false;
  return true;
}

// What one wrapped call needs: which function, where, what each argument is.
struct WrappedCall {
  const ShaderPair* pair = nullptr;
  Stage stage = Stage::Fragment;
  const FunctionDefinition* function = nullptr;
  // No function: both shaders as they are, the colour at each point what the "function" returns.
  bool whole_shader = false;
  std::vector<std::string> argument_types;  // one per parameter
  std::string return_type;
  // The inputs of each sample: the arguments' components, and (for functions
  // that read globals) the shading point the globals are set from.
  std::vector<std::vector<float>> arguments;
  std::vector<ShadingPoint> points;
  uint64_t step_budget = 0;
};

struct WrappedResult {
  bool ran = false;
  std::string failure;
  std::vector<std::array<float, 4>> values;
  std::vector<std::string> undefined;
};

void set_vector(Executor& executor, uint32_t first, int components, int lane, glm::dvec3 value, float w) {
  for (int c = 0; c < components; ++c)
    executor.lanes(first + static_cast<uint32_t>(c))[lane].f = c < 3 ? static_cast<float>(value[c]) : w;
}

// The globals of one point: identity matrices, so object, world and view
// space are one; the surface at p = -2V, so normalize(-p) and
// normalize(cameraPosition - p) (the camera at the origin) are both V; the
// light at p + 2L.
void set_point_inputs(Executor& executor, const Program& program, int lane, const ShadingPoint& point) {
  const glm::dvec3 position = -2.0 * point.V;
  for (const Variable& uniform : program.uniforms) {
    if (uniform.first_register == kNoRegister) continue;
    const std::string name = ascii_lowercase(uniform.name);
    const uint32_t count = uniform.type.register_count();
    if (uniform.type.is_matrix()) {
      const int size = uniform.type.vector_size;
      for (uint32_t r = 0; r < count; ++r)
        executor.lanes(uniform.first_register + r)[lane].f = (int(r) / size == int(r) % size) ? 1.0f : 0.0f;
      continue;
    }
    if (uniform.type.base != Type::Base::Float || uniform.type.is_array() || count < 3) continue;
    if (name.find("light") != std::string::npos) {
      set_vector(executor, uniform.first_register, static_cast<int>(count), lane, position + 2.0 * point.L, 1.0f);
    } else if (name.find("camera") != std::string::npos || name.find("eye") != std::string::npos ||
               name.find("view") != std::string::npos) {
      set_vector(executor, uniform.first_register, static_cast<int>(count), lane, glm::dvec3(0.0), 1.0f);
    }
  }
  for (const Variable& attribute : program.attributes) {
    if (attribute.first_register == kNoRegister) continue;
    const int components = static_cast<int>(attribute.type.register_count());
    if (attribute.name == "position") set_vector(executor, attribute.first_register, components, lane, position, 1.0f);
    if (attribute.name == "normal") set_vector(executor, attribute.first_register, components, lane, point.N, 0.0f);
    if (attribute.name == "color") set_vector(executor, attribute.first_register, components, lane, point.C, 1.0f);
  }
}

// glint check's findings of one run, as "file:line: message [kind]".
void add_findings(const DynamicChecker& checker, const Program& program, std::vector<std::string>& lines) {
  for (const DynamicFinding& finding : checker.findings()) {
    const std::string file = finding.where.file < program.files.size() ? program.files[finding.where.file] : "";
    std::string line = file + ":" + std::to_string(finding.where.line) + ": " + finding.message + " [" +
                       check_kind_name(finding.kind) + "]";
    if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
  }
}

WrappedResult run_wrapped(const WrappedCall& call) {
  WrappedResult result;
  const ShaderPair& pair = *call.pair;
  const bool in_fragment = call.whole_shader || call.stage == Stage::Fragment;
  const std::string name = call.whole_shader ? std::string("main") : call.function->name;
  const MaterialOptions options = grading_options();
  ShaderPair wrapper = pair;
  bool with_point = call.whole_shader && !call.points.empty();
  if (!call.whole_shader) {
    const ShaderSource& source = in_fragment ? pair.fragment : pair.vertex;
    const RenamedMain renamed = rename_main(source, call.stage, options, "glint_student_main");
    if (!renamed.error.empty()) {
      result.failure = "cannot call " + name + ": " + renamed.error;
      return result;
    }
    // Globals main writes (a V or L main computes for the function) need main to run first.
    bool reads_globals = false, main_first = false;
    for (const GlobalRead& read : call.function->globals) {
      reads_globals = true;
      main_first = main_first || read.storage == "global" || (!in_fragment && read.storage == "varying");
    }
    with_point = reads_globals && !call.points.empty();
    std::string declarations, arguments;
    for (size_t a = 0; a < call.argument_types.size(); ++a) {
      declarations += std::string(in_fragment ? "varying " : "attribute ") + call.argument_types[a] + " glint_argument_" +
                      std::to_string(a) + ";\n";
      arguments += (a ? ", " : "") + std::string("glint_argument_") + std::to_string(a);
    }
    const std::string value = name + "(" + arguments + ")";
    const int components = component_count(call.return_type);
    const std::string as_vec4 = components == 4   ? value
                                : components == 3 ? "vec4(" + value + ", 0.0)"
                                : components == 2 ? "vec4(" + value + ", 0.0, 0.0)"
                                                  : "vec4(" + value + ", 0.0, 0.0, 0.0)";
    // The student's text keeps its lines; the wrapper comes after it.
    const std::string wrapped = renamed.text + "\n" + declarations + "void main() {\n  " +
                                (with_point && main_first ? "glint_student_main();\n  " : "") +
                                (in_fragment ? "gl_FragColor" : "gl_Position") + " = " + as_vec4 + ";\n}\n";
    if (in_fragment) {
      wrapper.fragment.text = wrapped;
      wrapper.vertex.text += "\n" + declarations;
    } else {
      wrapper.vertex.text = wrapped;
    }
  }
  const int result_components = call.whole_shader ? 3 : component_count(call.return_type);
  CompiledPair compiled;
  try {
    compiled = compile_pair(wrapper, options);
  } catch (const std::exception& error) {
    result.failure = "cannot compile the wrapper around " + name + ": " + error.what();
    return result;
  }
  if (!compiled.ok()) {
    result.failure = "the shader defining " + name + " does not compile:\n" + first_errors(compiled.diagnostics);
    return result;
  }
  const Program& program = in_fragment ? compiled.fragment : compiled.vertex;
  uint32_t output = in_fragment ? program.builtins.frag_color : program.builtins.position;
  if (call.whole_shader && output == kNoRegister) output = program.builtins.frag_data;
  if (output == kNoRegister) {
    result.failure = "the wrapper around " + name + " writes no output";
    return result;
  }
  std::vector<uint32_t> argument_registers;
  for (size_t a = 0; a < call.argument_types.size(); ++a) {
    const std::string name = "glint_argument_" + std::to_string(a);
    const Variable* variable = in_fragment ? program.find_varying(name) : program.find_attribute(name);
    argument_registers.push_back(variable ? variable->first_register : kNoRegister);
  }
  try {
    Executor executor(program);
    std::unique_ptr<Executor> vertex_executor;
    if (with_point && in_fragment) vertex_executor = std::make_unique<Executor>(compiled.vertex);
    ExecutionOptions execution;
    execution.step_budget = call.step_budget;
    const size_t samples = call.arguments.size();
    std::vector<std::string> vertex_findings;
    for (size_t first = 0; first < samples; first += kBatchLanes) {
      const int count = static_cast<int>(std::min<size_t>(kBatchLanes, samples - first));
      const LaneMask present = first_lanes(count);
      auto describe = [&](int lane) { return LaneName{"input " + std::to_string(first + static_cast<size_t>(lane)), first + static_cast<uint64_t>(lane)}; };
      if (with_point) {
        for (int lane = 0; lane < count; ++lane) set_point_inputs(executor, program, lane, call.points[first + lane]);
        if (vertex_executor) {
          // The student's vertex shader on the point's vertex gives the varyings.
          for (int lane = 0; lane < count; ++lane)
            set_point_inputs(*vertex_executor, compiled.vertex, lane, call.points[first + lane]);
          DynamicChecker vertex_checker(compiled.vertex, DynamicCheckOptions{});
          vertex_checker.begin_batch(*vertex_executor, present, describe);
          ExecutionError error = vertex_executor->run(present, execution, &vertex_checker);
          vertex_checker.end_batch(present);
          if (error.failed()) {
            result.failure = "the vertex shader stopped: " + error.message + " (line " + std::to_string(error.where.line) + ")";
            return result;
          }
          vertex_findings.clear();
          add_findings(vertex_checker, compiled.vertex, vertex_findings);
          for (const Variable& varying : program.varyings) {
            const Variable* written = compiled.vertex.find_varying(varying.name);
            if (varying.first_register == kNoRegister || written == nullptr || written->first_register == kNoRegister) continue;
            for (uint32_t c = 0; c < varying.type.register_count(); ++c)
              for (int lane = 0; lane < count; ++lane)
                executor.lanes(varying.first_register + c)[lane] = vertex_executor->lanes(written->first_register + c)[lane];
          }
        }
      }
      for (int lane = 0; lane < count; ++lane) {
        size_t at = 0;
        const std::vector<float>& values = call.arguments[first + static_cast<size_t>(lane)];
        for (size_t a = 0; a < call.argument_types.size(); ++a) {
          const int components = component_count(call.argument_types[a]);
          for (int c = 0; c < components; ++c, ++at)
            if (argument_registers[a] != kNoRegister && at < values.size())
              executor.lanes(argument_registers[a] + static_cast<uint32_t>(c))[lane].f = values[at];
        }
      }
      ExecutionError error = executor.run(present, execution);
      if (error.failed()) {
        result.failure = name + " stopped: " + error.message + " (line " + std::to_string(error.where.line) + ")";
        return result;
      }
      LaneMask undefined = 0;
      for (int lane = 0; lane < count; ++lane) {
        std::array<float, 4> values{};
        for (int c = 0; c < result_components; ++c) {
          values[c] = executor.lanes(output + static_cast<uint32_t>(c))[lane].f;
          if (!std::isfinite(values[c])) undefined |= LaneMask{1} << lane;
        }
        result.values.push_back(values);
      }
      if (undefined != 0) {
        // Where the NaN or Inf comes from: glint check's findings on those inputs alone.
        result.undefined.insert(result.undefined.end(), vertex_findings.begin(), vertex_findings.end());
        DynamicChecker checker(program, DynamicCheckOptions{});
        checker.begin_batch(executor, undefined, describe);
        executor.run(undefined, execution, &checker);
        checker.end_batch(undefined);
        add_findings(checker, program, result.undefined);
      }
    }
  } catch (const std::exception& error) {
    result.failure = "cannot run " + name + ": " + error.what();
    return result;
  }
  result.ran = true;
  return result;
}

}  // namespace

ReflectionFunction find_reflection_function(const ShaderPair& pair, const std::vector<std::string>& names) {
  ReflectionFunction found;
  const MaterialOptions options = grading_options();
  struct StageListing {
    Stage stage;
    const ShaderSource* source;
    FunctionListing listing;
    std::set<std::string> reached;
    std::map<std::string, uint32_t> call_lines;
  };
  std::vector<StageListing> stages;
  for (const auto& [stage, source] : {std::pair{Stage::Fragment, &pair.fragment}, std::pair{Stage::Vertex, &pair.vertex}}) {
    StageListing entry{stage, source, listed_functions(*source, stage, options), {}, {}};
    entry.reached = reached_from_main(entry.listing, entry.call_lines);
    stages.push_back(std::move(entry));
  }
  // Best: a named function main calls; then a named one; then one that looks like a reflection model and is called.
  const FunctionDefinition* chosen = nullptr;
  const StageListing* chosen_stage = nullptr;
  int chosen_rank = 4;
  for (const StageListing& entry : stages)
    for (const FunctionDefinition& function : entry.listing.functions) {
      if (function.name == "main") continue;
      bool named = false;
      for (const std::string& name : names) named = named || tolerant_match(name, function.name);
      const bool called = entry.reached.count(function.name) > 0;
      const int rank = named && called ? 0 : named ? 1 : called && is_reflection_like(function) ? 2 : 4;
      if (rank < chosen_rank) {
        chosen_rank = rank;
        chosen = &function;
        chosen_stage = &entry;
      }
    }
  // A named function main never calls is a leftover: what is drawn is main's own colour.
  if (chosen == nullptr || chosen_rank == 1) {
    for (const FunctionDefinition& function : stages.front().listing.functions)
      if (function.name == "main") {
        found.found = found.whole_shader = found.called = true;
        found.stage = Stage::Fragment;
        found.source = &pair.fragment;
        found.definition = function;
        found.definition.return_type = "vec3";
        return found;
      }
    std::string wanted;
    for (const std::string& name : names) wanted += (wanted.empty() ? "" : ", ") + name;
    found.failure = "no function " + wanted + " is defined in " + pair.vertex.file +
                    (pair.vertex.id.empty() ? "" : "#" + pair.vertex.id + " or " + pair.fragment.id) +
                    ", and the fragment shader has no main to judge instead";
    return found;
  }
  found.stage = chosen_stage->stage;
  found.source = chosen_stage->source;
  found.definition = *chosen;
  found.called = chosen_stage->reached.count(chosen->name) > 0;
  auto line = chosen_stage->call_lines.find(chosen->name);
  found.call_line = line == chosen_stage->call_lines.end() ? 0 : line->second;
  if (chosen->return_type != "vec3" && chosen->return_type != "vec4") {
    found.failure = chosen->signature() + " (line " + std::to_string(chosen->line) + ") returns " + chosen->return_type +
                    "; a reflection model returns the colour, a vec3";
    return found;
  }
  found.roles = parameter_roles(*chosen, found.failure);
  found.found = found.failure.empty();
  return found;
}

FunctionRun run_reflection_function(const ShaderPair& pair, const ReflectionFunction& function,
                                    const std::vector<ShadingPoint>& points, uint64_t step_budget) {
  FunctionRun run;
  WrappedCall call;
  call.pair = &pair;
  call.stage = function.stage;
  call.function = &function.definition;
  call.whole_shader = function.whole_shader;
  call.return_type = function.definition.return_type;
  call.points = points;
  call.step_budget = step_budget;
  for (const FunctionParameter& parameter : function.definition.parameters) call.argument_types.push_back(parameter.type);
  for (const ShadingPoint& point : points) {
    std::vector<float> values;
    for (size_t p = 0; p < function.roles.size(); ++p) {
      glm::dvec3 value = point.N;
      switch (function.roles[p]) {
        case 'C': value = point.C; break;
        case 'L': value = point.L; break;
        case 'V': value = point.V; break;
        case 'H': value = glm::normalize(point.L + point.V + glm::dvec3(0, 0, 1e-9)); break;
        default: break;
      }
      for (int c = 0; c < component_count(call.argument_types[p]); ++c) values.push_back(c < 3 ? float(value[c]) : 1.0f);
    }
    call.arguments.push_back(values);
  }
  WrappedResult result = run_wrapped(call);
  run.ran = result.ran;
  run.failure = result.failure;
  run.undefined = result.undefined;
  for (const std::array<float, 4>& value : result.values) run.results.emplace_back(value[0], value[1], value[2]);
  return run;
}

std::vector<FunctionSample> function_samples(const Check& check) {
  // Deterministic: the same shading points as the reflection checks, spelled as the check's arguments.
  const std::vector<ShadingPoint> points = shading_points(static_cast<size_t>(std::max(check.samples, 1)), 0x5eed);
  std::vector<FunctionSample> samples;
  for (size_t i = 0; i < points.size(); ++i) {
    const ShadingPoint& point = points[i];
    FunctionSample sample;
    sample.label = point.label;
    const double scalar = point.label.empty() ? point.C.x : (i % 3 == 0 ? 1.0 : i % 3 == 1 ? 0.0 : 0.5);
    for (const Argument& argument : check.arguments) {
      const int components = component_count(argument.type);
      const std::string name = ascii_lowercase(argument.name);
      glm::dvec3 value = point.N;
      if (argument.kind == "color") value = point.C;
      if (name == "l" || name.find("light") != std::string::npos) value = point.L;
      if (name == "v" || name.find("view") != std::string::npos || name.find("eye") != std::string::npos) value = point.V;
      if (argument.kind == "scalar") {
        for (int c = 0; c < components; ++c) sample.values.push_back(static_cast<float>(scalar));
      } else if (argument.kind == "exponent") {
        sample.values.push_back(static_cast<float>(1.0 + 99.0 * point.C.y));
      } else {
        for (int c = 0; c < components; ++c) sample.values.push_back(c < 3 ? static_cast<float>(value[c]) : 1.0f);
      }
    }
    samples.push_back(sample);
  }
  return samples;
}

GenericRun run_function(const ShaderPair& pair, const Check& check, const std::vector<FunctionSample>& samples,
                        uint64_t step_budget) {
  GenericRun run;
  // "BlinnPhongReflection|BlinnReflection": the first name the student defined is called.
  std::vector<std::string> names;
  std::stringstream list(check.function);
  for (std::string name; std::getline(list, name, '|');)
    if (!name.empty()) names.push_back(name);
  const MaterialOptions options = grading_options();
  const FunctionListing fragment_functions = listed_functions(pair.fragment, Stage::Fragment, options);
  const FunctionListing vertex_functions = listed_functions(pair.vertex, Stage::Vertex, options);
  const FunctionDefinition* function = nullptr;
  bool in_fragment = true;
  for (const std::string& name : names) {
    for (const auto& [listing, fragment] : {std::pair{&fragment_functions, true}, std::pair{&vertex_functions, false}}) {
      for (const FunctionDefinition& candidate : listing->functions) {
        if (candidate.name != name || function != nullptr) continue;
        bool same = candidate.parameters.size() == check.arguments.size();
        for (size_t i = 0; same && i < check.arguments.size(); ++i) same = candidate.parameters[i].type == check.arguments[i].type;
        if (same) {
          function = &candidate;
          in_fragment = fragment;
        }
      }
    }
  }
  if (function == nullptr) {
    std::string expected = check.return_type + " " + (names.empty() ? check.function : names.front()) + "(";
    for (size_t i = 0; i < check.arguments.size(); ++i)
      expected += (i ? ", " : "") + check.arguments[i].type + " " + check.arguments[i].name;
    run.failure = "no function " + expected + ") is defined in the chosen shaders (" + pair.vertex.file +
                  (pair.vertex.id.empty() ? "" : "#" + pair.vertex.id + ", " + pair.fragment.id) + ")";
    return run;
  }
  if (function->return_type != check.return_type) {
    run.failure = function->name + " returns " + function->return_type + " (line " + std::to_string(function->line) +
                  "); the check expects " + check.return_type;
    return run;
  }
  WrappedCall call;
  call.pair = &pair;
  call.stage = in_fragment ? Stage::Fragment : Stage::Vertex;
  call.function = function;
  call.return_type = check.return_type;
  call.step_budget = step_budget;
  for (const Argument& argument : check.arguments) call.argument_types.push_back(argument.type);
  for (const FunctionSample& sample : samples) call.arguments.push_back(sample.values);
  WrappedResult result = run_wrapped(call);
  run.ran = result.ran;
  run.failure = result.failure;
  run.results = result.values;
  run.undefined = result.undefined;
  return run;
}

std::string vector_text(const double* values, int components) {
  std::string text = "(";
  char number[32];
  for (int i = 0; i < components; ++i) {
    const double value = values[i];
    if (std::isnan(value)) std::snprintf(number, sizeof number, "NaN");
    else if (std::isinf(value)) std::snprintf(number, sizeof number, value > 0 ? "Inf" : "-Inf");
    else std::snprintf(number, sizeof number, "%.4g", value == 0.0 ? 0.0 : value);
    text += (i ? ", " : "") + std::string(number);
  }
  return text + ")";
}

std::string describe_sample(const Check& check, const FunctionSample& sample) {
  std::string text;
  size_t at = 0;
  for (const Argument& argument : check.arguments) {
    const int components = component_count(argument.type);
    std::vector<double> values;
    for (int i = 0; i < components && at < sample.values.size(); ++i, ++at) values.push_back(sample.values[at]);
    text += (text.empty() ? "" : ", ") + argument.name + " = " + vector_text(values.data(), static_cast<int>(values.size()));
  }
  return text;
}

std::string describe_point(const ShadingPoint& point) {
  return "C = " + vector_text(&point.C.x, 3) + ", L = " + vector_text(&point.L.x, 3) + ", N = " +
         vector_text(&point.N.x, 3) + ", V = " + vector_text(&point.V.x, 3);
}

}  // namespace glint::grade
