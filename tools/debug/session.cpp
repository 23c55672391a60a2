// The session's movement through a recording and its breakpoints. A stop
// is always at the start of a step, before it runs, as gdb stops before a
// line runs.
#include "tools/debug/session.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tools/trace/trace_format.h"

namespace glint {

Session::Session(LoadedScene& loaded, SceneOptions& scene, const Target& target, std::ostream& out)
    : loaded_(loaded), scene_(scene), target_(target), out_(out) {
  primary_ = std::make_unique<Invocation>(target.fragment
                                              ? record_fragment(loaded_, scene_, target.pixel, target.layer)
                                              : record_vertex(loaded_, scene_, target.mesh, target.vertex));
  current_ = primary_.get();
  announce();
  open_at_stop(*primary_);
}

bool Session::forward() {
  Invocation& invocation = current();
  if (invocation.position >= invocation.steps()) return false;
  const TraceStep& step = invocation.recording.trace.steps[invocation.position];
  apply_step(step, invocation.registers);
  invocation.assignments.apply(step);
  ++invocation.position;
  return true;
}

bool Session::backward() {
  Invocation& invocation = current();
  if (invocation.position == 0) return false;
  --invocation.position;
  const TraceStep& step = invocation.recording.trace.steps[invocation.position];
  undo_step(step, invocation.registers);
  invocation.assignments.undo(step);
  return true;
}

bool Session::line_start(size_t position) {
  const std::vector<TraceStep>& steps = current().recording.trace.steps;
  if (position == 0 || position >= steps.size()) return true;
  const TraceStep& step = steps[position];
  const TraceStep& before = steps[position - 1];
  // A loop's increment and its next test share the header's line: one visit, as gdb shows it.
  return step.where.line != before.where.line || step.where.file != before.where.file ||
         step.where.call != before.where.call;
}

uint32_t Session::call_at(size_t position) {
  const TraceStep* step = current().step_at(position);
  return step != nullptr ? step->where.call : 0;
}

uint32_t Session::pc_at(size_t position) {
  const TraceStep* step = current().step_at(position);
  if (step != nullptr) return step->first_pc;
  const std::vector<TraceStep>& steps = current().recording.trace.steps;
  return steps.empty() ? 0 : steps.back().first_pc;
}

uint32_t Session::line_at(size_t position) {
  const TraceStep* step = current().step_at(position);
  if (step != nullptr) return step->where.line;
  const std::vector<TraceStep>& steps = current().recording.trace.steps;
  return steps.empty() ? 1 : steps.back().where.line;
}

size_t Session::depth(size_t position) { return call_chain(program(), call_at(position)).size(); }

std::string Session::file_of(size_t position) {
  const TraceStep* step = current().step_at(position);
  const uint32_t file = step != nullptr ? step->where.file : 0;
  return file < program().files.size() ? program().files[file] : "?";
}

bool Session::require_running() {
  if (current().running) return true;
  out_ << "The shader is not being run.\n";
  return false;
}

bool Session::refuse_at_end() {
  if (!current().at_end()) return false;
  if (current().recording.stop.stopped) {
    out_ << "The shader stopped at the step budget here; nothing after it was recorded. Reverse commands go back; "
            "'run' starts it again.\n";
  } else {
    out_ << "The shader has finished; 'run' starts it again, reverse commands go back.\n";
  }
  return true;
}

Breakpoint* Session::breakpoint_hit(size_t position) {
  Invocation& invocation = current();
  if (position >= invocation.steps() || !line_start(position)) return nullptr;
  const uint32_t line = invocation.recording.trace.steps[position].where.line;
  const std::string file = file_of(position);
  for (Breakpoint& breakpoint : breakpoints_) {
    if (breakpoint.line != line || breakpoint.file != file) continue;
    if (!breakpoint.condition.empty()) {
      const Evaluation condition = evaluate(breakpoint.condition);
      if (!condition.ok() || !condition.assigned.empty()) {
        out_ << "Error in testing condition for breakpoint " << breakpoint.number << ":\n"
             << (condition.ok() ? "it reads a part of a variable not written yet" : condition.error) << "\n";
      } else {
        const Scalar value = condition.lanes[static_cast<size_t>(evaluation_lane())][0];
        const bool holds = condition.kinds[0] == ScalarKind::Float ? value.f != 0.0f : value.i != 0;
        if (!holds) continue;
      }
    }
    ++breakpoint.hits;
    return &breakpoint;
  }
  return nullptr;
}

void Session::print_finished() {
  Invocation& invocation = current();
  const Program& shader = program();
  for (const TraceStep& step : invocation.recording.trace.steps) {
    if (!step.discarded) continue;
    const std::string file = step.where.file < shader.files.size() ? shader.files[step.where.file] : "?";
    out_ << "[fragment shader finished: discarded at " << file << ":" << step.where.line << "]\n";
    return;
  }
  const bool vertex = shader.stage == Stage::Vertex;
  const uint32_t first = vertex ? shader.builtins.position
                         : shader.builtins.frag_color != kNoRegister ? shader.builtins.frag_color
                                                                     : shader.builtins.frag_data;
  out_ << "[" << stage_name(shader.stage) << " shader finished";
  if (first != kNoRegister) {
    Type type;
    type.base = Type::Base::Float;
    type.vector_size = 4;
    const NamedValue value = variable_value(shader, "", type, first, invocation.registers);
    out_ << ": " << (vertex ? "gl_Position" : "gl_FragColor") << " = " << value_text(value);
  }
  out_ << "]\n";
}

void Session::run() {
  Invocation& invocation = current();
  if (invocation.running) out_ << "Starting the " << invocation.recording.description << " again from the top.\n";
  while (backward()) {
  }
  invocation.running = true;
  if (Breakpoint* hit = breakpoint_hit(0)) {
    print_stop(true, hit);
    return;
  }
  while (forward()) {
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      print_stop(true, hit);
      return;
    }
  }
  print_end();
}

