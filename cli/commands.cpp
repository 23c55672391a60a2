#include "cli/commands.h"

#include <new>

#include "tools/scene/scene_input.h"
#include "tools/scene/terminal.h"

namespace glint {

int CommandRegistry::run() {
  for (Entry& entry : commands_) {
    if (!entry.command->parsed()) continue;
    const std::string name = "glint " + entry.command->get_name();
    try {
      return entry.action();
    } catch (const UsageError& error) {
      print_error(name, error.what());
      return 2;
    } catch (const ShaderFailure& error) {
      print_error(name, error.what());
      return 1;
    } catch (const std::bad_alloc&) {
      print_error(name, "out of memory");
      return 2;
    } catch (const std::exception& error) {
      print_error(name, error.what());
      return 2;
    }
  }
  print_error("glint", "no command given; run 'glint help'");
  return 2;
}

}  // namespace glint
