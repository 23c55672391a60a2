#include "tools/dap/transport.h"

#include <arpa/inet.h>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "tools/dap/adapter.h"
#include "tools/dap/protocol.h"
#include "tools/scene/scene_input.h"
#include "tools/scene/access_token.h"

namespace glint {

namespace {

// A client may hand over non-blocking pipes (node does): wait until `fd` is ready rather than fail.
bool wait_for(int fd, short events) {
  pollfd wanted{fd, events, 0};
  while (true) {
    const int ready = ::poll(&wanted, 1, -1);
    if (ready > 0) return true;
    if (ready < 0 && errno != EINTR) return false;
  }
}

bool write_all(int output, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t written = ::write(output, bytes.data() + done, bytes.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_for(output, POLLOUT)) return false;
      continue;
    }
    if (written <= 0) return false;
    done += static_cast<size_t>(written);
  }
  return true;
}

}  // namespace

int serve_debug_adapter(int input, int output, const std::string& required_token) {
  // A client that goes away must end the session, not kill it mid-write.
  std::signal(SIGPIPE, SIG_IGN);
  bool broken = false;
  DebugAdapter adapter([&](const nlohmann::json& message) {
    // Text that is not UTF-8 (a shader's comment in Latin-1) is sent with replacement characters, never refused.
    const std::string body = message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    broken = broken || !write_all(output, frame_message(body));
  }, required_token);
  MessageReader reader;
  char buffer[65536];
  while (!adapter.ended() && !broken) {
    const ssize_t count = ::read(input, buffer, sizeof buffer);
    if (count < 0 && errno == EINTR) continue;
    if (count < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_for(input, POLLIN)) return 2;
      continue;
    }
    if (count < 0) return 2;
    if (count == 0) return 0;  // the client closed its end: the session is over
    reader.add(buffer, static_cast<size_t>(count));
    while (std::optional<FramedMessage> message = reader.next()) {
      if (message->ok()) {
        adapter.receive(message->body);
      } else {
        adapter.refuse(message->error);
      }
      if (adapter.ended()) break;
    }
  }
  return 0;
}

int serve_debug_adapter_on_port(int port, const std::function<void(int port, const std::string& token)>& listening) {
  if (port < 0 || port > 65535) throw UsageError("--port must be 0 to 65535 (0: any free port)");
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) throw UsageError(std::string("cannot open a socket: ") + std::strerror(errno));
  const int reuse = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &reuse, sizeof reuse);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 || ::listen(listener, 1) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listener);
    throw UsageError("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t length = sizeof address;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string token = random_token();
  listening(ntohs(address.sin_port), token);
  int connection = -1;
  while (connection < 0) {
    sockaddr_in peer{};
    socklen_t peer_length = sizeof peer;
    connection = ::accept(listener, reinterpret_cast<sockaddr*>(&peer), &peer_length);
    if (connection < 0 && errno == EINTR) continue;
    if (connection < 0) {
      ::close(listener);
      throw UsageError(std::string("cannot accept a connection: ") + std::strerror(errno));
    }
    // Bound to loopback, so only this machine reaches it; a peer that is not loopback is refused all the same.
    if ((ntohl(peer.sin_addr.s_addr) >> 24) != 127) {
      ::close(connection);
      connection = -1;
    }
  }
  ::close(listener);
  const int code = serve_debug_adapter(connection, connection, token);
  ::close(connection);
  return code;
}

}  // namespace glint
