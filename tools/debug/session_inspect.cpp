// The session's views of a stop: source lines, frames, values, and the
// switches between a fragment and the vertices behind it.
#include <algorithm>
#include <sstream>

#include "tools/debug/session.h"
#include "tools/trace/trace_format.h"

namespace glint {

namespace {

// The lines of `file` the material's sources cover (a page's script blocks).
std::vector<std::pair<uint32_t, std::string>> file_lines(const std::vector<const ShaderSource*>& sources,
                                                         const std::string& file) {
  std::vector<std::pair<uint32_t, std::string>> lines;
  for (const ShaderSource* source : sources) {
    if (source == nullptr || source->file != file) continue;
    std::istringstream text(source->text);
    std::string line;
    for (uint32_t number = source->first_line; std::getline(text, line); ++number) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.emplace_back(number, line);
    }
  }
  std::sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return lines;
}

}  // namespace

int Session::evaluation_lane() {
  return current().recording.stage == Stage::Fragment ? current().recording.lane : 0;
}

std::string Session::source_line(const std::string& file, uint32_t line) {
  for (const auto& [number, text] : file_lines(current().recording.sources, file)) {
    if (number == line) return text;
  }
  return "";
}

std::string Session::frame_text(uint32_t call) {
  const Program& shader = program();
  if (call == 0 || call >= shader.calls.size()) return "main ()";
  std::vector<const LocalVariable*> parameters;
  for (const LocalVariable& local : shader.locals) {
    if (local.call == call && local.is_parameter && local.variable.first_register != kNoRegister) {
      parameters.push_back(&local);
    }
  }
  std::string text = shader.calls[call].display_name + " (";
  for (size_t i = 0; i < parameters.size(); ++i) {
    const Variable& parameter = parameters[i]->variable;
    if (i > 0) text += ", ";
    text += parameter.name + "=" +
            format_value(parameter.type, current().registers.data() + parameter.first_register,
                         shader.register_kinds.data() + parameter.first_register);
  }
  return text + ")";
}

void Session::print_stop(bool frame_line, const Breakpoint* breakpoint, bool with_displays) {
  Invocation& invocation = current();
  list_next_ = 0;
  if (invocation.at_end()) {
    print_end();
    return;
  }
  last_stop_ = StopReport{};
  const TraceStep& step = invocation.recording.trace.steps[invocation.position];
  const std::string file = file_of(invocation.position);
  if (breakpoint != nullptr) {
    out_ << (breakpoint->temporary ? "\nTemporary breakpoint " : "\nBreakpoint ") << breakpoint->number << ", "
         << frame_text(step.where.call) << " at " << file << ":" << step.where.line << "\n";
  } else if (frame_line) {
    out_ << frame_text(step.where.call) << " at " << file << ":" << step.where.line << "\n";
  }
  out_ << step.where.line << "\t" << source_line(file, step.where.line) << "\n";
  if (with_displays) show_displays();
}

void Session::print_finished() {
  const std::string result = result_text(current(), current().registers);
  last_stop_ = StopReport{StopReport::Reason::Finished, 0, result};
  out_ << "[" << stage_name(program().stage) << " shader finished: " << result << "]\n";
}

std::string Session::budget_stop_text() {
  const BudgetStop& stop = current().recording.stop;
  std::string text = stop.budget < stop.draw_budget
                         ? "stopped: glint debug's recording limit of " + std::to_string(stop.budget) + " instructions reached"
                         : "stopped: step budget of " + std::to_string(stop.budget) + " instructions reached";
  if (!stop.step.loop_iterations.empty()) {
    // The iteration it stopped in had begun; those before it ran whole.
    const uint32_t done = stop.step.loop_iterations.back() - 1;
    text += " in the loop at line " + std::to_string(stop.where.line);
    text += done == 0 ? " in its first iteration" : " after " + std::to_string(done) + (done == 1 ? " iteration" : " iterations");
  } else {
    text += " at line " + std::to_string(stop.step.where.line);
  }
  if (stop.budget < stop.draw_budget) text += " (the draw's step budget is " + std::to_string(stop.draw_budget) + ")";
  return text;
}