void Session::start() {
  while (backward()) {
  }
  current().running = true;
  print_stop(true, nullptr);
}

void Session::continue_forward() {
  if (!require_running() || refuse_at_end()) return;
  Invocation& invocation = current();
  while (forward()) {
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      print_stop(true, hit);
      return;
    }
  }
  print_end();
}

void Session::step(bool over_calls) {
  if (!require_running() || refuse_at_end()) return;
  Invocation& invocation = current();
  const size_t start_depth = depth(invocation.position);
  const uint32_t start_call = call_at(invocation.position);
  forward();
  while (invocation.position < invocation.steps()) {
    if (line_start(invocation.position)) {
      if (!over_calls || depth(invocation.position) <= start_depth) break;
      // `next` passes over a call, but not over a breakpoint inside it.
      if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
        print_stop(true, hit);
        return;
      }
    }
    forward();
  }
  if (invocation.at_end()) {
    print_end();
    return;
  }
  Breakpoint* hit = breakpoint_hit(invocation.position);
  print_stop(hit != nullptr || call_at(invocation.position) != start_call, hit);
}

namespace {

bool chain_contains(const Program& program, uint32_t call, uint32_t wanted) {
  for (uint32_t link : call_chain(program, call)) {
    if (link == wanted) return true;
  }
  return false;
}

}  // namespace

void Session::finish() {
  if (!require_running()) return;
  Invocation& invocation = current();
  const uint32_t call = call_at(invocation.position);
  if (call == 0) {
    out_ << "\"finish\" not meaningful in the outermost frame.\n";
    return;
  }
  if (refuse_at_end()) return;
  out_ << "Run till exit from #0  " << frame_text(call) << " at " << file_of(invocation.position) << ":"
       << line_at(invocation.position) << "\n";
  forward();
  while (invocation.position < invocation.steps() && chain_contains(program(), call_at(invocation.position), call)) {
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      print_stop(true, hit);
      return;
    }
    forward();
  }
  const std::string value = returned_value(call, invocation.position);
  // gdb's order: the place, the value, then the displays.
  print_stop(true, nullptr, false);
  if (!value.empty()) out_ << "Value returned is $" << ++value_number_ << " = " << value << "\n";
  if (!invocation.at_end()) show_displays();
}

void Session::reverse_step(bool over_calls) {
  if (!require_running()) return;
  Invocation& invocation = current();
  if (invocation.position == 0) {
    out_ << "\nNo more reverse-execution history.\n";
    print_stop(true, nullptr);
    return;
  }
  const size_t start_depth = depth(invocation.position);
  const uint32_t start_call = call_at(invocation.position);
  backward();
  while (invocation.position > 0) {
    if (line_start(invocation.position) && (!over_calls || depth(invocation.position) <= start_depth)) break;
    backward();
  }
  print_stop(call_at(invocation.position) != start_call, nullptr);
}

