#include "tools/dap/protocol.h"

#include <cctype>

namespace glint {

namespace {

// The value of a header line's Content-Length field, or -1 when the line is no such field.
long long content_length(const std::string& line) {
  const std::string field = "content-length:";
  if (line.size() < field.size()) return -1;
  for (size_t i = 0; i < field.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(line[i])) != field[i]) return -1;
  }
  size_t at = field.size();
  while (at < line.size() && line[at] == ' ') ++at;
  if (at == line.size() || line.size() - at > 12) return -2;
  long long value = 0;
  for (; at < line.size(); ++at) {
    if (!std::isdigit(static_cast<unsigned char>(line[at]))) return -2;
    value = value * 10 + (line[at] - '0');
  }
  return value;
}

}  // namespace

std::optional<FramedMessage> MessageReader::next() {
  if (length_ < 0) {
    const size_t end = buffer_.find("\r\n\r\n");
    if (end == std::string::npos) {
      // A header that never ends is not waited for without bound.
      if (buffer_.size() > 4096) {
        buffer_.clear();
        return FramedMessage{"", "a message header of over 4096 bytes without its end (\\r\\n\\r\\n)"};
      }
      return std::nullopt;
    }
    const std::string header = buffer_.substr(0, end);
    buffer_.erase(0, end + 4);
    long long length = -1;
    size_t begin = 0;
    while (begin <= header.size()) {
      size_t stop = header.find("\r\n", begin);
      if (stop == std::string::npos) stop = header.size();
      const long long found = content_length(header.substr(begin, stop - begin));
      if (found == -2) return FramedMessage{"", "the Content-Length header is not a whole number"};
      if (found >= 0) length = found;
      begin = stop + 2;
    }
    if (length < 0) return FramedMessage{"", "a message header without Content-Length"};
    if (length > kLargestMessage) {
      return FramedMessage{"", "a Content-Length of " + std::to_string(length) + " bytes, more than the " +
                                   std::to_string(kLargestMessage) + " a message may have"};
    }
    length_ = length;
  }
  if (buffer_.size() < static_cast<size_t>(length_)) return std::nullopt;
  FramedMessage message;
  message.body = buffer_.substr(0, static_cast<size_t>(length_));
  buffer_.erase(0, static_cast<size_t>(length_));
  length_ = -1;
  return message;
}

std::string frame_message(const std::string& body) {
  return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

}  // namespace glint
