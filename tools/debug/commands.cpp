// The command table: names, gdb's aliases, help, and the parsing of each
// command's arguments.
#include "tools/debug/commands.h"

#include <algorithm>

namespace glint {

namespace {

std::string trimmed(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const size_t last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// Splits "42 if x > 0.5" into the location and the condition.
void split_condition(const std::string& arguments, std::string& location, std::string& condition) {
  location = trimmed(arguments);
  condition.clear();
  const size_t space = location.find_first_of(" \t");
  if (space == std::string::npos) return;
  const std::string rest = trimmed(location.substr(space));
  if (rest.rfind("if", 0) == 0 && (rest.size() == 2 || rest[2] == ' ' || rest[2] == '\t' || rest[2] == '(')) {
    condition = trimmed(rest.substr(2));
    location = location.substr(0, space);
  }
}

}  // namespace

CommandInterpreter::CommandInterpreter(Session& session, std::ostream& out) : session_(session), out_(out) {
  Session& s = session_;
  add({"break", {"b", "br"}, "Set a breakpoint at a line: break [FILE:]LINE [if CONDITION].",
       "break LINE, break FILE:LINE or break FUNCTION stops before that line runs (the next line with code\n"
       "when LINE has none). 'if CONDITION' stops only when the GLSL condition holds there, e.g.\n"
       "  break 42 if NdotL < 0.0",
       [this](const std::string& arguments) { breakpoint(arguments, false); }});
  add({"tbreak", {"tb"}, "Set a breakpoint that is deleted once hit: tbreak [FILE:]LINE [if CONDITION].",
       "tbreak takes what break takes; the breakpoint stops execution once and is then deleted.",
       [this](const std::string& arguments) { breakpoint(arguments, true); }});
  add({"watch", {}, "Stop when an expression's value changes: watch EXPR.",
       "watch EXPR stops continue, run, until and advance after the statement that changes the value, and\n"
       "reverse-continue at it, printing the old and the new value. EXPR is read in the scope where watch was\n"
       "given, e.g. watch Id inside PhongReflection, or watch gl_FragColor.",
       [&s](const std::string& arguments) { s.add_watchpoint(arguments); }});
  add({"delete", {"d"}, "Delete breakpoints and watchpoints: delete [NUMBER…] (all when none is given).",
       "delete removes every breakpoint and watchpoint; delete 1 3 removes numbers 1 and 3.",
       [&s](const std::string& arguments) { s.delete_breakpoints(arguments); }});
  add({"run", {"r"}, "Start the shader from its first statement; stops at a breakpoint.",
       "run replays the recording from the start and stops at the first breakpoint (or the end).",
       [&s](const std::string&) { s.run(); }, false});
  add({"start", {}, "Start the shader and stop before its first statement.", "",
       [&s](const std::string&) { s.start(); }, false});
  add({"continue", {"c", "cont"}, "Continue until a breakpoint or the end.", "",
       [this, &s](const std::string& arguments) { repeated(arguments, [&s] { s.continue_forward(); }); }});
  add({"step", {"s"}, "Step to the next line, into inlined calls: step [COUNT].", "",
       [this, &s](const std::string& arguments) { repeated(arguments, [&s] { s.step(false); }); }});
  add({"next", {"n"}, "Step to the next line, over inlined calls: next [COUNT].", "",
       [this, &s](const std::string& arguments) { repeated(arguments, [&s] { s.step(true); }); }});
  add({"until", {"u"}, "Like next, but never back into a loop body; until LINE runs to LINE.",
       "until with no argument steps over calls like next, but when the next line would be earlier (the\n"
       "jump back to a loop's header) it runs on until a later line, so a loop is left in one go.\n"
       "until LINE runs until LINE is reached or the current function returns.",
       [&s](const std::string& arguments) { s.until(trimmed(arguments)); }});
  add({"advance", {}, "Run to a line, in whatever function: advance [FILE:]LINE.", "",
       [this, &s](const std::string& arguments) {
         if (trimmed(arguments).empty()) {
           out_ << "Argument required (a line, FILE:LINE or a function).\n";
           return;
         }
         s.advance(trimmed(arguments));
       }});
  add({"finish", {"fin"}, "Run until the current inlined call returns; prints its value.", "",
       [&s](const std::string&) { s.finish(); }});
  add({"reverse-step", {"rs"}, "Step back to the previous line, into calls: reverse-step [COUNT].", "",
       [this, &s](const std::string& arguments) { repeated(arguments, [&s] { s.reverse_step(false); }); }});
  add({"reverse-next", {"rn"}, "Step back to the previous line, over calls: reverse-next [COUNT].", "",
       [this, &s](const std::string& arguments) { repeated(arguments, [&s] { s.reverse_step(true); }); }});
  add({"reverse-continue", {"rc"}, "Run backwards to the previous breakpoint or the start.", "",
       [&s](const std::string&) { s.reverse_continue(); }});
  add({"reverse-finish", {}, "Run backwards to where the current inlined call was made.", "",
       [&s](const std::string&) { s.reverse_finish(); }});
  add({"continue-to-nan", {}, "Continue until a statement writes NaN or Inf (or a breakpoint).", "",
       [&s](const std::string&) { s.continue_to_nan(); }});
  add({"print", {"p", "inspect"}, "Print the value of a GLSL expression as $N: print EXPR.",
       "EXPR is any GLSL ES 1.00 expression over what is in scope: locals, parameters, globals, constants,\n"
       "uniforms, varyings, attributes and built-ins (gl_FragCoord, …), e.g. print normalize(N).xy,\n"
       "print dot(N, L), print lights[1].color. It runs on the same interpreter as the shader; vectors print\n"
       "as tuples, matrices as their columns. The shader's own functions may be called: print lambert(N, L)\n"
       "runs the function's compiled code on the current values. Each value printed becomes $1, $2, …;\n"
       "$N, $ (the last) and $$ (the one before) may be used in later expressions. print NAME = EXPR sets\n"
       "the variable first, as set var does.",
       [&s](const std::string& arguments) { s.print(trimmed(arguments)); }});
  add({"display", {"disp"}, "Print an expression after every stop: display EXPR.", "",
       [&s](const std::string& arguments) {
         if (trimmed(arguments).empty()) {
           s.show_displays();
         } else {
           s.add_display(trimmed(arguments));
         }
       }});
  add({"undisplay", {}, "Stop displaying expressions: undisplay [NUMBER…] (all when none is given).", "",
       [&s](const std::string& arguments) { s.delete_displays(arguments); }});
  add({"info", {"i"}, "Show things: info breakpoints|watchpoints|locals|args|varyings|uniforms|display|program.", "",
       [this](const std::string& arguments) { info(arguments); }});
  add({"backtrace", {"bt", "where"}, "Show the inlined call stack.", "",
       [&s](const std::string&) { s.backtrace(); }});
  add({"list", {"l"}, "List source lines: list [LINE | FIRST,LAST]; again to go on.", "",
       [&s](const std::string& arguments) { s.list(trimmed(arguments), true); }});
  add({"quad", {}, "Show an expression in the fragment's 2x2 quad, with dFdx and dFdy: quad EXPR.",
       "quad EXPR evaluates EXPR in each lane of the quad the fragment was shaded in (helper lanes too)\n"
       "at this moment, and its derivatives as dFdx and dFdy compute them there.",
       [&s](const std::string& arguments) { s.quad(trimmed(arguments)); }});
  add({"vertex", {}, "Switch to vertex 0, 1 or 2 of the fragment's triangle: vertex K.",
       "vertex K replays the vertex shader invocation of the triangle's K-th vertex, stopped at its start;\n"
       "'fragment' (or 'back') returns to the fragment where it was.",
       [this, &s](const std::string& arguments) {
         const std::string corner = trimmed(arguments);
         if (corner.size() != 1 || corner[0] < '0' || corner[0] > '2') {
           out_ << "Usage: vertex 0|1|2\n";
           return;
         }
         s.switch_to_vertex(corner[0] - '0');
       }});
  add({"fragment", {"back"}, "Return from a vertex to the fragment.", "",
       [&s](const std::string&) { s.switch_to_fragment(); }});
  add({"pixel", {}, "Record the fragment at another pixel: pixel X,Y (image coordinates, top left origin).", "",
       [&s](const std::string& arguments) { s.move_to_pixel(trimmed(arguments)); }, false});
  add({"set", {}, "set var NAME = EXPR: change a variable from here on; set trace-commands on|off.",
       "set var NAME = EXPR (or set variable, or set NAME = EXPR) gives a local, a global or an output its new\n"
       "value at the current step and runs the invocation again from there, so every later value follows\n"
       "from it; NAME.x, NAME[i] and NAME.field work too. Uniforms, varyings of a fragment shader,\n"
       "attributes and built-in inputs are read-only, as in the shader. set trace-commands on echoes each\n"
       "command before its output, as '+command'.",
       [this](const std::string& arguments) { set(arguments); }});
  add({"help", {"h"}, "Describe the commands: help [COMMAND].", "",
       [this](const std::string& arguments) { help(trimmed(arguments)); }});
  add({"quit", {"q", "exit"}, "Leave the debugger (Ctrl-D does too).", "",
       [this](const std::string&) { quitting_ = true; }, false});
}

void CommandInterpreter::add(Command command) { commands_.push_back(std::move(command)); }

void CommandInterpreter::breakpoint(const std::string& arguments, bool temporary) {
  std::string location, condition;
  split_condition(arguments, location, condition);
  if (location.empty()) {
    out_ << "Argument required (a line, FILE:LINE or a function).\n";
    return;
  }
  session_.add_breakpoint(location, condition, temporary);
}

const CommandInterpreter::Command* CommandInterpreter::find(const std::string& word) {
  for (const Command& command : commands_) {
    if (command.name == word) return &command;
    if (std::find(command.aliases.begin(), command.aliases.end(), word) != command.aliases.end()) return &command;
  }
  std::vector<const Command*> matches;
  for (const Command& command : commands_) {
    if (command.name.rfind(word, 0) == 0) matches.push_back(&command);
  }
  if (matches.size() == 1) return matches[0];
  if (matches.empty()) {
    out_ << "Undefined command: \"" << word << "\".";
    const std::string suggestion = closest_name(word);
    if (!suggestion.empty()) out_ << "  Did you mean \"" << suggestion << "\"?";
    out_ << "\nThe commands:";
    for (size_t i = 0; i < commands_.size(); ++i) out_ << (i ? ", " : " ") << commands_[i].name;
    out_ << ". \"help COMMAND\" describes one.\n";
    return nullptr;
  }
  out_ << "Ambiguous command \"" << word << "\":";
  for (size_t i = 0; i < matches.size(); ++i) out_ << (i ? ", " : " ") << matches[i]->name;
  out_ << ".\n";
  return nullptr;
}

namespace {

// Levenshtein distance: the fewest insertions, deletions and substitutions from a to b.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string CommandInterpreter::closest_name(const std::string& word) const {
  // A typo is a few letters off; a longer word may be further off.
  const size_t allowed = word.size() <= 4 ? 1 : 2;
  std::string best;
  size_t best_distance = allowed + 1;
  for (const Command& command : commands_) {
    std::vector<std::string> names = command.aliases;
    names.insert(names.begin(), command.name);
    for (const std::string& name : names) {
      const size_t distance = edit_distance(word, name);
      if (distance < best_distance) {
        best_distance = distance;
        best = command.name;
      }
    }
  }
  return best;
}

bool CommandInterpreter::execute(const std::string& raw_line) {
  std::string line = trimmed(raw_line);
  if (line.empty()) {
    // gdb: an empty line repeats the last command; a repeated `list` goes on.
    if (last_line_.empty()) return true;
    line = last_line_;
  } else if (line[0] == '#') {
    return true;  // a comment, as in gdb command files
  }
  const size_t space = line.find_first_of(" \t");
  const std::string word = line.substr(0, space);
  const std::string arguments = space == std::string::npos ? "" : line.substr(space + 1);
  if (trace_commands_) out_ << "+" << line << "\n";
  const Command* command = find(word);
  if (command == nullptr) {
    out_.flush();
    return true;
  }
  last_line_ = command->repeats ? (command->name == "list" ? "list" : line) : "";
  try {
    command->run(arguments);
  } catch (const std::exception& error) {
    out_ << error.what() << "\n";
  }
  out_.flush();
  return !quitting_;
}

void CommandInterpreter::repeated(const std::string& arguments, const std::function<void()>& action) {
  const std::string count_text = trimmed(arguments);
  int count = 1;
  if (!count_text.empty()) {
    if (count_text.size() > 6 || count_text.find_first_not_of("0123456789") != std::string::npos) {
      out_ << "Invalid number \"" << count_text << "\".\n";
      return;
    }
    count = std::stoi(count_text);
  }
  for (int i = 0; i < count; ++i) action();
}

void CommandInterpreter::info(const std::string& arguments) {
  const std::string topic = trimmed(arguments);
  const std::vector<std::pair<std::string, std::function<void()>>> topics = {
      {"breakpoints", [this] { session_.info_breakpoints(false); }},
      {"watchpoints", [this] { session_.info_breakpoints(true); }},
      {"locals", [this] { session_.info_locals(false); }},
      {"args", [this] { session_.info_locals(true); }},
      {"varyings", [this] { session_.info_varyings(); }},
      {"uniforms", [this] { session_.info_uniforms(); }},
      {"display", [this] { session_.info_displays(); }},
      {"program", [this] { session_.info_program(); }},
  };
  if (topic.empty()) {
    out_ << "\"info\" must be followed by the name of an info command:";
    for (const auto& entry : topics) out_ << " " << entry.first;
    out_ << "\n";
    return;
  }
  for (const auto& [name, show] : topics) {
    if (name.rfind(topic, 0) == 0) {
      show();
      return;
    }
  }
  out_ << "Undefined info command: \"" << topic << "\".  Try \"help info\".\n";
}

void CommandInterpreter::set(const std::string& arguments) {
  const std::string setting = trimmed(arguments);
  for (const char* word : {"variable", "var"}) {
    const std::string spelled = word;
    if (setting.rfind(spelled, 0) == 0 && (setting.size() == spelled.size() || setting[spelled.size()] == ' ')) {
      session_.set_variable(trimmed(setting.substr(spelled.size())));
      return;
    }
  }
  if (setting.rfind("trace-commands", 0) != 0 && setting.find('=') != std::string::npos) {
    session_.set_variable(setting);
    return;
  }
  if (setting == "trace-commands on" || setting == "trace-commands") {
    trace_commands_ = true;
  } else if (setting == "trace-commands off") {
    trace_commands_ = false;
  } else {
    out_ << "Undefined set command: \"" << setting << "\".  Try \"help set\".\n";
  }
}

void CommandInterpreter::help(const std::string& topic) {
  if (topic.empty()) {
    out_ << "Commands (gdb's names; a unique prefix is enough, an empty line repeats the last command):\n";
    for (const Command& command : commands_) {
      std::string names = command.name;
      for (const std::string& alias : command.aliases) names += ", " + alias;
      names.resize(std::max<size_t>(names.size() + 1, 24), ' ');
      out_ << "  " << names << command.summary << "\n";
    }
    out_ << "Type \"help\" followed by a command name for more.\n";
    return;
  }
  const Command* command = find(topic);
  if (command == nullptr) return;
  out_ << command->summary << "\n";
  if (!command->details.empty()) out_ << command->details << "\n";
  if (!command->aliases.empty()) {
    out_ << "Aliases:";
    for (const std::string& alias : command->aliases) out_ << " " << alias;
    out_ << "\n";
  }
}

}  // namespace glint
