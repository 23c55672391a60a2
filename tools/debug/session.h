// tools/debug/: glint debug as a library, the one debugger behind the
// terminal, the web page and the DAP server. May include tools/trace/,
// tools/invocation/, tools/scene/ and below.
//
// A debugging session: the recordings of the invocation being debugged
// (and, lazily, the three vertices behind a fragment), the position in the
// current one, breakpoints, watchpoints, displays and the value history.
// Moving forwards applies recorded steps and moving backwards undoes them,
// so reverse execution is exact; `set var` records the invocation again
// from its start with the new value, so what follows is computed from it.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "tools/debug/evaluate.h"
#include "tools/debug/expression_text.h"
#include "tools/debug/function_call.h"
#include "tools/debug/recording.h"
#include "tools/debug/value_history.h"
#include "tools/trace/assignments.h"
#include "tools/scene/scene_input.h"

namespace glint {

// When a breakpoint stops, by its count of hits (its condition held):
// DAP's hitCondition, as "N" or ">= N", "> N", "== N" and "% N".
struct HitCondition {
  enum class Test : uint8_t { Always, AtLeast, Greater, Equal, Multiple };
  Test test = Test::Always;
  int count = 0;
  bool holds(int hits) const;
  // False, with the condition untouched, when `text` is none of those forms.
  static bool parse(const std::string& text, HitCondition& condition);
};

// A breakpoint (break, tbreak) or a watchpoint (watch); they share numbers, as in gdb.
struct Breakpoint {
  enum class Kind : uint8_t { Line, Watch };
  int number = 0;
  Kind kind = Kind::Line;
  bool temporary = false;  // tbreak: deleted once hit
  std::string file;
  uint32_t line = 0;
  std::string condition;  // GLSL; empty for none
  int hits = 0;
  HitCondition hit_condition;
  // A log point's message: instead of stopping it logs this, with each
  // {EXPRESSION} replaced by its value.
  std::string log_message;
  // A watchpoint's expression is read in the scope it was set in, so it
  // names the same variables wherever execution goes.
  std::string expression;
  const Program* program = nullptr;
  uint32_t scope_pc = 0, scope_call = 0;
  std::vector<bool> reads;  // per register: a write to it may change the value
};

// A watched expression's value at one position, compared bit for bit.
struct WatchValue {
  bool known = false;
  std::string text;  // as printed; why there is no value when not known
  std::vector<uint32_t> bits;
  bool operator==(const WatchValue& other) const {
    return known == other.known && (known ? bits == other.bits : text == other.text);
  }
};

// What the debugger knows of a shader beyond its Program: its functions
// and its file-scope constants, read from its source once.
struct ShaderFacts {
  std::vector<FunctionDefinition> definitions;
  std::vector<ShaderFunction> functions;
  std::vector<FileConstant> constants;
};

// One recording and where the debugger stands in it.
struct Invocation {
  explicit Invocation(Recording taken);
  Recording recording;
  std::vector<Scalar> registers;  // the lane's state before step `position` runs
  Assignments assignments;        // which of its own variables the lane has written by then
  size_t position = 0;            // 0..steps; steps means the shader finished or stopped
  bool running = false;           // `run` (or `start`) was given
  // `set var`'s values, as writes made when execution arrives at their position.
  std::map<size_t, TraceStep> edits;
  size_t steps() const { return recording.trace.steps.size(); }
  bool at_end() const { return position >= steps(); }
  // The step at `at`; at the end of a recording the step budget cut, the
  // statement it stopped in; otherwise null.
  const TraceStep* step_at(size_t at) const;
  // Moves one step; false at either end.
  bool forward();
  bool backward();
};

// Why execution stopped last, for a face that reads it as data (the DAP server).
struct StopReport {
  enum class Reason : uint8_t { Step, Breakpoint, Watchpoint, NanOrInf, Undefined, Finished, BudgetStop };
  Reason reason = Reason::Step;
  int breakpoint = 0;  // Breakpoint and Watchpoint: its number
  std::string text;    // NanOrInf: what was written; Undefined: what happened; Finished: the result; BudgetStop: why
  CheckKind check = CheckKind::NanOrInf;  // Undefined: which undefined behaviour
};

// One frame of the call stack, as backtrace prints it.
struct StackFrame {
  std::string function;  // "main", "PhongReflection"
  std::string text;      // "PhongReflection (C=(1, 1, 1), …)"
  std::string file;
  uint32_t line = 0;
};

// A variable as `info locals`, `info varyings` and `info uniforms` list it.
struct ShownVariable {
  enum class Role : uint8_t { Local, Parameter, Varying, BuiltIn, Uniform };
  Role role = Role::Local;
  std::string name;
  Type type;
  std::string text;
  bool held = true;      // the program holds it; false: an input it does not read (unread_inputs.h)
  bool student = true;   // declared by the student, not the three.js prelude
};

class Session {
 public:
  // What the debugger starts on: a fragment (pixel X,Y and layer) or a vertex.
  struct Target {
    bool fragment = true;
    ImagePixel pixel;
    int layer = -1;
    size_t mesh = 0;
    uint32_t vertex = 0;
  };
  Session(LoadedScene& loaded, SceneOptions& scene, const Target& target, std::ostream& out);
  // What the draw that found the fragment said; empty for a vertex.
  const std::vector<std::string>& draw_warnings() const { return primary_->recording.draw_warnings; }

