// Reading the debugger's commands: GNU readline (editing, history) on a
// terminal, plain lines otherwise.
//
// When standard input is not a terminal, gdb turns editing off and goes on
// reading commands until end of input, an error never ending the session;
// it still prints its "(gdb) " prompt, which in a captured transcript only
// runs into the output. glint debug prints no prompt then (as gdb does for
// a command file), keeps gdb's other habits (an empty line repeats the last
// command), and `set trace-commands on` echoes each command as "+command",
// as gdb's setting of that name does.
#pragma once

#include <optional>
#include <string>

namespace glint {

class LineInput {
 public:
  // Uses readline when standard input and output are terminals.
  LineInput();
  bool interactive() const { return interactive_; }
  // The next line without its newline; nothing at end of input (Ctrl-D).
  std::optional<std::string> read(const std::string& prompt);

 private:
  bool interactive_ = false;
};

}  // namespace glint
