// glint dap: the Debug Adapter Protocol on standard input and output, or
// on a loopback port, for VS Code and other editors (tools/dap/).
#include <iostream>
#include <memory>
#include <unistd.h>

#include "cli/commands.h"
#include "tools/dap/transport.h"

namespace glint {

namespace {

struct DapCommand {
  int port = -1;

  int run() {
    if (port < 0) return serve_debug_adapter(STDIN_FILENO, STDOUT_FILENO);
    return serve_debug_adapter_on_port(port, [](int listening, const std::string& token) {
      std::cout << "glint dap listening on 127.0.0.1:" << listening << "; give the launch configuration \"token\": \""
                << token << "\"" << std::endl;
    });
  }
};

}  // namespace

void register_dap_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<DapCommand>();
  CLI::App* dap_app = app.add_subcommand(
      "dap",
      "serve the Debug Adapter Protocol on standard input and output, for VS Code (editors/vscode/) and other\n"
      "  editors: launch with \"program\" (PAGE.html#v,f, SCENE.json, or a .frag with \"vertex\") and \"pixel\": [x, y]\n"
      "  or \"vertexIndex\"; breakpoints, stepping both ways, scopes, evaluate, setVariable, NaN exceptions.");
  dap_app->add_option("--port", command->port,
                      "listen on 127.0.0.1:PORT instead (0: a free port), print it with the token a launch must give, and "
                      "serve one connection")
      ->check(CLI::Range(0, 65535));
  registry.add(dap_app, [command] { return command->run(); });
}

}  // namespace glint
