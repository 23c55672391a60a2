// The session's movement through a recording. A stop is always at the
// start of a step, before it runs, as gdb stops before a line runs.
#include "tools/debug/session.h"

#include <algorithm>
#include <cmath>

#include "tools/trace/trace_format.h"

namespace glint {

Invocation::Invocation(Recording taken)
    : recording(std::move(taken)), registers(recording.trace.initial), assignments(*recording.program) {
  for (const RegisterEdit& edit : recording.edits) {
    TraceWrite write;
    write.reg = edit.reg;
    write.before = edit.before;
    write.after = edit.value;
    edits[edit.position].writes.push_back(write);
  }
  const auto at_start = edits.find(0);
  if (at_start != edits.end()) {
    apply_step(at_start->second, registers);
    assignments.apply(at_start->second);
  }
}

const TraceStep* Invocation::step_at(size_t at) const {
  if (at < steps()) return &recording.trace.steps[at];
  return at == steps() && recording.stop.stopped ? &recording.stop.step : nullptr;
}

bool Invocation::forward() {
  if (position >= steps()) return false;
  const TraceStep& step = recording.trace.steps[position];
  apply_step(step, registers);
  assignments.apply(step);
  ++position;
  const auto edit = edits.find(position);
  if (edit != edits.end()) {
    apply_step(edit->second, registers);
    assignments.apply(edit->second);
  }
  return true;
}

bool Invocation::backward() {
  if (position == 0) return false;
  const auto edit = edits.find(position);
  if (edit != edits.end()) {
    undo_step(edit->second, registers);
    assignments.undo(edit->second);
  }
  --position;
  const TraceStep& step = recording.trace.steps[position];
  undo_step(step, registers);
  assignments.undo(step);
  return true;
}

Session::Session(LoadedScene& loaded, SceneOptions& scene, const Target& target, std::ostream& out)
    : loaded_(loaded), scene_(scene), target_(target), out_(out) {
  primary_ = std::make_unique<Invocation>(target.fragment
                                              ? record_fragment(loaded_, scene_, target.pixel, target.layer)
                                              : record_vertex(loaded_, scene_, target.mesh, target.vertex));
  current_ = primary_.get();
  announce();
  open_at_stop(*primary_);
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

Session::Stop Session::move_forward(const std::function<bool()>& arrived) {
  Invocation& invocation = current();
  std::map<int, WatchValue> values = watch_values();
  while (forward()) {
    if (watchpoint_hit(invocation.position - 1, false, values)) return Stop::Watchpoint;
    if (stop_on_nan_ && nan_stop(invocation.position - 1)) return Stop::Exception;
    if (!stop_checks_.empty() && check_stop(invocation.position - 1)) return Stop::Exception;
    if (invocation.at_end()) return Stop::End;
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      stop_at_breakpoint(hit);
      return Stop::Breakpoint;
    }
    if (arrived()) return Stop::Arrived;
  }
  return Stop::End;
}

Session::Stop Session::move_backward(const std::function<bool()>& arrived) {
  Invocation& invocation = current();
  std::map<int, WatchValue> values = watch_values();
  while (backward()) {
    if (watchpoint_hit(invocation.position, true, values)) return Stop::Watchpoint;
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      stop_at_breakpoint(hit);
      return Stop::Breakpoint;
    }
    if (arrived()) return Stop::Arrived;
    if (invocation.position == 0) break;
  }
  return Stop::End;
}

void Session::run() {
  Invocation& invocation = current();
  if (invocation.running) out_ << "Starting the " << invocation.recording.description << " again from the top.\n";
  while (backward()) {
  }
  invocation.running = true;
  if (Breakpoint* hit = breakpoint_hit(0)) {
    stop_at_breakpoint(hit);
    return;
  }
  if (move_forward([] { return false; }) == Stop::End) print_end();
}

void Session::start() {
  while (backward()) {
  }
  current().running = true;
  print_stop(true, nullptr);
}

void Session::continue_forward() {
  if (!require_running() || refuse_at_end()) return;
  if (move_forward([] { return false; }) == Stop::End) print_end();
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
        stop_at_breakpoint(hit);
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
  if (hit != nullptr) {
    stop_at_breakpoint(hit);
  } else {
    print_stop(call_at(invocation.position) != start_call, nullptr);
  }
}

namespace {

bool chain_contains(const Program& program, uint32_t call, uint32_t wanted) {
  for (uint32_t link : call_chain(program, call)) {
    if (link == wanted) return true;
  }
  return false;
}

}  // namespace

