// glint view: the web page over one scene, served on this machine until
// Ctrl-C. Prints the URL with its token, as Jupyter does.
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include <pthread.h>

#include "cli/commands.h"
#include "tools/view/access.h"
#include "tools/view/view.h"

namespace glint {

namespace {

struct ViewCommand {
  SceneOptions scene;
  view::ServerOptions server;

  int run() {
    // Ctrl-C and SIGTERM end the server cleanly; they are waited for on a thread of their own,
    // so every thread starts with them blocked.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    server.host_given = !server.host.empty();
    if (!server.host_given) server.host = "127.0.0.1";
    if (server.host_given && !view::is_loopback(server.host)) {
      std::cerr << "glint view: warning: listening on " << server.host
                << ", not only this machine: anyone who can reach it and has the URL's token can read the shaders "
                   "and save over the files\n";
    }
    view::Workspace workspace(scene);
    view::Server http(workspace, server);
    std::cout << "glint view: serving " << (scene.input.empty() ? "the lecture scene" : scene.input) << " at\n  "
              << http.url() << "\n(Ctrl-C stops it)" << std::endl;
    std::atomic<bool> finished{false}, stopping{false};
    std::thread waiter([&] {
      int received = 0;
      sigwait(&signals, &received);
      stopping = true;
      // A signal may come before the server listens; stop() takes effect once it does.
      while (!finished) {
        http.stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    const bool ran = http.run();
    finished = true;
    if (!stopping) pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
    if (!ran && !stopping) {
      std::cerr << "glint view: the server stopped unexpectedly\n";
      return 2;
    }
    return 0;
  }
};

}  // namespace

void register_view_command(CLI::App& app, CommandRegistry& registry) {
  auto command = std::make_shared<ViewCommand>();
  CLI::App* view_app = app.add_subcommand(
      "view",
      "serve the web page for a scene on this machine: the frame, llvmpipe's frame and the heat map, a pixel's\n"
      "  fragment stepped forwards and backwards with its values inline, watches, the quad, vertices, edits and\n"
      "  glint check's findings. Prints the URL (with its token) to open in a browser.");
  add_scene_options(*view_app, command->scene);
  view_app->add_option("--port", command->server.port, "port to listen on (default: a free one)")
      ->check(CLI::Range(0, 65535));
  view_app->add_option("--host", command->server.host,
                       "address to listen on (default 127.0.0.1, this machine only); another one is reachable from "
                       "elsewhere and is warned about");
  registry.add(view_app, [command] { return command->run(); });
}

}  // namespace glint
