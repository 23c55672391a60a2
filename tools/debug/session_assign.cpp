// `set var NAME = EXPR` (and `print NAME = EXPR`): the variable takes its
// new value as the current step begins, and the invocation is recorded
// again from its start with that value, so every later value follows from
// it. What the shader may not write (uniforms, a fragment shader's
// varyings, attributes, built-in inputs, constants) is refused, as GLSL
// ES 1.00 refuses it, with what to do instead.
#include <algorithm>

#include "tools/debug/session.h"
#include "tools/trace/trace_format.h"

namespace glint {

namespace {

// "a float", "an int", "an ivec2".
std::string with_article(const std::string& type) {
  return (type[0] == 'i' || type[0] == 'a' || type[0] == 'e' || type[0] == 'o' || type[0] == 'u' ? "an " : "a ") + type;
}

bool is_integer_literal(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

bool Session::evaluate_whole(const std::string& expression, Evaluation& value) {
  value = evaluate(expression);
  if (!value.ok()) {
    out_ << value.error << "\n";
    return false;
  }
  if (!value.assigned.empty()) {
    out_ << "'" << expression << "' needs a part of a variable the shader has not written yet, so it has no value to set.\n";
    return false;
  }
  return true;
}

bool Session::set_variable(const std::string& text) {
  AssignmentText assignment;
  if (!split_assignment(text, assignment) || assignment.target.empty()) {
    out_ << "set var needs NAME = EXPR, e.g. set var ka = 0.5\n";
    return false;
  }
  return assign(assignment);
}

namespace {

// Why a variable cannot be set, in the student's terms; "" when it can.
std::string read_only_reason(const std::string& name, const std::string& role) {
  if (role == "uniform") {
    return "'" + name + "' is a uniform: the draw gives every invocation the same value, and GLSL ES 1.00 §4.3.4 "
           "makes it read-only, so glint cannot change it for this one. Set a local that holds it instead, or change "
           "the uniform in the scene (the material's uniforms) and run glint again.";
  }
  if (role == "varying") {
    return "'" + name + "' is a varying: the fragment shader reads it as the rasterizer interpolated it, and GLSL ES "
           "1.00 §4.3.5 makes it read-only there. Set a local that holds it instead (e.g. the normalized copy), or "
           "step through the vertex shader that writes it ('vertex 0').";
  }
  if (role == "attribute") {
    return "'" + name + "' is an attribute: each vertex reads it from the geometry, and GLSL ES 1.00 §4.3.3 makes it "
           "read-only. Set a local that holds it instead.";
  }
  if (role == "built-in") {
    return "'" + name + "' is a built-in input the rasterizer gives, read-only (GLSL ES 1.00 §7.2). Set a local that "
           "holds it instead, or open another pixel with 'pixel X,Y'.";
  }
  if (role == "const") {
    return "'" + name + "' is a const: its value is built into the compiled shader (GLSL ES 1.00 §4.3.2). Change its "
           "declaration and run glint again, or print an expression with the value you want written out.";
  }
  return "";
}

}  // namespace

bool Session::assign(const AssignmentText& assignment) {
  if (!require_running()) return false;
  Invocation& invocation = current();
  if (invocation.at_end()) {
    out_ << (invocation.recording.stop.stopped
                 ? "The shader stopped at the step budget here, and nothing after it was recorded, so a new value "
                   "would change nothing. 'reverse-step' goes back to where the variable is used.\n"
                 : "The shader has finished: nothing runs after this point. 'reverse-step' goes back to where the "
                   "variable is used.\n");
    return false;
  }
  std::string name, error;
  std::vector<Accessor> accessors;
  if (assignment.target.rfind('$', 0) == 0) {
    out_ << assignment.target << " is a value printed before; it cannot be set (set var NAME = EXPR sets a variable).\n";
    return false;
  }
  if (!parse_target(assignment.target, name, accessors, error)) {
    out_ << error << "\n";
    return false;
  }

  // What the name is here: the shader may write its locals, globals and outputs only.
  const Program& shader = program();
  const uint32_t call = call_at(invocation.position);
  const Scope scope = scope_at(shader, pc_at(invocation.position), call);
  Type type;
  uint32_t first = kNoRegister;
  std::string role;
  for (size_t i = 0; i < scope.variables.size() && first == kNoRegister; ++i) {
    if (scope.variables[i].name != name) continue;
    first = scope.first_registers[i];
    type = scope.variables[i].type;
    const auto holds = [&](const std::vector<Variable>& list) {
      return std::any_of(list.begin(), list.end(), [&](const Variable& variable) {
        return variable.name == name && variable.first_register == first;
      });
    };
    const bool local = std::any_of(shader.locals.begin(), shader.locals.end(), [&](const LocalVariable& local) {
      return local.call == call && local.variable.name == name && local.variable.first_register == first;
    });
    if (!local && !holds(shader.globals)) {
      if (holds(shader.uniforms)) role = "uniform";
      if (holds(shader.attributes)) role = "attribute";
      if (holds(shader.varyings) && shader.stage == Stage::Fragment) role = "varying";
    }
  }
  if (first == kNoRegister) {
    const BuiltinRegisters& builtins = shader.builtins;
    const std::pair<const char*, std::pair<uint32_t, uint8_t>> outputs[] = {
        {"gl_FragColor", {builtins.frag_color, 4}}, {"gl_Position", {builtins.position, 4}},
        {"gl_PointSize", {builtins.point_size, 1}}};
    for (const auto& [output, where] : outputs) {
      if (name != output) continue;
      if (where.first == kNoRegister) {
        out_ << "The shader never writes " << name << ", so there is nothing of it to set.\n";
        return false;
      }
      first = where.first;
      type.base = Type::Base::Float;
      type.vector_size = where.second;
    }
    if (name == "gl_FragData" && builtins.frag_data != kNoRegister) {
      first = builtins.frag_data;
      type.base = Type::Base::Float;
      type.vector_size = 4;
      type.array_size = builtins.frag_data_count;
    }
    if (name == "gl_FragCoord" || name == "gl_FrontFacing" || name == "gl_PointCoord") role = "built-in";
    for (const UnreadInput& input : invocation.recording.unread) {
      if (input.name != name) continue;
      role = input.role == UnreadInput::Role::Uniform   ? "uniform"
             : input.role == UnreadInput::Role::Varying ? "varying"
             : input.role == UnreadInput::Role::BuiltIn ? "built-in"
                                                         : "attribute";
    }
    for (const FileConstant& constant : facts().constants) {
      if (constant.name == name) role = "const";
    }
  }
  if (!role.empty()) {
    out_ << read_only_reason(name, role) << "\n";
    return false;
  }
  if (first == kNoRegister) {
    out_ << "No symbol \"" << name << "\" in current context.\n";
    return false;
  }

  // The registers the accessors pick.
  std::vector<uint32_t> registers;
  for (uint32_t k = 0; k < type.register_count(); ++k) registers.push_back(first + k);
  std::string spelled = name;
  for (const Accessor& accessor : accessors) {
    if (accessor.index) {
      Evaluation index;
      if (!evaluate_whole(accessor.text, index)) return false;
      if (index.type.glsl_name() != "int") {
        out_ << "An index must be an int; '" << accessor.text << "' is " << with_article(index.type.glsl_name()) << ".\n";
        return false;
      }
      const int32_t at = index.lanes[static_cast<size_t>(evaluation_lane())][0].i;
      uint32_t count, size;
      Type element;
      if (type.is_array()) {
        element = type;
        element.array_size = 0;
        count = type.array_size;
      } else if (type.is_matrix()) {
        element.base = Type::Base::Float;
        element.vector_size = type.vector_size;
        count = type.matrix_columns;
      } else if (type.vector_size > 1) {
        element.base = type.base;
        count = type.vector_size;
      } else {
        out_ << "'" << spelled << "' is " << with_article(type.glsl_name()) << ": it has no elements to index.\n";
        return false;
      }
      size = element.register_count();
      if (at < 0 || static_cast<uint32_t>(at) >= count) {
        out_ << "Index " << at << " is outside '" << spelled << "' (" << type.glsl_name() << ": 0.." << count - 1
             << ").\n";
        return false;
      }
      registers = std::vector<uint32_t>(registers.begin() + at * size, registers.begin() + (at + 1) * size);
      type = element;
      spelled += "[" + accessor.text + "]";
      continue;
    }
    if (type.base == Type::Base::Struct && !type.is_array()) {
      uint32_t offset = 0;
      const Type::Field* field = nullptr;
      for (const Type::Field& candidate : type.fields) {
        if (candidate.name == accessor.text) {
          field = &candidate;
          break;
        }
        offset += candidate.type.register_count();
      }
      if (field == nullptr) {
        out_ << "'" << spelled << "' (" << type.glsl_name() << ") has no field '" << accessor.text << "'.\n";
        return false;
      }
      registers = std::vector<uint32_t>(registers.begin() + offset,
                                        registers.begin() + offset + field->type.register_count());
      const Type next = field->type;
      type = next;
    } else if (!type.is_array() && !type.is_matrix() && type.vector_size > 1) {
      // GLSL ES 1.00 §5.5: a swizzle names components of one set, and an assigned one names each once.
      const std::string sets[] = {"xyzw", "rgba", "stpq"};
      std::vector<uint32_t> picked;
      bool valid = false;
      for (const std::string& set : sets) {
        if (set.find(accessor.text[0]) == std::string::npos) continue;
        valid = accessor.text.size() <= 4;
        for (char component : accessor.text) {
          const size_t at = set.find(component);
          valid = valid && at != std::string::npos && at < type.vector_size;
          if (valid) picked.push_back(registers[at]);
        }
      }
      std::vector<uint32_t> sorted = picked;
      std::sort(sorted.begin(), sorted.end());
      if (!valid || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        out_ << "'" << accessor.text << "' does not name components of '" << spelled << "' (" << type.glsl_name()
             << ") once each, as an assigned swizzle must.\n";
        return false;
      }
      registers = picked;
      type.vector_size = static_cast<uint8_t>(picked.size());
    } else {
      out_ << "'" << spelled << "' is " << with_article(type.glsl_name()) << ": it has no field '" << accessor.text << "'.\n";
      return false;
    }
    spelled += "." + accessor.text;
  }

  const std::string value_text = assignment.operation == "="
                                     ? assignment.value
                                     : "(" + assignment.target + ") " + assignment.operation.substr(0, 1) + " (" +
                                           assignment.value + ")";
  Evaluation value;
  if (!evaluate_whole(value_text, value)) return false;
  if (value.type.glsl_name() != type.glsl_name()) {
    out_ << "'" << spelled << "' is " << with_article(type.glsl_name()) << " and '" << assignment.value << "' "
         << with_article(value.type.glsl_name()) << ": GLSL ES 1.00 has no implicit conversions (§4.1.10); write "
         << (is_integer_literal(assignment.value) && type.glsl_name() == "float" ? assignment.value + ".0"
                                                                                  : type.glsl_name() + "(" + assignment.value + ")")
         << ".\n";
    return false;
  }

  // The edits made before this step stay; those made after it belonged to a run that no longer happens.
  const size_t position = invocation.position;
  const size_t lane = static_cast<size_t>(evaluation_lane());
  std::vector<RegisterEdit> edits;
  size_t dropped = 0;
  for (const RegisterEdit& edit : invocation.recording.edits) {
    if (edit.position > position) {
      ++dropped;
    } else if (edit.position < position || std::find(registers.begin(), registers.end(), edit.reg) == registers.end()) {
      edits.push_back(edit);
    }
  }
  for (size_t k = 0; k < registers.size(); ++k) {
    RegisterEdit edit;
    edit.position = position;
    edit.reg = registers[k];
    edit.value = value.lanes[lane][k];
    edits.push_back(edit);
  }
  const std::string before = ending_text(invocation);
  const uint32_t line = line_at(position);
  const std::string description = invocation.recording.description;
  if (!replay_with_edits(invocation.recording, edits)) {
    out_ << "glint could not run the invocation to this point again, so nothing was changed.\n";
    return false;
  }
  auto fresh = std::make_unique<Invocation>(std::move(invocation.recording));
  fresh->running = true;
  while (fresh->position < position && fresh->forward()) {
  }
  std::unique_ptr<Invocation>* owner = &primary_;
  for (std::unique_ptr<Invocation>& vertex : vertices_) {
    if (vertex.get() == current_) owner = &vertex;
  }
  *owner = std::move(fresh);
  current_ = owner->get();
  const std::string after = ending_text(current());
  out_ << "Ran the " << description << " again with " << spelled << " = " << value.text(lane) << " from line " << line
       << " on: " << (after == before ? "still " + after : "now " + after + "; before, " + before) << ".\n";
  if (dropped > 0) out_ << "(The values set later in the run before are gone: that run no longer happens.)\n";
  if (current_ != primary_.get()) {
    out_ << "(The fragment keeps the varyings the draw interpolated from the vertices as they were.)\n";
  }
  return true;
}

std::string Session::ending_text(const Invocation& invocation) {
  const Recording& recording = invocation.recording;
  if (recording.stop.stopped) return "stopped at the step budget (line " + std::to_string(recording.stop.step.where.line) + ")";
  std::vector<Scalar> registers = invocation.registers;
  for (size_t at = invocation.position; at < invocation.steps(); ++at) {
    apply_step(recording.trace.steps[at], registers);
    const auto edit = invocation.edits.find(at + 1);
    if (edit != invocation.edits.end()) apply_step(edit->second, registers);
  }
  return result_text(invocation, registers);
}

std::string Session::result_text(const Invocation& invocation, const std::vector<Scalar>& registers) {
  const Program& shader = *invocation.recording.program;
  for (const TraceStep& step : invocation.recording.trace.steps) {
    if (!step.discarded) continue;
    const std::string file = step.where.file < shader.files.size() ? shader.files[step.where.file] : "?";
    return "discarded at " + file + ":" + std::to_string(step.where.line);
  }
  const bool vertex = shader.stage == Stage::Vertex;
  const uint32_t first = vertex ? shader.builtins.position
                         : shader.builtins.frag_color != kNoRegister ? shader.builtins.frag_color
                                                                     : shader.builtins.frag_data;
  if (first == kNoRegister) return "no output";
  Type type;
  type.base = Type::Base::Float;
  type.vector_size = 4;
  const NamedValue value = variable_value(shader, "", type, first, registers);
  return std::string(vertex ? "gl_Position" : "gl_FragColor") + " = " + value_text(value);
}

}  // namespace glint