  // ---- running, forwards and backwards ----
  void run();
  void start();
  void continue_forward();
  void step(bool over_calls);
  // gdb's until: `next`, but never back into a loop body; with a line, runs to it.
  void until(const std::string& line);
  // gdb's advance: runs to a line, in whatever frame.
  void advance(const std::string& line);
  void finish();
  void reverse_step(bool over_calls);
  void reverse_continue();
  void reverse_finish();
  void continue_to_nan();

  // ---- breakpoints, watchpoints and displays ----
  // Returns the new breakpoint's number, or 0 when it was refused (the reason printed).
  int add_breakpoint(const std::string& where, const std::string& condition, bool temporary,
                     const HitCondition& hit_condition = {}, const std::string& log_message = "");
  const Breakpoint* find_breakpoint(int number) const;
  void add_watchpoint(const std::string& expression);
  void delete_breakpoints(const std::string& numbers);
  void info_breakpoints(bool watchpoints_only);
  void add_display(const std::string& expression);
  void delete_displays(const std::string& numbers);
  void show_displays();
  void info_displays();

  // ---- looking at values, and changing them ----
  // `print EXPR`; `print NAME = EXPR` (and +=, -=, *=, /=) sets the variable first.
  void print(const std::string& expression);
  // `set var NAME = EXPR`: the value from the current step on; the invocation is recorded again.
  // False, with the reason printed, when it was refused.
  bool set_variable(const std::string& assignment);
  void quad(const std::string& expression);
  void info_locals(bool parameters);
  void info_varyings();
  void info_uniforms();
  void backtrace();
  void list(const std::string& argument, bool continuing);
  void info_program();

  // ---- the same views as data, for the DAP server ----
  const StopReport& last_stop() const { return last_stop_; }
  bool running() const { return current_->running; }
  bool finished() const { return current_->at_end(); }
  size_t position() const { return current_->position; }
  const Recording& recording() const { return current_->recording; }
  // The lane of the quad being debugged (0 for a vertex).
  int debugged_lane() { return evaluation_lane(); }
  // Innermost first; empty when the shader is not being run or has finished.
  std::vector<StackFrame> frames();
  std::vector<ShownVariable> locals(bool parameters, Digits digits);
  // The varyings, then the built-in inputs, as `info varyings` lists them.
  std::vector<ShownVariable> varyings(Digits digits);
  std::vector<ShownVariable> uniforms(Digits digits);
  // `whole_quad` evaluates the neighbours' own values too.
  Evaluation value_of(const std::string& expression, bool whole_quad = false) { return evaluate(expression, whole_quad); }
  // Stops forwards movement after a statement that writes NaN or Inf, as continue_to_nan does.
  void set_stop_on_nan(bool stop) { stop_on_nan_ = stop; }
  // Stops forwards movement after a statement that does what GLSL leaves undefined, of these kinds.
  void set_stop_on_checks(std::vector<CheckKind> kinds) { stop_checks_ = std::move(kinds); }
  // What log points logged since the last call.
  std::vector<std::string> take_log_messages() { return std::exchange(logged_, {}); }

  // ---- switching invocations ----
  void switch_to_vertex(int corner);
  void switch_to_fragment();
  void move_to_pixel(const std::string& spelled);

 private:
  enum class Stop : uint8_t { Arrived, Breakpoint, Watchpoint, Exception, End };

  Invocation& current() { return *current_; }
  const Program& program() { return *current_->recording.program; }
  bool forward() { return current().forward(); }
  bool backward() { return current().backward(); }
  // Whether step `position` begins a new visit of its line: another line
  // or inline call than the step before.
  bool line_start(size_t position);
  size_t depth(size_t position);
  uint32_t call_at(size_t position);
  uint32_t pc_at(size_t position);
  uint32_t line_at(size_t position);
  // Moves until `arrived` holds after a step, a breakpoint or watchpoint
  // stops it (printed here), or the recording ends (not printed).
  Stop move_forward(const std::function<bool()>& arrived);
  Stop move_backward(const std::function<bool()>& arrived);
  // The line breakpoint at `position`, whose condition holds, or null.
  Breakpoint* breakpoint_hit(size_t position);
  // Prints a breakpoint's stop and deletes it when it was temporary.
  void stop_at_breakpoint(Breakpoint* breakpoint);
  // A watchpoint the last step (forwards or backwards) changed; prints the
  // change. `values` holds each watchpoint's value before the step.
  bool watchpoint_hit(size_t step, bool reverse, std::map<int, WatchValue>& values);
  WatchValue watch_value(const Breakpoint& watchpoint);
  // Whether step `step` wrote NaN or Inf; if so prints it and the stop.
  bool nan_stop(size_t step);
  // Whether step `step` failed one of stop_checks_; if so prints it and the stop.
  bool check_stop(size_t step);
  // Prints what a statement did (NaN written, undefined behaviour), its line, and the stop after it.
  void print_stop_after(const std::string& what, const std::string& file, uint32_t line);
  // A log point's message with each {EXPRESSION} replaced by its value.
  std::string log_text(const std::string& message);
  std::map<int, WatchValue> watch_values();
  // The line a breakpoint, until or advance names: the first with code at or after it.
  bool find_line(const std::string& where, std::string& file, uint32_t& line, const Program*& shader,
                 uint32_t& pc, uint32_t& call);
  bool require_running();
  // Says the invocation cannot go on (it finished or stopped) and returns true at the end.
  bool refuse_at_end();
  // Prints where execution stopped; `frame_line` adds "func (args) at file:line".
  void print_stop(bool frame_line, const Breakpoint* breakpoint, bool with_displays = true);
  // The end: "[fragment shader finished: …]", or where the step budget stopped it.
  void print_end();
  std::string budget_stop_text();
  std::string frame_text(uint32_t call);
  std::string source_line(const std::string& file, uint32_t line);
  std::string file_of(size_t position);

