// The debugger's command language: gdb's command names, aliases and
// habits (unique prefixes, an empty line repeats the last command), read
// line by line and carried out on a Session.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "tools/debug/session.h"

namespace glint {

class CommandInterpreter {
 public:
  CommandInterpreter(Session& session, std::ostream& out);

  // Carries out one line. Returns false when the session should end (quit).
  // Never throws: a bad command or expression is answered with a message.
  bool execute(const std::string& line);

 private:
  struct Command {
    std::string name;
    std::vector<std::string> aliases;
    std::string summary;  // one line, for `help`
    std::string details;  // for `help NAME`
    std::function<void(const std::string& arguments)> run;
    bool repeats = true;  // an empty line runs it again
  };
  void add(Command command);
  // The command `word` names (exactly, by alias, or by a unique prefix), or null with a message printed.
  const Command* find(const std::string& word);
  // The command (or alias) a mistyped word is closest to, or "" when none is near.
  std::string closest_name(const std::string& word) const;
  void help(const std::string& topic);
  // break and tbreak: [FILE:]LINE or FUNCTION, then `if CONDITION`.
  void breakpoint(const std::string& arguments, bool temporary);
  void info(const std::string& arguments);
  void set(const std::string& arguments);
  // Runs `action` `count` times (gdb's "step 3"), given as the argument.
  void repeated(const std::string& arguments, const std::function<void()>& action);

  Session& session_;
  std::ostream& out_;
  std::vector<Command> commands_;
  std::string last_line_;  // what an empty line repeats
  bool quitting_ = false;
  bool trace_commands_ = false;  // gdb's `set trace-commands on`: echo each command as "+command"
};

}  // namespace glint
