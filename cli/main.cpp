// glint: runs GLSL ES 1.00 shaders on the CPU as a GPU driver would.
// Exit codes: 0 ok, 1 the shader or comparison failed, 2 bad usage or unreadable input.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "glint_commit.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/terminal.h"

namespace {

std::string version_text() {
  return std::string("glint 0.1 (commit ") + GLINT_COMMIT + ")\n" + glint::library_versions();
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(command->get_name());
  return names;
}

std::string command_list(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return list;
}

std::string not_a_command(const std::string& word, const std::vector<std::string>& names) {
  const std::string guess = glint::closest_spelling(word, names);
  return "'" + word + "' is not a command" + (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
         " The commands: " + command_list(names);
}

// `glint help [COMMAND]`, and a first word that names no command. Returns
// the exit code when the arguments were answered here, -1 otherwise.
int answer_without_parsing(CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> names = command_names(app);
  const auto is_command = [&](const std::string& word) {
    return std::find(names.begin(), names.end(), word) != names.end();
  };
  if (argc < 2) {
    glint::print_error("glint", "no command given. The commands: " + command_list(names) +
                                    " ('glint help' describes them)");
    return 2;
  }
  const std::string first = argv[1];
  if (first == "help" && argc >= 3) {
    if (!is_command(argv[2])) {
      glint::print_error("glint help", not_a_command(argv[2], names));
      return 2;
    }
    std::cout << app.get_subcommand(argv[2])->help();
    return 0;
  }
  if (first == "help") {
    std::cout << app.help();
    return 0;
  }
  if (first.empty() || first[0] == '-' || is_command(first)) return -1;
  glint::print_error("glint", not_a_command(first, names) + " ('glint help COMMAND' describes one)");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"glint: run GLSL ES 1.00 shaders (three.js r92 ShaderMaterial) on the CPU, exactly as a driver would",
               "glint"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text, "print glint's commit and the glslang and Mesa it runs with");
  glint::CommandRegistry registry;
  glint::register_render_command(app, registry);
  glint::register_trace_command(app, registry);
  glint::register_diff_command(app, registry);
  glint::register_conform_command(app, registry);
  glint::register_debug_command(app, registry);
  glint::register_check_command(app, registry);
  glint::register_grade_command(app, registry);
  glint::register_bench_command(app, registry);
  glint::register_view_command(app, registry);
  glint::register_dap_command(app, registry);
  if (const int answered = answer_without_parsing(app, argc, argv); answered >= 0) return answered;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    glint::print_error("glint", error.what());
    std::cerr << "Run 'glint help' for the commands, or 'glint help COMMAND'.\n";
    return 2;
  }
  return registry.run();
}