void Session::until(const std::string& line) {
  if (!require_running() || refuse_at_end()) return;
  Invocation& invocation = current();
  const size_t start_depth = depth(invocation.position);
  const uint32_t start_call = call_at(invocation.position);
  const uint32_t start_line = line_at(invocation.position);
  // gdb's until stops when the frame it began in returns, whatever it was given.
  const auto left_frame = [&] {
    return depth(invocation.position) < start_depth ||
           (start_call != 0 && !chain_contains(program(), call_at(invocation.position), start_call));
  };
  Stop stop;
  if (line.empty()) {
    // `next`, except that a jump back (to a loop's header) keeps going until a later line.
    stop = move_forward([&] {
      const size_t at = invocation.position;
      if (!line_start(at)) return false;
      if (left_frame()) return true;
      if (depth(at) > start_depth) return false;
      return line_at(at) > start_line;
    });
  } else {
    std::string file;
    uint32_t wanted = 0, pc = 0, call = 0;
    const Program* shader = nullptr;
    if (!find_line(line, file, wanted, shader, pc, call)) return;
    stop = move_forward([&] {
      const size_t at = invocation.position;
      if (!line_start(at)) return false;
      return left_frame() || (line_at(at) == wanted && file_of(at) == file && depth(at) <= start_depth);
    });
  }
  if (stop == Stop::End) print_end();
  if (stop == Stop::Arrived) print_stop(!line.empty() || call_at(invocation.position) != start_call, nullptr);
}

void Session::advance(const std::string& line) {
  if (!require_running() || refuse_at_end()) return;
  std::string file;
  uint32_t wanted = 0, pc = 0, call = 0;
  const Program* shader = nullptr;
  if (!find_line(line, file, wanted, shader, pc, call)) return;
  Invocation& invocation = current();
  const Stop stop = move_forward([&] {
    const size_t at = invocation.position;
    return line_start(at) && line_at(at) == wanted && file_of(at) == file;
  });
  if (stop == Stop::End) print_end();
  if (stop == Stop::Arrived) print_stop(true, nullptr);
}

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
  const Stop stop = move_forward([&] { return !chain_contains(program(), call_at(invocation.position), call); });
  if (stop == Stop::Breakpoint || stop == Stop::Watchpoint || stop == Stop::Exception) return;
  Evaluation value;
  const bool returned = returned_value(call, invocation.position, value);
  // gdb's order: the place, the value, then the displays.
  print_stop(true, nullptr, false);
  if (returned) out_ << "Value returned is $" << history_.add(value, 0) << " = " << value.text(0) << "\n";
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
  if (current().position == 0 || move_backward([] { return false; }) == Stop::End) {
    out_ << "\nNo more reverse-execution history.\n";
    print_stop(true, nullptr);
  }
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

bool Session::nan_stop(size_t step) {
  Invocation& invocation = current();
  const Program& shader = program();
  const TraceStep& done = invocation.recording.trace.steps[step];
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
    const std::string written = std::string(std::isnan(write.after.f) ? "NaN" : "Inf") + " written at " + file + ":" +
                                std::to_string(done.where.line) + ": " + what;
    print_stop_after(written, file, done.where.line);
    last_stop_ = StopReport{StopReport::Reason::NanOrInf, 0, written};
    return true;
  }
  return false;
}

void Session::print_stop_after(const std::string& what, const std::string& file, uint32_t line) {
  out_ << "\n" << what << "\n" << line << "\t" << source_line(file, line) << "\n";
  if (current().at_end()) {
    print_end();
  } else {
    print_stop(true, nullptr);
  }
}

bool Session::check_stop(size_t step) {
  Invocation& invocation = current();
  for (const StepCheck& check : invocation.recording.checks) {
    if (check.position != step) continue;
    if (std::find(stop_checks_.begin(), stop_checks_.end(), check.kind) == stop_checks_.end()) continue;
    const TraceStep& done = invocation.recording.trace.steps[step];
    const std::string file = file_of(step);
    const std::string text = check.message + " (" + check_kind_name(check.kind) + ") at " + file + ":" +
                             std::to_string(done.where.line);
    print_stop_after(text, file, done.where.line);
    last_stop_ = StopReport{StopReport::Reason::Undefined, 0, text, check.kind};
    return true;
  }
  return false;
}

void Session::continue_to_nan() {
  if (!require_running() || refuse_at_end()) return;
  Invocation& invocation = current();
  while (forward()) {
    if (nan_stop(invocation.position - 1)) return;
    if (Breakpoint* hit = breakpoint_hit(invocation.position)) {
      stop_at_breakpoint(hit);
      return;
    }
  }
  out_ << "No statement wrote NaN or Inf.\n";
  print_end();
}

}  // namespace glint
