// tools/debug/: glint debug as a library, the one debugger behind the
// terminal, the web page and the DAP server. May include tools/trace/,
// tools/invocation/, tools/scene/ and below.
//
// A debugging session: the recordings of the invocation being debugged
// (and, lazily, the three vertices behind a fragment), the position in the
// current one, breakpoints and displays. Moving forwards applies recorded
// steps and moving backwards undoes them, so reverse execution is exact. An
// invocation the step budget stopped opens at its stop.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "tools/debug/evaluate.h"
#include "tools/debug/recording.h"
#include "tools/trace/assignments.h"
#include "tools/scene/scene_input.h"

namespace glint {

struct Breakpoint {
  int number = 0;
  std::string file;
  uint32_t line = 0;
  std::string condition;  // GLSL; empty for none
  int hits = 0;
};

// One recording and where the debugger stands in it.
struct Invocation {
  explicit Invocation(Recording taken)
      : recording(std::move(taken)), registers(recording.trace.initial), assignments(*recording.program) {}
  Recording recording;
  std::vector<Scalar> registers;  // the lane's state before step `position` runs
  Assignments assignments;        // which of its own variables the lane has written by then
  size_t position = 0;            // 0..steps; steps means the shader finished or stopped
  bool running = false;           // `run` (or `start`) was given
  size_t steps() const { return recording.trace.steps.size(); }
  bool at_end() const { return position >= steps(); }
  // The step at `at`; at the end of a recording the step budget cut, the
  // statement it stopped in; otherwise null.
  const TraceStep* step_at(size_t at) const {
    if (at < steps()) return &recording.trace.steps[at];
    return at == steps() && recording.stop.stopped ? &recording.stop.step : nullptr;
  }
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

  // ---- running, forwards and backwards ----
  void run();
  void start();
  void continue_forward();
  void step(bool over_calls);
  void finish();
  void reverse_step(bool over_calls);
  void reverse_continue();
  void reverse_finish();
  void continue_to_nan();

  // ---- breakpoints and displays ----
  void add_breakpoint(const std::string& where, const std::string& condition);
  void delete_breakpoints(const std::string& numbers);
  void info_breakpoints();
  void add_display(const std::string& expression);
  void delete_displays(const std::string& numbers);
  void show_displays();
  void info_displays();

  // ---- looking at values ----
  void print(const std::string& expression);
  void quad(const std::string& expression);
  void info_locals(bool parameters);
  void info_varyings();
  void info_uniforms();
  void backtrace();
  void list(const std::string& argument, bool continuing);
  void info_program();

  // ---- switching invocations ----
  void switch_to_vertex(int corner);
  void switch_to_fragment();
  void move_to_pixel(const std::string& spelled);

 private:
  Invocation& current() { return *current_; }
  const Program& program() { return *current_->recording.program; }
  // Moves one step; false at either end.
  bool forward();
  bool backward();
  // Whether step `position` begins a new visit of its line: another line
  // or inline call than the step before.
  bool line_start(size_t position);
  size_t depth(size_t position);
  uint32_t call_at(size_t position);
  uint32_t pc_at(size_t position);
  uint32_t line_at(size_t position);
  // The breakpoint at `position`, whose condition holds, or null.
  Breakpoint* breakpoint_hit(size_t position);
  bool require_running();
  // Says the invocation cannot go on (it finished or stopped) and returns true at the end.
  bool refuse_at_end();
  // Prints where execution stopped; `frame_line` adds "func (args) at file:line".
  void print_stop(bool frame_line, const Breakpoint* breakpoint, bool with_displays = true);
  // The end: "[fragment shader finished: …]", or where the step budget stopped it.
  void print_end();
  std::string budget_stop_text();
  // Puts a recording that the step budget cut at its stop, running, and says so.
  void open_at_stop(Invocation& invocation);
  std::string frame_text(uint32_t call);
  std::string source_line(const std::string& file, uint32_t line);
  std::string file_of(size_t position);
  // Evaluates at the current position; `whole_quad` runs the neighbours' own values too.
  Evaluation evaluate(const std::string& expression, bool whole_quad = false);
  // Evaluates an expression that reads registers `unwritten` of partly
  // assigned values (the first called `variable`): each result component
  // that depends on them is marked as not known.
  Evaluation evaluate_partly_assigned(const std::string& expression, const Scope& scope,
                                      std::vector<std::vector<Scalar>> lanes,
                                      const std::vector<std::pair<uint32_t, ScalarKind>>& unwritten,
                                      const std::string& variable);
  // " (line N assigns it)": where the current invocation first writes a register of [first, first + count).
  std::string first_assignment_text(uint32_t first, uint32_t count);
  std::string first_write_text(const std::function<bool(uint32_t)>& wanted);
  // A variable of the shader's own as it stands: "<not yet assigned>" before the invocation writes it.
  std::string own_value_text(const std::string& name, const Type& type, uint32_t first);
  // An input the shader does not read, with how glint had its value (or why it has none).
  std::string unread_text(const UnreadInput& input);
  std::vector<std::vector<Scalar>> quad_registers();
  std::string returned_value(uint32_t call, size_t before);
  // Which of the lanes handed to the Evaluator is the debugged one.
  int evaluation_lane();
  void print_finished();
  void record_fragment_target();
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
  int value_number_ = 0;       // gdb's $1, $2, … value history numbering
  uint32_t list_next_ = 0;     // the line `list` continues from
  std::string list_file_;
};

}  // namespace glint
