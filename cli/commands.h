// cli/: the glint program. Parses each subcommand's options, calls the
// tools, prints and sets the exit code; it includes only cli/ and tools/.
//
// Each subcommand registers its options with the app and the action to run
// once parsing succeeded.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

#include "tools/diff/diff_modes.h"
#include "tools/diff/first_divergence.h"
#include "tools/scene/scene_input.h"

namespace glint {

class CommandRegistry {
 public:
  void add(CLI::App* command, std::function<int()> action) { commands_.push_back({command, std::move(action)}); }
  // Runs the chosen subcommand and turns exceptions into one-line messages and exit codes.
  int run();

 private:
  struct Entry {
    CLI::App* command;
    std::function<int()> action;
  };
  std::vector<Entry> commands_;
};

// Options several subcommands share. Every command has -q; those that take
// a scene have it with the scene's options.
void add_quiet_flag(CLI::App& command, bool& quiet);
void add_scene_options(CLI::App& command, SceneOptions& options);
// --stress CASE, for the commands that open one invocation (debug, trace).
void add_stress_case_option(CLI::App& command, SceneOptions& options);
void add_first_divergence_options(CLI::App& command, FirstDivergenceOptions& options);
void add_diff_modes_options(CLI::App& diff, DiffModesOptions& options);

void register_render_command(CLI::App& app, CommandRegistry& registry);
void register_trace_command(CLI::App& app, CommandRegistry& registry);
void register_diff_command(CLI::App& app, CommandRegistry& registry);
void register_conform_command(CLI::App& app, CommandRegistry& registry);
void register_debug_command(CLI::App& app, CommandRegistry& registry);
void register_check_command(CLI::App& app, CommandRegistry& registry);
void register_grade_command(CLI::App& app, CommandRegistry& registry);
void register_bench_command(CLI::App& app, CommandRegistry& registry);
void register_view_command(CLI::App& app, CommandRegistry& registry);
void register_dap_command(CLI::App& app, CommandRegistry& registry);

}  // namespace glint