void Session::print_end() {
  Invocation& invocation = current();
  if (!invocation.recording.stop.stopped) {
    print_finished();
    return;
  }
  const TraceStep& step = invocation.recording.stop.step;
  const std::string file = file_of(invocation.position);
  last_stop_ = StopReport{StopReport::Reason::BudgetStop, 0, budget_stop_text()};
  out_ << "\n" << budget_stop_text() << "\n";
  out_ << frame_text(step.where.call) << " at " << file << ":" << step.where.line << "\n";
  out_ << step.where.line << "\t" << source_line(file, step.where.line) << "\n";
  show_displays();
}

void Session::open_at_stop(Invocation& invocation) {
  if (!invocation.recording.stop.stopped) return;
  invocation.running = true;
  while (invocation.forward()) {
  }
  out_ << "It did not finish; every step up to where it stopped is recorded, and reverse-step, reverse-continue and "
          "print go back through them.\n";
  print_end();
}

std::vector<std::vector<Scalar>> Session::quad_registers() {
  Invocation& invocation = current();
  std::vector<std::vector<Scalar>> lanes;
  const Recording& recording = invocation.recording;
  if (recording.stage != Stage::Fragment || invocation.position >= recording.quad_cursors.size()) {
    lanes.push_back(invocation.registers);
    return lanes;
  }
  for (int lane = 0; lane < kQuadLanes; ++lane) {
    if (lane == recording.lane) {
      lanes.push_back(invocation.registers);
    } else {
      lanes.push_back(registers_at(recording.quad[static_cast<size_t>(lane)],
                                   recording.quad_cursors[invocation.position][static_cast<size_t>(lane)]));
    }
  }
  return lanes;
}

std::string Session::own_value_text(const std::string& name, const Type& type, uint32_t first, Digits digits) {
  const Invocation& invocation = *current_;
  const Program& shader = program();
  const uint32_t count = std::max<uint32_t>(1, type.register_count());
  bool any = false;
  for (uint32_t k = 0; k < count; ++k) any = any || invocation.assignments.assigned(first + k);
  if (!any) return "<not yet assigned>";
  if (type.is_array() || type.base == Type::Base::Struct) {
    std::vector<uint8_t> assigned(count);
    for (uint32_t k = 0; k < count; ++k) assigned[k] = invocation.assignments.assigned(first + k) ? 1 : 0;
    return format_value(type, invocation.registers.data() + first, shader.register_kinds.data() + first,
                        assigned.data(), digits);
  }
  NamedValue value = variable_value(shader, name, type, first, invocation.registers);
  invocation.assignments.mark(value, first);
  return value_text(value, digits);
}

std::string Session::unread_text(const UnreadInput& input, Digits digits) {
  if (!input.known()) return "<no value: " + input.note + ">";
  const int lane = std::min<int>(evaluation_lane(), static_cast<int>(input.lanes.size()) - 1);
  const std::string text =
      format_value(input.type, input.lanes[static_cast<size_t>(lane)].data(), input.kinds.data(), nullptr, digits);
  return input.note.empty() ? text : text + "  (" + input.note + ")";
}

std::string Session::first_assignment_text(uint32_t first, uint32_t count) {
  return first_write_text([&](uint32_t reg) { return reg >= first && reg < first + count; });
}

std::string Session::first_write_text(const std::function<bool(uint32_t)>& wanted) {
  const Invocation& invocation = *current_;
  const std::vector<TraceStep>& steps = invocation.recording.trace.steps;
  for (size_t position = invocation.position; position < steps.size(); ++position) {
    for (const TraceWrite& write : steps[position].writes) {
      if (wanted(write.reg)) {
        return " (line " + std::to_string(steps[position].where.line) + " assigns it)";
      }
    }
  }
  return " (this invocation never assigns it)";
}