  // Evaluates at the current position; `whole_quad` runs the neighbours' own values too.
  Evaluation evaluate(const std::string& expression, bool whole_quad = false);
  // Evaluates in the scope of `pc` in inline call `call` of the current program.
  Evaluation evaluate_in(const std::string& expression, uint32_t pc, uint32_t call, bool whole_quad);
  // Evaluates an expression that reads registers `unwritten` of partly
  // assigned values (the first called `variable`): each result component
  // that depends on them is marked as not known.
  Evaluation evaluate_partly_assigned(const std::string& expression, const Scope& scope,
                                      std::vector<std::vector<Scalar>> lanes,
                                      const std::vector<std::pair<uint32_t, ScalarKind>>& unwritten,
                                      const std::string& variable);
  // The expression with each call of the shader's own functions run over
  // `lanes` (the register files it is evaluated on) and named as a bound value.
  bool bind_calls(std::string& expression, uint32_t pc, uint32_t call, const std::vector<std::vector<Scalar>>& lanes,
                  bool neighbours, std::vector<BoundValue>& bound, std::string& error);
  const ShaderFacts& facts();
  const std::vector<ShaderFunction>& functions() { return facts().functions; }
  // The function whose code inline call `call` runs, or null.
  const ShaderFunction* function_of_call(uint32_t call);
  // Evaluates an expression whose value is whole; false, with the reason printed, otherwise.
  bool evaluate_whole(const std::string& expression, Evaluation& value);
  // Gives the assignment's target its value from the current step on and
  // records the invocation again; false, with the reason printed, when it cannot.
  bool assign(const AssignmentText& assignment);
  // How the invocation ends, from where it stands: its output, its discard, or the budget stop.
  std::string ending_text(const Invocation& invocation);
  // "gl_FragColor = (…)" or "discarded at FILE:LINE" for a lane that has run to its end.
  std::string result_text(const Invocation& invocation, const std::vector<Scalar>& registers);
  // Puts a recording that the step budget cut at its stop, running, and says so.
  void open_at_stop(Invocation& invocation);
  // " (line N assigns it)": where the current invocation first writes a register of [first, first + count).
  std::string first_assignment_text(uint32_t first, uint32_t count);
  std::string first_write_text(const std::function<bool(uint32_t)>& wanted);
  // A variable of the shader's own as it stands: "<not yet assigned>" before the invocation writes it.
  std::string own_value_text(const std::string& name, const Type& type, uint32_t first, Digits digits = Digits::Six);
  // An input the shader does not read, with how glint had its value (or why it has none).
  std::string unread_text(const UnreadInput& input, Digits digits = Digits::Six);
  std::vector<std::vector<Scalar>> quad_registers();
  // What inline call `call` returned, read where its last return before step `before` left it.
  bool returned_value(uint32_t call, size_t before, Evaluation& value);
  // Which of the lanes handed to the Evaluator is the debugged one.
  int evaluation_lane();
  // Adds a printed value to the history; returns its number.
  int remember(const Evaluation& value);
  void print_finished();
  void announce();

  LoadedScene& loaded_;
  SceneOptions& scene_;
  Target target_;
  std::ostream& out_;
  Evaluator evaluator_;

  std::unique_ptr<Invocation> primary_;                    // the fragment or vertex asked for
  std::array<std::unique_ptr<Invocation>, 3> vertices_;    // a fragment's corners, recorded when asked for
  Invocation* current_ = nullptr;

  std::vector<Breakpoint> breakpoints_;
  int next_breakpoint_ = 1;
  std::vector<std::pair<int, std::string>> displays_;
  int next_display_ = 1;
  ValueHistory history_;       // gdb's $1, $2, …
  std::map<const Program*, ShaderFacts> facts_;
  uint32_t list_next_ = 0;     // the line `list` continues from
  std::string list_file_;
  StopReport last_stop_;
  bool stop_on_nan_ = false;
  std::vector<CheckKind> stop_checks_;
  std::vector<std::string> logged_;
};

}  // namespace glint
