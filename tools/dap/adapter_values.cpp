// The values: scopes, their variables and the parts of a vector, matrix,
// struct or array, evaluate (hover, watch and the REPL) and setVariable.
// Every number is written with the fewest digits that read back as the
// float the shader computed.
#include <algorithm>

#include "tools/dap/adapter.h"
#include "tools/debug/commands.h"

namespace glint {

using nlohmann::json;

namespace {

// Which lane (thread) and frame a frameId names: 1.. for the debugged
// lane's frames, 1000 * (lane + 1) + 1 for a neighbour's one frame.
struct FramePlace {
  int lane = -1;
  size_t frame = 0;
};

FramePlace frame_place(const json& arguments, bool required) {
  const auto found = arguments.find("frameId");
  if (found == arguments.end() || found->is_null()) {
    if (required) throw RequestError("'frameId' is required: the id of a frame stackTrace gave");
    return {};
  }
  if (!found->is_number_integer() || found->get<long long>() < 1) {
    throw RequestError("'frameId' must be the id of a frame stackTrace gave");
  }
  const long long id = found->get<long long>();
  if (id >= 1000) return {static_cast<int>(id / 1000) - 1, 0};
  return {-1, static_cast<size_t>(id - 1)};
}

bool expandable(const Type& type) {
  return type.is_array() || type.base == Type::Base::Struct || type.is_matrix() || type.vector_size > 1;
}

// The parts of a value of `type`: (name, expression suffix, type).
std::vector<std::tuple<std::string, std::string, Type>> parts_of(const Type& type) {
  std::vector<std::tuple<std::string, std::string, Type>> parts;
  if (type.is_array()) {
    Type element = type;
    element.array_size = 0;
    for (uint32_t i = 0; i < type.array_size; ++i) {
      parts.emplace_back("[" + std::to_string(i) + "]", "[" + std::to_string(i) + "]", element);
    }
  } else if (type.base == Type::Base::Struct) {
    for (const Type::Field& field : type.fields) parts.emplace_back(field.name, "." + field.name, field.type);
  } else if (type.is_matrix()) {
    Type column = type;
    column.matrix_columns = 0;
    for (uint32_t c = 0; c < type.matrix_columns; ++c) {
      parts.emplace_back("[" + std::to_string(c) + "]", "[" + std::to_string(c) + "]", column);
    }
  } else if (type.vector_size > 1) {
    Type scalar = type;
    scalar.vector_size = 1;
    const char* names[] = {"x", "y", "z", "w"};
    for (uint32_t k = 0; k < type.vector_size && k < 4; ++k) parts.emplace_back(names[k], std::string(".") + names[k], scalar);
  }
  return parts;
}

}  // namespace

int DebugAdapter::add_node(VariableNode node) {
  nodes_.push_back(std::move(node));
  return static_cast<int>(nodes_.size());
}

json DebugAdapter::value_json(const std::string& name, const std::string& expression, const std::string& text,
                              const Type& type, int lane) {
  json entry = {{"name", name}, {"value", text}, {"type", type.glsl_name()}, {"evaluateName", expression},
                {"variablesReference", 0}};
  // A value the invocation has not (wholly) got has no parts to show: "<not yet assigned>", "<no value: …>".
  if (expandable(type) && !text.empty() && text[0] != '<') {
    VariableNode node;
    node.kind = VariableNode::Kind::Parts;
    node.lane = lane;
    node.expression = expression;
    node.type = type;
    entry["variablesReference"] = add_node(node);
  }
  return entry;
}

std::vector<ShownVariable> DebugAdapter::built_ins(Digits digits) {
  Session& debugged = session();
  std::vector<ShownVariable> shown;
  for (const ShownVariable& variable : debugged.varyings(digits)) {
    if (variable.role == ShownVariable::Role::BuiltIn) shown.push_back(variable);
  }
  // The outputs, as far as the shader has written them.
  const bool fragment = debugged.recording().stage == Stage::Fragment;
  for (const char* name : fragment ? std::vector<const char*>{"gl_FragColor"}
                                   : std::vector<const char*>{"gl_Position", "gl_PointSize"}) {
    if (std::any_of(shown.begin(), shown.end(), [&](const ShownVariable& other) { return other.name == name; })) continue;
    const Evaluation value = debugged.value_of(name);
    if (!value.ok() && !value.unassigned) continue;
    ShownVariable variable;
    variable.role = ShownVariable::Role::BuiltIn;
    variable.name = name;
    variable.type = value.type;
    if (!value.ok()) {
      variable.type.base = Type::Base::Float;
      variable.type.vector_size = std::string(name) == "gl_PointSize" ? 1 : 4;
    }
    variable.text = value.ok() ? value.text(static_cast<size_t>(debugged.debugged_lane()), digits) : "<not yet assigned>";
    shown.push_back(variable);
  }
  return shown;
}

json DebugAdapter::scopes(const json& arguments) {
  Session& debugged = session();
  const FramePlace place = frame_place(arguments, true);
  if (place.lane >= 0) thread_lane(place.lane + 1);
  json list = json::array();
  const auto scope = [&](const char* name, VariableNode::Kind kind, const char* hint, bool expensive) {
    VariableNode node;
    node.kind = kind;
    node.lane = place.lane;
    json entry = {{"name", name}, {"variablesReference", add_node(node)}, {"expensive", expensive}};
    if (hint != nullptr) entry["presentationHint"] = hint;
    list.push_back(entry);
  };
  // Only the innermost frame's locals are held: GLSL's calls are inlined, and the Session reads the current one.
  if (place.frame == 0) {
    scope("Locals", VariableNode::Kind::Locals, "locals", false);
    scope("Arguments", VariableNode::Kind::Arguments, "arguments", false);
  }
  scope("Varyings", VariableNode::Kind::Varyings, nullptr, false);
  scope("Uniforms", VariableNode::Kind::Uniforms, nullptr, false);
  scope("Built-ins", VariableNode::Kind::BuiltIns, nullptr, false);
  (void)debugged;
  return {{"scopes", list}};
}

json DebugAdapter::variables(const json& arguments) {
  Session& debugged = session();
  const long long reference = arguments.at("variablesReference").get<long long>();
  if (reference < 1 || static_cast<size_t>(reference) > nodes_.size()) {
    throw RequestError("variablesReference " + std::to_string(reference) +
                       " names nothing (now): references last until execution moves");
  }
  const VariableNode node = nodes_[static_cast<size_t>(reference - 1)];
  json list = json::array();
  const size_t debugged_lane = static_cast<size_t>(debugged.debugged_lane());
  // A neighbour's value comes from evaluating it over the whole quad.
  const auto text_in_lane = [&](const std::string& expression, const std::string& own) {
    if (node.lane < 0 || own.empty() || own[0] == '<') return own;
    const Evaluation value = debugged.value_of(expression, true);
    return value.ok() ? value.text(static_cast<size_t>(node.lane), Digits::Exact) : "<" + value.error + ">";
  };
  std::vector<ShownVariable> shown;
  switch (node.kind) {
    case VariableNode::Kind::Locals: shown = debugged.locals(false, Digits::Exact); break;
    case VariableNode::Kind::Arguments: shown = debugged.locals(true, Digits::Exact); break;
    case VariableNode::Kind::Uniforms: shown = debugged.uniforms(Digits::Exact); break;
    case VariableNode::Kind::BuiltIns: shown = built_ins(Digits::Exact); break;
    case VariableNode::Kind::Varyings:
      for (const ShownVariable& variable : debugged.varyings(Digits::Exact)) {
        if (variable.role == ShownVariable::Role::Varying) shown.push_back(variable);
      }
      break;
    case VariableNode::Kind::Parts:
      for (const auto& [name, suffix, type] : parts_of(node.type)) {
        const std::string expression = node.expression + suffix;
        const Evaluation value = debugged.value_of(expression, node.lane >= 0);
        std::string text;
        if (value.ok()) {
          text = value.text(node.lane >= 0 ? static_cast<size_t>(node.lane) : debugged_lane, Digits::Exact);
        } else {
          text = value.unassigned ? "<not yet assigned>" : "<" + value.error + ">";
        }
        list.push_back(value_json(name, expression, text, type, node.lane));
      }
      return {{"variables", list}};
  }
  for (const ShownVariable& variable : shown) {
    list.push_back(value_json(variable.name, variable.name, text_in_lane(variable.name, variable.text), variable.type,
                              node.lane));
  }
  return {{"variables", list}};
}

json DebugAdapter::evaluate(const json& arguments) {
  Session& debugged = session();
  const std::string expression = arguments.at("expression").get<std::string>();
  const std::string context = arguments.value("context", std::string("repl"));
  const FramePlace place = frame_place(arguments, false);
  if (place.lane >= 0) thread_lane(place.lane + 1);
  const std::string command_prefix = "-exec ";
  if (context == "repl" && expression.rfind(command_prefix, 0) == 0) {
    // The terminal debugger's commands, for what DAP has no request for (watch, info, quad, list, …).
    const size_t before = debugged.position();
    take_console();
    CommandInterpreter interpreter(debugged, console_);
    interpreter.execute(expression.substr(command_prefix.size()));
    const std::string said = take_console();
    if (debugged.position() != before) {
      nodes_.clear();
      report_stop(false);
    }
    return {{"result", said.substr(0, said.find_last_not_of('\n') + 1)}, {"variablesReference", 0}};
  }
  const Evaluation value = debugged.value_of(expression, place.lane >= 0);
  if (!value.ok()) throw RequestError(value.error);
  const size_t lane = place.lane >= 0 ? static_cast<size_t>(place.lane) : static_cast<size_t>(debugged.debugged_lane());
  const json entry = value_json(expression, expression, value.text(lane, Digits::Exact), value.type, place.lane);
  return {{"result", entry["value"]}, {"type", entry["type"]}, {"variablesReference", entry["variablesReference"]}};
}

json DebugAdapter::set_variable(const json& arguments) {
  Session& debugged = session();
  const long long reference = arguments.at("variablesReference").get<long long>();
  if (reference < 1 || static_cast<size_t>(reference) > nodes_.size()) {
    throw RequestError("variablesReference " + std::to_string(reference) + " names nothing (now)");
  }
  const VariableNode node = nodes_[static_cast<size_t>(reference - 1)];
  if (node.lane >= 0) {
    throw RequestError("only the debugged lane's variables can be set; a neighbour lane's are read from its own run");
  }
  const std::string name = arguments.at("name").get<std::string>();
  const std::string value = arguments.at("value").get<std::string>();
  std::string target = name;
  if (node.kind == VariableNode::Kind::Parts) target = node.expression + (name[0] == '[' ? name : "." + name);
  take_console();
  if (!debugged.set_variable(target + " = " + value)) {
    const std::string said = take_console();
    throw RequestError(said.substr(0, said.find_last_not_of('\n') + 1));
  }
  take_console();
  nodes_.clear();
  const Evaluation now = debugged.value_of(target);
  if (!now.ok()) throw RequestError(now.error);
  const json entry = value_json(name, target, now.text(static_cast<size_t>(debugged.debugged_lane()), Digits::Exact),
                                now.type, -1);
  // Later values follow from the new one: the invocation was recorded again from its start.
  event("invalidated", {{"areas", json::array({"variables"})}});
  return {{"value", entry["value"]}, {"type", entry["type"]}, {"variablesReference", entry["variablesReference"]}};
}

}  // namespace glint