bool Session::returned_value(uint32_t call, size_t before, Evaluation& value) {
  const Program& shader = program();
  const std::vector<TraceStep>& steps = current().recording.trace.steps;
  for (size_t q = std::min(before, steps.size()); q > 0; --q) {
    const TraceStep& step = steps[q - 1];
    if (step.where.call != call || !step.returned) continue;
    // `return e;` stores e into the call's result registers with moves right before the Return op.
    // The caller's use of the value (after CallEnd) is recorded in the same step, so the
    // search starts from the last move that precedes a Return.
    size_t last = step.writes.size();
    while (last > 0) {
      const uint32_t pc = step.writes[last - 1].pc;
      if (shader.code[pc].op == Op::Move && pc + 1 < shader.code.size() && shader.code[pc + 1].op == Op::Return) break;
      --last;
    }
    std::vector<uint32_t> registers;
    for (size_t w = last; w > 0; --w) {
      const TraceWrite& write = step.writes[w - 1];
      if (shader.code[write.pc].op != Op::Move) break;
      if (!registers.empty() && write.pc + 1 != step.writes[w].pc) break;
      registers.insert(registers.begin(), write.reg);
    }
    if (registers.empty()) return false;
    const ShaderFunction* function = function_of_call(call);
    value = Evaluation{};
    value.type = function != nullptr ? function->return_type : Type{};
    std::vector<Scalar> values;
    for (uint32_t reg : registers) {
      values.push_back(current().registers[reg]);
      value.kinds.push_back(shader.register_kinds[reg]);
    }
    value.lanes.push_back(values);
    if (value.type.base == Type::Base::Void || value.type.register_count() != registers.size()) {
      value.type = Type{};
      value.type.base = value.kinds[0] == ScalarKind::Float ? Type::Base::Float
                        : value.kinds[0] == ScalarKind::Int ? Type::Base::Int
                                                            : Type::Base::Bool;
      value.type.vector_size = static_cast<uint8_t>(std::min<size_t>(registers.size(), 255));
    }
    return true;
  }
  return false;
}

void Session::quad(const std::string& expression) {
  const Recording& recording = current().recording;
  if (recording.stage != Stage::Fragment) {
    out_ << "A vertex has no quad; 'quad' needs a fragment ('fragment' goes back to it).\n";
    return;
  }
  const Evaluation value = evaluate(expression, true);
  if (!value.ok()) {
    out_ << value.error << "\n";
    return;
  }
  for (int lane = 0; lane < kQuadLanes; ++lane) {
    out_ << (lane == recording.lane ? "* " : "  ") << "lane " << lane << " pixel "
         << pixel_text(quad_lane_pixel(recording, lane)) << (quad_lane_covered(recording, lane) ? "" : " helper") << ": " << value.text(static_cast<size_t>(lane)) << "\n";
  }
  const bool is_float = value.type.base == Type::Base::Float && !value.type.is_array();
  if (!is_float) return;
  for (const char* derivative : {"dFdx", "dFdy"}) {
    const Evaluation difference = evaluate(std::string(derivative) + "(" + expression + ")", true);
    if (difference.ok()) {
      out_ << "  " << derivative << " = " << difference.text(static_cast<size_t>(recording.lane)) << "\n";
    }
  }
}

std::vector<ShownVariable> Session::locals(bool parameters, Digits digits) {
  Invocation& invocation = current();
  const Program& shader = program();
  const uint32_t call = call_at(invocation.position);
  std::vector<ShownVariable> shown;
  for (const LocalVariable& local : shader.locals) {
    if (local.call != call || local.is_parameter != parameters || local.variable.first_register == kNoRegister) continue;
    const std::string& name = local.variable.name;
    if (std::any_of(shown.begin(), shown.end(), [&](const ShownVariable& other) { return other.name == name; })) {
      continue;
    }
    ShownVariable variable;
    variable.role = parameters ? ShownVariable::Role::Parameter : ShownVariable::Role::Local;
    variable.name = name;
    variable.type = local.variable.type;
    variable.text = own_value_text(name, local.variable.type, local.variable.first_register, digits);
    shown.push_back(variable);
  }
  return shown;
}