void Session::reverse_continue() {
  if (!require_running()) return;
  Invocation& invocation = current();
  while (backward()) {
    if (invocation.position == 0) break;
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      print_stop(true, hit);
      return;
    }
  }
  if (Breakpoint* hit = breakpoint_hit(0)) {
    print_stop(true, hit);
    return;
  }
  out_ << "\nNo more reverse-execution history.\n";
  print_stop(true, nullptr);
}

void Session::reverse_finish() {
  if (!require_running()) return;
  Invocation& invocation = current();
  const uint32_t call = call_at(invocation.position);
  if (call == 0) {
    out_ << "\"finish\" not meaningful in the outermost frame.\n";
    return;
  }
  out_ << "Run back to call of #0  " << frame_text(call) << "\n";
  while (backward() && chain_contains(program(), call_at(invocation.position), call)) {
  }
  while (invocation.position > 0 && !line_start(invocation.position)) backward();
  print_stop(true, nullptr);
}

void Session::continue_to_nan() {
  if (!require_running() || refuse_at_end()) return;
  Invocation& invocation = current();
  const Program& shader = program();
  while (forward()) {
    const TraceStep& done = invocation.recording.trace.steps[invocation.position - 1];
    for (const TraceWrite& write : done.writes) {
      const bool is_float = write.reg < shader.register_kinds.size() &&
                            shader.register_kinds[write.reg] == ScalarKind::Float;
      if (!is_float || std::isfinite(write.after.f)) continue;
      std::string name;
      Type type;
      uint32_t first = write.reg;
      std::string what;
      if (name_register(shader, write.reg, write.pc, name, type, first)) {
        what = name + " = " + value_text(variable_value(shader, name, type, first, invocation.registers));
      } else {
        Type scalar;
        scalar.base = Type::Base::Float;
        what = "a temporary = " + value_text(variable_value(shader, "", scalar, write.reg, invocation.registers));
      }
      const std::string file = done.where.file < shader.files.size() ? shader.files[done.where.file] : "?";
      out_ << "\n" << (std::isnan(write.after.f) ? "NaN" : "Inf") << " written at " << file << ":"
           << done.where.line << ": " << what << "\n";
      out_ << done.where.line << "\t" << source_line(file, done.where.line) << "\n";
      if (invocation.at_end()) {
        print_end();
      } else {
        print_stop(true, nullptr);
      }
      return;
    }
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      print_stop(true, hit);
      return;
    }
  }
  out_ << "No statement wrote NaN or Inf.\n";
  print_end();
}

// ---- breakpoints ----

void Session::add_breakpoint(const std::string& where, const std::string& condition) {
  // Every Statement of the material's two shaders, so a page's breakpoints
  // serve its vertex and fragment shader alike.
  const MeshPrograms& programs = loaded_.programs[current().recording.mesh];
  const Program* shaders[] = {programs.vertex, programs.fragment};
  std::string file = file_of(current().position);
  std::string place = where;
  const size_t colon = where.rfind(':');
  if (colon != std::string::npos) {
    file = where.substr(0, colon);
    place = where.substr(colon + 1);
  }
  const bool is_line = !place.empty() && place.find_first_not_of("0123456789") == std::string::npos &&
                       place.size() < 9;
  uint32_t wanted = is_line ? static_cast<uint32_t>(std::stoul(place)) : 0;
  uint32_t best = 0;
  const Program* best_program = nullptr;
  uint32_t best_pc = 0, best_call = 0;
  bool file_known = false;
  for (const Program* shader : shaders) {
    if (shader == nullptr) continue;
    for (uint32_t pc = 0; pc < shader->code.size(); ++pc) {
      const Instruction& instruction = shader->code[pc];
      if (instruction.op != Op::Statement || instruction.location >= shader->locations.size()) continue;
      const SourceLocation& location = shader->locations[instruction.location];
      if (location.file >= shader->files.size() || shader->files[location.file] != file) continue;
      file_known = true;
      bool matches;
      if (is_line) {
        matches = location.line >= wanted && (best == 0 || location.line < best);
      } else {
        const std::string function =
            location.call == 0 ? "main" : location.call < shader->calls.size() ? shader->calls[location.call].display_name : "";
        matches = function == place && (best == 0 || location.line < best);
      }
      if (matches) {
        best = location.line;
        best_program = shader;
        best_pc = pc;
        best_call = location.call;
      }
    }
  }
  if (!file_known) {
    out_ << "No source file named " << file << ".\n";
    return;
  }
  if (best_program == nullptr) {
    if (is_line) {
      out_ << "No line " << wanted << " in file \"" << file << "\".\n";
    } else {
      out_ << "Function \"" << place << "\" not defined.\n";
    }
    return;
  }
  if (!condition.empty()) {
    const std::string error = evaluator_.check(condition, best_program->stage, scope_at(*best_program, best_pc, best_call));
    if (!error.empty()) {
      out_ << error << "\n";
      return;
    }
  }
  Breakpoint breakpoint;
  breakpoint.number = next_breakpoint_++;
  breakpoint.file = file;
  breakpoint.line = best;
  breakpoint.condition = condition;
  breakpoints_.push_back(breakpoint);
  out_ << "Breakpoint " << breakpoint.number << " at " << file << ":" << best << ".\n";
}

