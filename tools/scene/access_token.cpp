#include "tools/scene/access_token.h"

#include <fstream>
#include <stdexcept>

namespace glint {

std::string random_token() {
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof bytes)) {
    throw std::runtime_error("cannot read /dev/urandom for the access token");
  }
  static const char* const digits = "0123456789abcdef";
  std::string token;
  for (unsigned char byte : bytes) {
    token += digits[byte >> 4];
    token += digits[byte & 15];
  }
  return token;
}

bool same_token(const std::string& given, const std::string& token) {
  unsigned difference = given.size() == token.size() ? 0u : 1u;
  for (size_t i = 0; i < token.size(); ++i) {
    const char a = i < given.size() ? given[i] : '\0';
    difference |= static_cast<unsigned char>(a ^ token[i]);
  }
  return difference == 0 && !token.empty();
}

}  // namespace glint
