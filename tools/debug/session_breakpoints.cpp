// The session's breakpoints (break, tbreak), watchpoints (watch) and
// displays: where they are, when they stop execution, and their listings.
#include <algorithm>
#include <sstream>

#include "tools/debug/expression_text.h"
#include "tools/debug/session.h"

namespace glint {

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

// Deletes the entries `numbers` names (all when it names none); false,
// with nothing deleted, when a word is not a number. `missing` is told each
// number that names no entry.
template <class Entry, class NumberOf, class Missing>
bool delete_numbered(std::vector<Entry>& entries, const std::string& numbers, NumberOf number_of, Missing missing) {
  std::vector<int> chosen;
  std::string bad;
  if (!parse_numbers(numbers, chosen, bad)) return false;
  if (chosen.empty()) entries.clear();
  for (int number : chosen) {
    auto found = std::find_if(entries.begin(), entries.end(), [&](const Entry& entry) { return number_of(entry) == number; });
    if (found == entries.end()) {
      missing(number);
    } else {
      entries.erase(found);
    }
  }
  return true;
}

std::string trimmed(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

}  // namespace

bool Session::find_line(const std::string& where, std::string& file, uint32_t& line, const Program*& shader,
                        uint32_t& pc, uint32_t& call) {
  // Every Statement of the material's two shaders, so a page's breakpoints
  // serve its vertex and fragment shader alike.
  const MeshPrograms& programs = loaded_.programs[current().recording.mesh];
  const Program* shaders[] = {programs.vertex, programs.fragment};
  file = file_of(current().position);
  std::string place = where;
  const size_t colon = where.rfind(':');
  if (colon != std::string::npos) {
    file = where.substr(0, colon);
    place = where.substr(colon + 1);
  }
  const bool is_line = !place.empty() && place.find_first_not_of("0123456789") == std::string::npos &&
                       place.size() < 9;
  const uint32_t wanted = is_line ? static_cast<uint32_t>(std::stoul(place)) : 0;
  line = 0;
  shader = nullptr;
  bool file_known = false;
  for (const Program* candidate : shaders) {
    if (candidate == nullptr) continue;
    for (uint32_t at = 0; at < candidate->code.size(); ++at) {
      const Instruction& instruction = candidate->code[at];
      if (instruction.op != Op::Statement || instruction.location >= candidate->locations.size()) continue;
      const SourceLocation& location = candidate->locations[instruction.location];
      if (location.file >= candidate->files.size() || candidate->files[location.file] != file) continue;
      file_known = true;
      bool matches;
      if (is_line) {
        matches = location.line >= wanted && (line == 0 || location.line < line);
      } else {
        const std::string function = location.call == 0                       ? "main"
                                     : location.call < candidate->calls.size() ? candidate->calls[location.call].display_name
                                                                               : "";
        matches = function == place && (line == 0 || location.line < line);
      }
      if (matches) {
        line = location.line;
        shader = candidate;
        pc = at;
        call = location.call;
      }
    }
  }
  if (!file_known) {
    out_ << "No source file named " << file << ".\n";
    return false;
  }
  if (shader == nullptr) {
    if (is_line) {
      out_ << "No line " << wanted << " in file \"" << file << "\".\n";
    } else {
      out_ << "Function \"" << place << "\" not defined.\n";
    }
    return false;
  }
  return true;
}

bool HitCondition::holds(int hits) const {
  switch (test) {
    case Test::Always: return true;
    case Test::AtLeast: return hits >= count;
    case Test::Greater: return hits > count;
    case Test::Equal: return hits == count;
    case Test::Multiple: return count > 0 && hits % count == 0;
  }
  return true;
}

bool HitCondition::parse(const std::string& text, HitCondition& condition) {
  std::string rest = trimmed(text);
  if (rest.empty()) {
    condition = HitCondition{};
    return true;
  }
  Test test = Test::AtLeast;
  for (const auto& [spelled, meant] : {std::pair<const char*, Test>{">=", Test::AtLeast}, {"==", Test::Equal},
                                       {">", Test::Greater}, {"=", Test::Equal}, {"%", Test::Multiple}}) {
    if (rest.rfind(spelled, 0) == 0) {
      test = meant;
      rest = trimmed(rest.substr(std::string(spelled).size()));
      break;
    }
  }
  if (rest.empty() || rest.size() > 9 || rest.find_first_not_of("0123456789") != std::string::npos) return false;
  condition.test = test;
  condition.count = std::stoi(rest);
  return true;
}

const Breakpoint* Session::find_breakpoint(int number) const {
  for (const Breakpoint& breakpoint : breakpoints_) {
    if (breakpoint.number == number) return &breakpoint;
  }
  return nullptr;
}

int Session::add_breakpoint(const std::string& where, const std::string& condition, bool temporary,
                            const HitCondition& hit_condition, const std::string& log_message) {
  Breakpoint breakpoint;
  const Program* shader = nullptr;
  uint32_t pc = 0, call = 0;
  if (!find_line(where, breakpoint.file, breakpoint.line, shader, pc, call)) return 0;
  if (!condition.empty()) {
    // A condition naming printed values or the shader's functions is read only where it is tested.
    const ShaderFacts& known = facts();
    bool checkable = condition.find('$') == std::string::npos;
    for (const std::string& name : expression_names(condition)) {
      for (const FunctionDefinition& definition : known.definitions) checkable = checkable && definition.name != name;
    }
    const Scope scope = scope_at(*shader, pc, call);
    const std::string text = substitute_constants(condition, known.constants, [&](const std::string& name) {
      return std::any_of(scope.variables.begin(), scope.variables.end(),
                         [&](const ScopeVariable& variable) { return variable.name == name; });
    });
    const std::string error = checkable ? evaluator_.check(text, shader->stage, scope) : "";
    if (!error.empty()) {
      out_ << error << "\n";
      return 0;
    }
  }
  breakpoint.number = next_breakpoint_++;
  breakpoint.temporary = temporary;
  breakpoint.condition = condition;
  breakpoint.hit_condition = hit_condition;
  breakpoint.log_message = log_message;
  breakpoints_.push_back(breakpoint);
  out_ << (temporary ? "Temporary breakpoint " : "Breakpoint ") << breakpoint.number << " at " << breakpoint.file
       << ":" << breakpoint.line << ".\n";
  return breakpoint.number;
}

void Session::add_watchpoint(const std::string& expression) {
  const std::string watched = trimmed(expression);
  if (watched.empty()) {
    out_ << "Argument required (an expression to watch, e.g. watch Id).\n";
    return;
  }
  Invocation& invocation = current();
  Breakpoint watchpoint;
  watchpoint.kind = Breakpoint::Kind::Watch;
  watchpoint.expression = watched;
  watchpoint.program = invocation.recording.program;
  watchpoint.scope_pc = pc_at(invocation.position);
  watchpoint.scope_call = call_at(invocation.position);
  const Evaluation value = evaluate_in(watched, watchpoint.scope_pc, watchpoint.scope_call, false);
  if (!value.ok() && !value.unassigned) {
    out_ << value.error << "\n";
    return;
  }
  // Only a write to a register the expression names can change its value.
  const Program& shader = program();
  watchpoint.reads.assign(shader.register_count(), false);
  const auto mark = [&](uint32_t first, uint32_t count) {
    for (uint32_t k = 0; first != kNoRegister && k < count && first + k < shader.register_count(); ++k) {
      watchpoint.reads[first + k] = true;
    }
  };
  const Scope scope = scope_at(shader, watchpoint.scope_pc, watchpoint.scope_call);
  for (const std::string& name : expression_names(watched)) {
    for (size_t i = 0; i < scope.variables.size(); ++i) {
      if (scope.variables[i].name == name) mark(scope.first_registers[i], scope.variables[i].type.register_count());
    }
    const BuiltinRegisters& builtins = shader.builtins;
    if (name == "gl_FragColor") mark(builtins.frag_color, 4);
    if (name == "gl_FragData") mark(builtins.frag_data, 4 * builtins.frag_data_count);
    if (name == "gl_Position") mark(builtins.position, 4);
    if (name == "gl_PointSize") mark(builtins.point_size, 1);
    // A function of the shader's may read anything.
    for (const ShaderFunction& function : functions()) {
      if (function.name == name) watchpoint.reads.assign(shader.register_count(), true);
    }
  }
  watchpoint.number = next_breakpoint_++;
  breakpoints_.push_back(watchpoint);
  out_ << "Watchpoint " << watchpoint.number << ": " << watched << "\n";
}

void Session::delete_breakpoints(const std::string& numbers) {
  const bool numbered = delete_numbered(
      breakpoints_, numbers, [](const Breakpoint& breakpoint) { return breakpoint.number; },
      [this](int number) { out_ << "No breakpoint number " << number << ".\n"; });
  if (!numbered) out_ << "Convenience variable must have integer value.\nArgs must be numbers or '$' variables.\n";
}

void Session::info_breakpoints(bool watchpoints_only) {
  const bool any = std::any_of(breakpoints_.begin(), breakpoints_.end(), [&](const Breakpoint& breakpoint) {
    return !watchpoints_only || breakpoint.kind == Breakpoint::Kind::Watch;
  });
  if (!any) {
    out_ << (watchpoints_only ? "No watchpoints.\n" : "No breakpoints or watchpoints.\n");
    return;
  }
  out_ << "Num     Type           Disp Enb What\n";
  for (const Breakpoint& breakpoint : breakpoints_) {
    const bool watch = breakpoint.kind == Breakpoint::Kind::Watch;
    if (watchpoints_only && !watch) continue;
    std::string number = std::to_string(breakpoint.number);
    number.resize(8, ' ');
    out_ << number << (watch ? "watchpoint     " : "breakpoint     ") << (breakpoint.temporary ? "del " : "keep")
         << " y   ";
    if (watch) {
      out_ << breakpoint.expression << "\n";
    } else {
      out_ << "at " << breakpoint.file << ":" << breakpoint.line << "\n";
    }
    if (!breakpoint.condition.empty()) out_ << "\tstop only if " << breakpoint.condition << "\n";
    if (breakpoint.hits > 0) {
      out_ << "\tbreakpoint already hit " << breakpoint.hits << (breakpoint.hits == 1 ? " time\n" : " times\n");
    }
  }
}

Breakpoint* Session::breakpoint_hit(size_t position) {
  Invocation& invocation = current();
  if (position >= invocation.steps() || !line_start(position)) return nullptr;
  const uint32_t line = invocation.recording.trace.steps[position].where.line;
  const std::string file = file_of(position);
  for (Breakpoint& breakpoint : breakpoints_) {
    if (breakpoint.kind != Breakpoint::Kind::Line || breakpoint.line != line || breakpoint.file != file) continue;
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
    if (!breakpoint.hit_condition.holds(breakpoint.hits)) continue;
    if (!breakpoint.log_message.empty()) {
      logged_.push_back(log_text(breakpoint.log_message));
      continue;
    }
    return &breakpoint;
  }
  return nullptr;
}

std::string Session::log_text(const std::string& message) {
  std::string text;
  size_t at = 0;
  while (at < message.size()) {
    const size_t open = message.find('{', at);
    const size_t close = open == std::string::npos ? std::string::npos : message.find('}', open);
    if (close == std::string::npos) {
      text += message.substr(at);
      break;
    }
    text += message.substr(at, open - at);
    const Evaluation value = evaluate(message.substr(open + 1, close - open - 1));
    text += value.ok() ? value.text(static_cast<size_t>(evaluation_lane()), Digits::Exact) : "<" + value.error + ">";
    at = close + 1;
  }
  return text;
}

void Session::stop_at_breakpoint(Breakpoint* breakpoint) {
  print_stop(true, breakpoint);
  last_stop_ = StopReport{StopReport::Reason::Breakpoint, breakpoint->number, ""};
  if (!breakpoint->temporary) return;
  const int number = breakpoint->number;
  breakpoints_.erase(std::remove_if(breakpoints_.begin(), breakpoints_.end(),
                                    [&](const Breakpoint& other) { return other.number == number; }),
                     breakpoints_.end());
}

WatchValue Session::watch_value(const Breakpoint& watchpoint) {
  const Evaluation value = evaluate_in(watchpoint.expression, watchpoint.scope_pc, watchpoint.scope_call, false);
  WatchValue result;
  if (!value.ok()) {
    result.text = value.unassigned ? "<not yet assigned>" : "<error: " + value.error + ">";
    return result;
  }
  const size_t lane = static_cast<size_t>(evaluation_lane());
  result.known = true;
  result.text = value.text(lane);
  for (size_t k = 0; k < value.lanes[lane].size(); ++k) {
    const bool known = value.assigned.empty() || value.assigned[k] != 0;
    result.bits.push_back(known ? value.lanes[lane][k].u : 0);
    result.bits.push_back(known ? 1 : 0);
  }
  return result;
}

std::map<int, WatchValue> Session::watch_values() {
  std::map<int, WatchValue> values;
  for (const Breakpoint& breakpoint : breakpoints_) {
    if (breakpoint.kind == Breakpoint::Kind::Watch && breakpoint.program == current().recording.program) {
      values[breakpoint.number] = watch_value(breakpoint);
    }
  }
  return values;
}

bool Session::watchpoint_hit(size_t step, bool reverse, std::map<int, WatchValue>& values) {
  if (values.empty()) return false;
  Invocation& invocation = current();
  // The step's writes, and set var's values made as the next step begins.
  std::vector<const TraceStep*> changes = {&invocation.recording.trace.steps[step]};
  const auto edit = invocation.edits.find(step + 1);
  if (edit != invocation.edits.end()) changes.push_back(&edit->second);
  bool stopped = false;
  for (Breakpoint& watchpoint : breakpoints_) {
    const auto old_value = values.find(watchpoint.number);
    if (old_value == values.end()) continue;
    bool touched = false;
    for (const TraceStep* change : changes) {
      for (const TraceWrite& write : change->writes) {
        touched = touched || (write.reg < watchpoint.reads.size() && watchpoint.reads[write.reg]);
      }
    }
    if (!touched) continue;
    const WatchValue now = watch_value(watchpoint);
    if (now == old_value->second) continue;
    ++watchpoint.hits;
    last_stop_ = StopReport{StopReport::Reason::Watchpoint, watchpoint.number, watchpoint.expression + " = " + now.text};
    out_ << "\nWatchpoint " << watchpoint.number << ": " << watchpoint.expression << "\n\nOld value = "
         << old_value->second.text << "\nNew value = " << now.text << "\n";
    old_value->second = now;
    stopped = true;
  }
  if (!stopped) return false;
  // Forwards the stop is after the statement that changed it, so that statement is named; backwards it is the stop.
  if (!reverse) {
    const TraceStep& changed = invocation.recording.trace.steps[step];
    const std::string file = changed.where.file < program().files.size() ? program().files[changed.where.file] : "?";
    out_ << "Changed by line " << changed.where.line << ": " << trimmed(source_line(file, changed.where.line)) << "\n";
  }
  const StopReport changed = last_stop_;
  print_stop(true, nullptr);
  last_stop_ = changed;
  return true;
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
  const bool numbered = delete_numbered(
      displays_, numbers, [](const std::pair<int, std::string>& display) { return display.first; },
      [this](int number) { out_ << "No display number " << number << ".\n"; });
  if (!numbered) out_ << "Arguments must be display numbers.\n";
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
