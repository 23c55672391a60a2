#include "tools/view/access.h"

#include <cctype>
#include <fstream>
#include <stdexcept>

#include "tools/scene/lowercase.h"

namespace glint::view {

namespace {

std::string trimmed(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

bool all_of(const std::string& text, const char* allowed) {
  return !text.empty() && text.find_first_not_of(allowed) == std::string::npos;
}

bool is_ipv4(const std::string& text) {
  int parts = 0;
  size_t start = 0;
  while (true) {
    const size_t dot = text.find('.', start);
    const std::string part = text.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!all_of(part, "0123456789") || part.size() > 3 || std::stoi(part) > 255) return false;
    ++parts;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts == 4;
}

bool is_bracketed_ipv6(const std::string& text) {
  return text.size() > 2 && text.front() == '[' && text.back() == ']' &&
         all_of(text.substr(1, text.size() - 2), "0123456789abcdef:.");
}

// Splits "name:port" or "[v6]:port"; false when the port is not a number.
bool split_host(const std::string& header, std::string& name) {
  const std::string host = ascii_lowercase(trimmed(header));
  size_t colon = std::string::npos;
  if (!host.empty() && host.front() == '[') {
    const size_t close = host.find(']');
    if (close == std::string::npos) return false;
    if (close + 1 < host.size()) {
      if (host[close + 1] != ':') return false;
      colon = close + 1;
    }
  } else {
    colon = host.find(':');
  }
  name = host.substr(0, colon);
  if (colon != std::string::npos && !all_of(host.substr(colon + 1), "0123456789")) return false;
  return !name.empty();
}

}  // namespace

std::string cookie_value(const std::string& cookie_header, const std::string& name) {
  size_t start = 0;
  while (start <= cookie_header.size()) {
    const size_t end = cookie_header.find(';', start);
    const std::string pair = trimmed(cookie_header.substr(start, end == std::string::npos ? std::string::npos : end - start));
    const size_t equals = pair.find('=');
    if (equals != std::string::npos && pair.substr(0, equals) == name) return pair.substr(equals + 1);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

std::string bearer_token(const std::string& authorization_header) {
  const std::string value = trimmed(authorization_header);
  if (value.size() < 7 || ascii_lowercase(value.substr(0, 7)) != "bearer ") return "";
  return trimmed(value.substr(7));
}

std::string token_cookie(const std::string& token) {
  return std::string(kTokenCookie) + "=" + token + "; Path=/; HttpOnly; SameSite=Strict";
}

bool allowed_host(const std::string& host_header, bool any_address, const std::string& bound_host) {
  std::string name;
  if (!split_host(host_header, name)) return false;
  if (name == "localhost" || name == "127.0.0.1" || name == "[::1]") return true;
  if (!any_address) return false;
  return is_ipv4(name) || is_bracketed_ipv6(name) || name == ascii_lowercase(bound_host);
}

bool allowed_origin(const std::string& origin_header, bool any_address, const std::string& bound_host) {
  if (origin_header.empty()) return true;
  const std::string origin = ascii_lowercase(trimmed(origin_header));
  const std::string scheme = "http://";
  if (origin.compare(0, scheme.size(), scheme) != 0) return false;
  const std::string host = origin.substr(scheme.size());
  if (host.find('/') != std::string::npos) return false;
  return allowed_host(host, any_address, bound_host);
}

bool is_loopback(const std::string& host) {
  const std::string name = ascii_lowercase(host);
  return name == "localhost" || name == "::1" || name.compare(0, 4, "127.") == 0;
}

}  // namespace glint::view