void Session::info_locals(bool parameters) {
  const std::vector<ShownVariable> shown = locals(parameters, Digits::Six);
  for (const ShownVariable& variable : shown) out_ << variable.name << " = " << variable.text << "\n";
  if (shown.empty()) out_ << (parameters ? "No arguments.\n" : "No locals.\n");
}

std::vector<ShownVariable> Session::varyings(Digits digits) {
  Invocation& invocation = current();
  const Program& shader = program();
  std::vector<ShownVariable> shown;
  const auto held = [&](ShownVariable::Role role, const std::string& name, const Type& type, uint32_t first) {
    ShownVariable variable;
    variable.role = role;
    variable.name = name;
    variable.type = type;
    variable.text = format_value(type, invocation.registers.data() + first, shader.register_kinds.data() + first,
                                 nullptr, digits);
    shown.push_back(variable);
  };
  for (const Variable& varying : shader.varyings) {
    if (varying.first_register != kNoRegister) held(ShownVariable::Role::Varying, varying.name, varying.type, varying.first_register);
  }
  if (shader.stage == Stage::Fragment) {
    Type vec4;
    vec4.base = Type::Base::Float;
    vec4.vector_size = 4;
    Type boolean;
    boolean.base = Type::Base::Bool;
    if (shader.builtins.frag_coord != kNoRegister) {
      held(ShownVariable::Role::BuiltIn, "gl_FragCoord", vec4, shader.builtins.frag_coord);
    }
    if (shader.builtins.front_facing != kNoRegister) {
      held(ShownVariable::Role::BuiltIn, "gl_FrontFacing", boolean, shader.builtins.front_facing);
    }
  }
  for (const UnreadInput& input : invocation.recording.unread) {
    if (input.role != UnreadInput::Role::Varying && input.role != UnreadInput::Role::BuiltIn) continue;
    ShownVariable variable;
    variable.role = input.role == UnreadInput::Role::Varying ? ShownVariable::Role::Varying : ShownVariable::Role::BuiltIn;
    variable.name = input.name;
    variable.type = input.type;
    variable.text = unread_text(input, digits);
    variable.held = false;
    shown.push_back(variable);
  }
  return shown;
}

void Session::info_varyings() {
  bool any = false;
  for (const ShownVariable& variable : varyings(Digits::Six)) {
    out_ << variable.name << " = " << variable.text << "\n";
    // The built-ins the program holds come with a fragment's varyings, but are none of them.
    any = any || variable.role == ShownVariable::Role::Varying || !variable.held;
  }
  if (!any) out_ << "No varyings.\n";
}

std::vector<ShownVariable> Session::uniforms(Digits digits) {
  Invocation& invocation = current();
  const Program& shader = program();
  std::vector<ShownVariable> shown;
  for (const Variable& uniform : shader.uniforms) {
    if (uniform.first_register == kNoRegister) continue;
    const uint32_t first = uniform.first_register;
    ShownVariable variable;
    variable.role = ShownVariable::Role::Uniform;
    variable.name = uniform.name;
    variable.type = uniform.type;
    variable.text = format_value(uniform.type, invocation.registers.data() + first,
                                 shader.register_kinds.data() + first, nullptr, digits);
    variable.student = !uniform.from_prelude;
    shown.push_back(variable);
  }
  // Uniforms the shader does not read still have the values three.js sets; print shows them too.
  for (const UnreadInput& input : invocation.recording.unread) {
    if (input.role != UnreadInput::Role::Uniform) continue;
    ShownVariable variable;
    variable.role = ShownVariable::Role::Uniform;
    variable.name = input.name;
    variable.type = input.type;
    variable.text = unread_text(input, digits);
    variable.held = false;
    variable.student = std::any_of(shader.uniforms.begin(), shader.uniforms.end(), [&](const Variable& uniform) {
      return uniform.name == input.name && !uniform.from_prelude;
    });
    shown.push_back(variable);
  }
  return shown;
}

