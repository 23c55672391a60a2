// tools/dap/: glint dap, the Debug Adapter Protocol server, as a library:
// the wire format, the adapter that answers requests over a debugging
// Session (tools/debug/), and the transports. May include tools/debug/ and
// what it includes.
//
// The wire format: each message is "Content-Length: N\r\n\r\n" and then N
// bytes of JSON (DAP, "Base protocol").
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace glint {

// What the reader made of the bytes so far.
struct FramedMessage {
  std::string body;   // the JSON text, when the header was good
  std::string error;  // why the header could not be read; the reader has skipped it
  bool ok() const { return error.empty(); }
};

// Cuts a byte stream into messages. Bytes go in as they arrive; a header
// without a usable Content-Length is skipped with an error, so one bad
// message never stops the ones after it.
class MessageReader {
 public:
  void add(const char* bytes, size_t count) { buffer_.append(bytes, count); }
  // The next whole message, or nothing until more bytes arrive.
  std::optional<FramedMessage> next();
  // Bytes held that are not yet a whole message.
  size_t pending() const { return buffer_.size(); }

 private:
  std::string buffer_;
  long long length_ = -1;  // the body's length once its header is read
};

// "Content-Length: N\r\n\r\n" and the body.
std::string frame_message(const std::string& body);

// A message body may be at most this long; a larger Content-Length is refused, not awaited.
constexpr long long kLargestMessage = 64LL << 20;

}  // namespace glint
