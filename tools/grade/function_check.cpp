#include "tools/grade/function_check.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "interp/executor.h"

namespace glint::grade {

namespace {

int component_count(const std::string& type) {
  if (type == "float") return 1;
  if (type == "vec2") return 2;
  if (type == "vec3") return 3;
  return 4;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// A fixed-seed generator, so every run samples the same inputs.
class SampleRandom {
 public:
  explicit SampleRandom(uint64_t seed) : state_(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  float unit() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return static_cast<float>((state_ >> 40) & 0xFFFFFF) / 16777216.0f;
  }

 private:
  uint64_t state_;
};

uint64_t name_seed(const std::string& name) {
  uint64_t hash = 1469598103934665603ull;
  for (char c : name) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash;
}

void push_vector(std::vector<float>& values, glm::vec3 value, int components) {
  for (int i = 0; i < components; ++i) values.push_back(i < 3 ? value[i] : 1.0f);
}

struct Extreme {
  glm::vec3 normal, light, view;
  const char* label;
};

MaterialOptions grading_options() {
  MaterialOptions options;
  options.vertex_colors = true;
  return options;
}

// The definition of `name` in `source` that the check can call: the overload
// whose parameter types are the check's, else the first of that name.
const FunctionDefinition* find_function(const FunctionListing& listing, const std::string& name, const Check& check) {
  const FunctionDefinition* first = nullptr;
  for (const FunctionDefinition& function : listing.functions) {
    if (function.name != name) continue;
    if (first == nullptr) first = &function;
    bool same = function.parameters.size() == check.arguments.size();
    for (size_t i = 0; same && i < check.arguments.size(); ++i) same = function.parameters[i].type == check.arguments[i].type;
    if (same) return &function;
  }
  return first;
}

std::string expected_signature(const Check& check) {
  std::string text = check.return_type + " " + check.function + "(";
  for (size_t i = 0; i < check.arguments.size(); ++i)
    text += (i ? ", " : "") + check.arguments[i].type + " " + check.arguments[i].name;
  return text + ")";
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

}  // namespace

std::vector<FunctionSample> function_samples(const Check& check) {
  std::vector<FunctionSample> samples;
  // The cases students get wrong: light at the horizon (N·L = 0) and just
  // below it, the mirror direction, the viewer at grazing angles, black and white.
  const float tilt = std::sqrt(0.5f);
  const Extreme extremes[] = {
      {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, "light and viewer along the normal"},
      {{0, 0, 1}, {1, 0, 0}, {0, 0, 1}, "grazing light (N·L = 0)"},
      {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, "grazing light, viewer in the mirror direction"},
      {{0, 0, 1}, {0.9999f, 0, -0.0141f}, {-0.9999f, 0, -0.0141f}, "light just below the horizon (N·L < 0)"},
      {{0, 0, 1}, {tilt, 0, tilt}, {-tilt, 0, tilt}, "viewer in the mirror direction (R·V = 1)"},
      {{0, 0, 1}, {tilt, 0, tilt}, {0, 1, 0}, "grazing viewer (N·V = 0)"},
      {{0, 0, 1}, {0, 0, -1}, {0, 0, 1}, "light behind the surface"},
      {{0, 0, 1}, {tilt, 0, tilt}, {tilt, 0, tilt}, "viewer at the light"},
      {{0, 1, 0}, {0.0175f, 0.9998f, 0}, {0, 0.9998f, 0.0175f}, "near-normal light and viewer"},
  };
  const glm::vec3 colors[] = {{1, 1, 1}, {0, 0, 0}, {1, 0.5f, 0.25f}};
  for (size_t e = 0; e < std::size(extremes); ++e)
    for (size_t c = 0; c < std::size(colors); ++c) {
      FunctionSample sample;
      sample.label = extremes[e].label;
      for (const Argument& argument : check.arguments) {
        const int components = component_count(argument.type);
        const std::string name = lower(argument.name);
        if (argument.kind == "color") {
          push_vector(sample.values, colors[c], components);
        } else if (argument.kind == "direction") {
          glm::vec3 value = extremes[e].normal;
          if (name == "l" || name.find("light") != std::string::npos) value = extremes[e].light;
          if (name == "v" || name.find("view") != std::string::npos || name.find("eye") != std::string::npos)
            value = extremes[e].view;
          if (name == "h" || name.find("half") != std::string::npos)
            value = glm::normalize(extremes[e].light + extremes[e].view + glm::vec3(0, 0, 1e-6f));
          push_vector(sample.values, value, components);
        } else if (argument.kind == "exponent") {
          sample.values.push_back(c == 0 ? 1.0f : c == 1 ? 50.0f : 100.0f);
        } else {
          for (int i = 0; i < components; ++i) sample.values.push_back(c == 0 ? 1.0f : c == 1 ? 0.0f : 0.5f);
        }
      }
      samples.push_back(sample);
    }
  SampleRandom random(name_seed(check.name + check.function));
  while (static_cast<int>(samples.size()) < std::max(check.samples, 1) + static_cast<int>(std::size(extremes) * 3)) {
    FunctionSample sample;
    for (const Argument& argument : check.arguments) {
      const int components = component_count(argument.type);
      if (argument.kind == "direction") {
        glm::vec3 value(0.0f);
        while (glm::length(value) < 0.1f || glm::length(value) > 1.0f)
          value = glm::vec3(random.unit(), random.unit(), random.unit()) * 2.0f - 1.0f;
        push_vector(sample.values, glm::normalize(value), components);
      } else if (argument.kind == "exponent") {
        sample.values.push_back(1.0f + 99.0f * random.unit());
      } else {
        for (int i = 0; i < components; ++i) sample.values.push_back(random.unit());
      }
    }
    samples.push_back(sample);
  }
  return samples;
}

std::string describe_sample(const Check& check, const FunctionSample& sample) {
  std::string text;
  size_t at = 0;
  char number[32];
  for (const Argument& argument : check.arguments) {
    const int components = component_count(argument.type);
    text += (text.empty() ? "" : ", ") + argument.name + " = (";
    for (int i = 0; i < components && at < sample.values.size(); ++i, ++at) {
      std::snprintf(number, sizeof number, "%.4g", sample.values[at]);
      text += (i ? ", " : "") + std::string(number);
    }
    text += ")";
  }
  return text;
}

namespace {

FunctionRun run_named_function(const ShaderPair& pair, const Check& check, const std::vector<FunctionSample>& samples,
                               uint64_t step_budget) {
  FunctionRun run;
  const MaterialOptions options = grading_options();
  const FunctionListing fragment_functions = list_functions(pair.fragment, Stage::Fragment, options);
  const FunctionDefinition* function = find_function(fragment_functions, check.function, check);
  const bool in_fragment = function != nullptr;
  FunctionListing vertex_functions;
  if (!in_fragment) {
    vertex_functions = list_functions(pair.vertex, Stage::Vertex, options);
    function = find_function(vertex_functions, check.function, check);
  }
  const ShaderSource& source = in_fragment ? pair.fragment : pair.vertex;
  if (function == nullptr) {
    run.failure = "no function " + check.function + " is defined in the chosen shaders (" + pair.vertex.file +
                  (pair.vertex.id.empty() ? "" : "#" + pair.vertex.id + ", " + pair.fragment.id) + ")";
    return run;
  }
  if (function->return_type != check.return_type) {
    run.failure = check.function + " returns " + function->return_type + " (line " + std::to_string(function->line) +
                  "); the check expects " + check.return_type;
    return run;
  }
  // Arguments by position when the types agree; else by the lecture's names.
  std::vector<int> argument_of_parameter;
  bool positional = function->parameters.size() == check.arguments.size();
  for (size_t i = 0; positional && i < check.arguments.size(); ++i)
    positional = function->parameters[i].type == check.arguments[i].type;
  for (size_t p = 0; p < function->parameters.size(); ++p) {
    const FunctionParameter& parameter = function->parameters[p];
    int found = -1;
    if (positional) {
      found = static_cast<int>(p);
    } else {
      for (size_t a = 0; a < check.arguments.size(); ++a)
        if (lower(check.arguments[a].name) == lower(parameter.name) && check.arguments[a].type == parameter.type)
          found = static_cast<int>(a);
    }
    if (found < 0 || parameter.qualifier == "out" || parameter.qualifier == "inout") {
      run.failure = "the submission's " + function->signature() + " (line " + std::to_string(function->line) +
                    ") does not take the inputs this check passes, " + expected_signature(check);
      return run;
    }
    argument_of_parameter.push_back(found);
  }

  // The wrapper: the student's text with its main renamed (line numbers
  // kept), then inputs and a main that returns the function's value.
  const RenamedMain renamed = rename_main(source, in_fragment ? Stage::Fragment : Stage::Vertex, options,
                                          "glint_student_main");
  if (!renamed.error.empty()) {
    run.failure = "cannot call " + check.function + ": " + renamed.error;
    return run;
  }
  std::string wrapped = renamed.text;
  std::string declarations, call = check.function + "(";
  for (size_t a = 0; a < check.arguments.size(); ++a)
    declarations += std::string(in_fragment ? "varying " : "attribute ") + check.arguments[a].type +
                    " glint_argument_" + std::to_string(a) + ";\n";
  for (size_t p = 0; p < argument_of_parameter.size(); ++p)
    call += (p ? ", " : "") + std::string("glint_argument_") + std::to_string(argument_of_parameter[p]);
  call += ")";
  const int result_components = component_count(check.return_type);
  std::string as_vec4 = result_components == 4   ? call
                        : result_components == 3 ? "vec4(" + call + ", 0.0)"
                        : result_components == 2 ? "vec4(" + call + ", 0.0, 0.0)"
                                                 : "vec4(" + call + ", 0.0, 0.0, 0.0)";
  wrapped += "\n" + declarations + "void main() {\n  " + (in_fragment ? "gl_FragColor" : "gl_Position") + " = " +
             as_vec4 + ";\n}\n";
  ShaderPair wrapper = pair;
  if (in_fragment) {
    wrapper.fragment.text = wrapped;
    wrapper.vertex.text += "\n" + declarations;
  } else {
    wrapper.vertex.text = wrapped;
  }
  CompiledPair compiled;
  try {
    compiled = compile_pair(wrapper, options);
  } catch (const std::exception& error) {
    run.failure = std::string("cannot compile the wrapper around ") + check.function + ": " + error.what();
    return run;
  }
  if (!compiled.ok()) {
    run.failure = "the shader defining " + check.function + " does not compile:\n" + first_errors(compiled.diagnostics);
    return run;
  }
  const Program& program = in_fragment ? compiled.fragment : compiled.vertex;
  const uint32_t output = in_fragment ? program.builtins.frag_color : program.builtins.position;
  if (output == kNoRegister) {
    run.failure = "the wrapper around " + check.function + " writes no output";
    return run;
  }
  std::vector<uint32_t> argument_registers;
  for (size_t a = 0; a < check.arguments.size(); ++a) {
    const std::string name = "glint_argument_" + std::to_string(a);
    const Variable* variable = in_fragment ? program.find_varying(name) : program.find_attribute(name);
    argument_registers.push_back(variable ? variable->first_register : kNoRegister);
  }
  try {
    Executor executor(program);
    ExecutionOptions execution;
    execution.step_budget = step_budget;
    for (size_t first = 0; first < samples.size(); first += kBatchLanes) {
      const size_t count = std::min<size_t>(kBatchLanes, samples.size() - first);
      for (size_t lane = 0; lane < count; ++lane) {
        size_t at = 0;
        for (size_t a = 0; a < check.arguments.size(); ++a) {
          const int components = component_count(check.arguments[a].type);
          for (int c = 0; c < components; ++c, ++at)
            if (argument_registers[a] != kNoRegister)
              executor.lanes(argument_registers[a] + static_cast<uint32_t>(c))[lane].f = samples[first + lane].values[at];
        }
      }
      const LaneMask present = first_lanes(count);
      ExecutionError error = executor.run(present, execution);
      if (error.failed()) {
        run.failure = check.function + " stopped: " + error.message + " (line " + std::to_string(error.where.line) + ")";
        return run;
      }
      for (size_t lane = 0; lane < count; ++lane) {
        std::array<float, 4> value{};
        for (int c = 0; c < result_components; ++c) value[c] = executor.lanes(output + static_cast<uint32_t>(c))[lane].f;
        run.results.push_back(value);
      }
    }
  } catch (const std::exception& error) {
    run.failure = std::string("cannot run ") + check.function + ": " + error.what();
    return run;
  }
  run.ran = true;
  return run;
}

}  // namespace

FunctionRun run_function(const ShaderPair& pair, const Check& check, const std::vector<FunctionSample>& samples,
                         uint64_t step_budget) {
  // "BlinnPhongReflection|BlinnReflection": the first name the student defined is called.
  std::vector<std::string> names;
  std::stringstream list(check.function);
  for (std::string name; std::getline(list, name, '|');)
    if (!name.empty()) names.push_back(name);
  Check named = check;
  named.function = names.empty() ? check.function : names.front();
  const MaterialOptions options = grading_options();
  const FunctionListing fragment_functions = list_functions(pair.fragment, Stage::Fragment, options);
  const FunctionListing vertex_functions = list_functions(pair.vertex, Stage::Vertex, options);
  for (const std::string& name : names)
    if (find_function(fragment_functions, name, check) || find_function(vertex_functions, name, check)) {
      named.function = name;
      break;
    }
  return run_named_function(pair, named, samples, step_budget);
}

}  // namespace glint::grade
