// tools/view/: glint view as a library, the web page a class uses: a local
// HTTP server (cpp-httplib) over a Workspace (workspace.h), which calls the
// other tools on the scene given; the page's files are built in
// (page_assets.h). Every request needs the token the URL carries, names
// this machine in its Host header, and is answered (an error at worst)
// without taking the server down. May include the other tools' folders and
// below; only this folder's .cpp files include httplib.
#pragma once

#include <memory>
#include <string>

#include "tools/view/workspace.h"

namespace glint::view {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 0;             // 0: a free port
  bool host_given = false;  // --host: Host headers may also be IP literals and the host itself
  size_t threads = 16;      // connections served at once (a browser keeps several open)
};

// Bounds on what a request may carry.
inline constexpr size_t kMaxRequestBody = 1024 * 1024;

class Server {
 public:
  // Binds the port; throws UsageError when it cannot.
  Server(Workspace& workspace, const ServerOptions& options);
  ~Server();
  int port() const;
  const std::string& token() const;
  // The address to open, token included: http://127.0.0.1:PORT/?token=…
  std::string url() const;
  // Answers requests until stop(); false when the server could not run.
  bool run();
  // Safe to call from another thread.
  void stop();

 private:
  struct Routes;
  std::unique_ptr<Routes> routes_;
};

}  // namespace glint::view
