#include "cli/commands.h"

#include <iostream>
#include <new>

#include "tools/scene/scene_input.h"

namespace glint {

int CommandRegistry::run() {
  for (Entry& entry : commands_) {
    if (!entry.command->parsed()) continue;
    const std::string name = entry.command->get_name();
    try {
      return entry.action();
    } catch (const UsageError& error) {
      std::cerr << "glint " << name << ": " << error.what() << "\n";
      return 2;
    } catch (const ShaderFailure& error) {
      std::cerr << "glint " << name << ": " << error.what() << "\n";
      return 1;
    } catch (const std::bad_alloc&) {
      std::cerr << "glint " << name << ": out of memory\n";
      return 2;
    } catch (const std::exception& error) {
      std::cerr << "glint " << name << ": " << error.what() << "\n";
      return 2;
    }
  }
  std::cerr << "glint: no subcommand given; run 'glint --help'\n";
  return 2;
}

}  // namespace glint