void Session::info_uniforms() {
  std::string unread;
  for (const ShownVariable& variable : uniforms(Digits::Six)) {
    if (variable.held) {
      out_ << variable.name << " = " << variable.text << "\n";
    } else if (variable.student) {
      out_ << variable.name << " = " << variable.text << "  (declared, not read by the shader)\n";
    } else {
      unread += (unread.empty() ? "" : ", ") + variable.name;
    }
  }
  if (!unread.empty()) out_ << "(three.js also sets, unread by the shader: " << unread << ")\n";
}

std::vector<StackFrame> Session::frames() {
  Invocation& invocation = current();
  const TraceStep* step = invocation.step_at(invocation.position);
  if (!invocation.running || step == nullptr) return {};
  const Program& shader = program();
  const SourceLocation& where = step->where;
  const std::string file = file_of(invocation.position);
  std::vector<uint32_t> chain = call_chain(shader, where.call);
  std::vector<StackFrame> stack;
  uint32_t line = where.line;
  for (size_t i = chain.size(); i > 0; --i) {
    stack.push_back(StackFrame{shader.calls[chain[i - 1]].display_name, frame_text(chain[i - 1]), file, line});
    line = shader.calls[chain[i - 1]].call_site.line;
  }
  stack.push_back(StackFrame{"main", "main ()", file, line});
  return stack;
}

void Session::backtrace() {
  if (!require_running()) return;
  const std::vector<StackFrame> stack = frames();
  if (stack.empty()) {
    out_ << "No stack: the shader has finished.\n";
    return;
  }
  for (size_t frame = 0; frame < stack.size(); ++frame) {
    out_ << "#" << frame << "  " << stack[frame].text << " at " << stack[frame].file << ":" << stack[frame].line << "\n";
  }
}

void Session::list(const std::string& argument, bool continuing) {
  Invocation& invocation = current();
  std::string file = file_of(invocation.position);
  uint32_t center = line_at(invocation.position);
  uint32_t first = 0, last = 0;
  if (!argument.empty()) {
    const size_t comma = argument.find(',');
    const std::string from = argument.substr(0, comma);
    const bool number = !from.empty() && from.size() < 9 && from.find_first_not_of("0123456789") == std::string::npos;
    if (!number) {
      out_ << "Function \"" << argument << "\" not defined.\n";
      return;
    }
    if (comma != std::string::npos) {
      const std::string to = argument.substr(comma + 1);
      if (to.empty() || to.size() >= 9 || to.find_first_not_of("0123456789") != std::string::npos) {
        out_ << "malformed line range: " << argument << "\n";
        return;
      }
      first = static_cast<uint32_t>(std::stoul(from));
      last = static_cast<uint32_t>(std::stoul(to));
    } else {
      center = static_cast<uint32_t>(std::stoul(from));
    }
  } else if (continuing && list_next_ != 0 && list_file_ == file) {
    first = list_next_;
    last = first + 9;
  }
  if (first == 0) {
    first = center > 5 ? center - 5 : 1;
    last = first + 9;
  }
  const auto lines = file_lines(invocation.recording.sources, file);
  bool any = false;
  for (const auto& [number, text] : lines) {
    if (number < first || number > last) continue;
    out_ << number << "\t" << text << "\n";
    any = true;
  }
  if (!any) {
    const uint32_t count = lines.empty() ? 0 : lines.back().first;
    out_ << "Line number " << first << " out of range; \"" << file << "\" has " << count << " lines.\n";
  }
  list_file_ = file;
  list_next_ = last + 1;
}

void Session::info_program() {
  Invocation& invocation = current();
  out_ << "Recorded the " << invocation.recording.description << " (mesh " << invocation.recording.mesh;
  if (!invocation.recording.mesh_name.empty()) out_ << " '" << invocation.recording.mesh_name << "'";
  out_ << "): " << invocation.steps() << " steps.\n";
  if (!invocation.running) {
    out_ << "The shader is not being run.\n";
  } else if (invocation.at_end()) {
    out_ << (invocation.recording.stop.stopped ? "It " + budget_stop_text() + ".\n" : "It has finished.\n");
  } else {
    out_ << "Stopped before step " << invocation.position + 1 << ".\n";
  }
}

