// The transports of glint dap: standard input and output, or one
// connection on a loopback port. Both frame messages (protocol.h) and hand
// them to a DebugAdapter until the client disconnects or the stream ends.
#pragma once

#include <functional>
#include <string>

namespace glint {

// Serves one client reading `input` and writing `output`; with a
// `required_token`, only a launch that gives it opens a session. Returns 0
// when the client disconnected or closed its end, 2 when the stream failed.
int serve_debug_adapter(int input, int output, const std::string& required_token = "");

// Listens on 127.0.0.1 only, at `port` or, for 0, a free one; tells
// `listening` the port and the token a launch must give (anyone on this
// machine can connect), accepts one connection and serves it. Throws
// UsageError when the port cannot be had.
int serve_debug_adapter_on_port(int port, const std::function<void(int port, const std::string& token)>& listening);

}  // namespace glint