namespace {

// "1 3 5" to numbers; false (with the bad word) when one is not a number.
bool parse_numbers(const std::string& text, std::vector<int>& numbers, std::string& bad) {
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (word.find_first_not_of("0123456789") != std::string::npos || word.size() > 9) {
      bad = word;
      return false;
    }
    numbers.push_back(std::stoi(word));
  }
  return true;
}

}  // namespace

void Session::delete_breakpoints(const std::string& numbers) {
  std::vector<int> chosen;
  std::string bad;
  if (!parse_numbers(numbers, chosen, bad)) {
    out_ << "Convenience variable must have integer value.\nArgs must be numbers or '$' variables.\n";
    return;
  }
  if (chosen.empty()) {
    breakpoints_.clear();
    return;
  }
  for (int number : chosen) {
    auto found = std::find_if(breakpoints_.begin(), breakpoints_.end(),
                              [&](const Breakpoint& breakpoint) { return breakpoint.number == number; });
    if (found == breakpoints_.end()) {
      out_ << "No breakpoint number " << number << ".\n";
    } else {
      breakpoints_.erase(found);
    }
  }
}

void Session::info_breakpoints() {
  if (breakpoints_.empty()) {
    out_ << "No breakpoints or watchpoints.\n";
    return;
  }
  out_ << "Num     Type           Disp Enb What\n";
  for (const Breakpoint& breakpoint : breakpoints_) {
    std::string number = std::to_string(breakpoint.number);
    number.resize(8, ' ');
    out_ << number << "breakpoint     keep y   at " << breakpoint.file << ":" << breakpoint.line << "\n";
    if (!breakpoint.condition.empty()) out_ << "\tstop only if " << breakpoint.condition << "\n";
    if (breakpoint.hits > 0) {
      out_ << "\tbreakpoint already hit " << breakpoint.hits << (breakpoint.hits == 1 ? " time\n" : " times\n");
    }
  }
}

void Session::add_display(const std::string& expression) {
  displays_.emplace_back(next_display_++, expression);
  if (current().running) {
    const Evaluation value = evaluate(expression);
    out_ << displays_.back().first << ": " << expression << " = "
         << (value.ok() ? value.text(static_cast<size_t>(evaluation_lane())) : "<error: " + value.error + ">") << "\n";
  }
}

void Session::delete_displays(const std::string& numbers) {
  std::vector<int> chosen;
  std::string bad;
  if (!parse_numbers(numbers, chosen, bad)) {
    out_ << "Arguments must be display numbers.\n";
    return;
  }
  if (chosen.empty()) {
    displays_.clear();
    return;
  }
  for (int number : chosen) {
    auto found = std::find_if(displays_.begin(), displays_.end(),
                              [&](const std::pair<int, std::string>& display) { return display.first == number; });
    if (found == displays_.end()) {
      out_ << "No display number " << number << ".\n";
    } else {
      displays_.erase(found);
    }
  }
}

void Session::info_displays() {
  if (displays_.empty()) {
    out_ << "There are no auto-display expressions now.\n";
    return;
  }
  out_ << "Auto-display expressions now in effect:\nNum Enb Expression\n";
  for (const auto& [number, expression] : displays_) out_ << number << ":   y  " << expression << "\n";
}

void Session::show_displays() {
  for (const auto& [number, expression] : displays_) {
    const Evaluation value = evaluate(expression);
    out_ << number << ": " << expression << " = "
         << (value.ok() ? value.text(static_cast<size_t>(evaluation_lane())) : "<error: " + value.error + ">") << "\n";
  }
}

}  // namespace glint