void Session::announce() {
  const Recording& recording = current().recording;
  const bool fragment = recording.stage == Stage::Fragment;
  out_ << "Recorded " << (fragment ? "the " : "") << recording.description << (fragment ? ": mesh " : " '");
  if (fragment) {
    out_ << recording.mesh;
    if (!recording.mesh_name.empty()) out_ << " '" << recording.mesh_name << "'";
    out_ << ", " << primitive_name(recording.primitive) << " " << recording.triangle << ", lane " << recording.lane
         << " of its quad";
  } else {
    out_ << recording.mesh_name << "'";
  }
  out_ << ", " << recording.trace.steps.size() << " steps.\n";
  if (recording.draw_stopped) {
    out_ << "The draw stopped at the step budget (" << recording.draw_error << "), so this pixel's fragments are "
            "the ones the rasterizer hands to the shader; which one the image would show is not known.\n";
  }
}

void Session::switch_to_vertex(int corner) {
  if (primary_->recording.stage != Stage::Fragment) {
    out_ << "'vertex' needs a fragment: this session debugs a vertex already.\n";
    return;
  }
  const size_t corners = primary_->recording.corner_vertices.size();
  if (corner < 0 || static_cast<size_t>(corner) >= corners) {
    out_ << (corners == 1 ? "A point has vertex 0 only.\n"
             : corners == 2 ? "A line segment has vertices 0 and 1.\n"
                            : "A triangle has vertices 0, 1 and 2.\n");
    return;
  }
  std::unique_ptr<Invocation>& slot = vertices_[static_cast<size_t>(corner)];
  if (!slot) {
    std::unique_ptr<Invocation> invocation;
    const Recording& fragment = primary_->recording;
    try {
      invocation = std::make_unique<Invocation>(
          record_vertex(loaded_, scene_, fragment.mesh, fragment.corner_vertices[static_cast<size_t>(corner)]));
    } catch (const std::exception& error) {
      out_ << error.what() << "\n";
      return;
    }
    invocation->running = true;
    slot = std::move(invocation);
  }
  current_ = slot.get();
  out_ << "[Switching to vertex " << corner << " of " << primitive_name(primary_->recording.primitive) << " "
       << primary_->recording.triangle << ": "
       << current_->recording.description << "]\n";
  // A vertex that ran out of its budget opens where it stopped, as the session's own invocation does.
  if (current_->recording.stop.stopped && current_->position == 0) {
    open_at_stop(*current_);
  } else {
    print_stop(true, nullptr);
  }
}

void Session::switch_to_fragment() {
  if (current_ == primary_.get()) {
    out_ << "Already on the " << primary_->recording.description << ".\n";
    return;
  }
  current_ = primary_.get();
  out_ << "[Switching back to the " << current_->recording.description << "]\n";
  if (current_->running) {
    print_stop(true, nullptr);
  } else {
    out_ << "The shader is not being run.\n";
  }
}

void Session::move_to_pixel(const std::string& spelled) {
  if (primary_->recording.stage != Stage::Fragment) {
    out_ << "'pixel' needs a fragment session (glint debug … --pixel X,Y).\n";
    return;
  }
  std::unique_ptr<Invocation> invocation;
  try {
    invocation = std::make_unique<Invocation>(
        record_fragment(loaded_, scene_, parse_image_pixel(spelled, scene_, "pixel"), -1));
  } catch (const std::exception& error) {
    out_ << error.what() << "\n";
    return;
  }
  primary_ = std::move(invocation);
  for (auto& vertex : vertices_) vertex.reset();
  current_ = primary_.get();
  announce();
  open_at_stop(*primary_);
}

}  // namespace glint
