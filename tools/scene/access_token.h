// The tokens glint's servers ask for (glint view's page, glint dap's port):
// made from the system's random source and compared in constant time, so
// another user of this machine can neither guess one nor time its bytes.
#pragma once

#include <string>

namespace glint {

// 32 hexadecimal digits from the system's random source. Throws
// std::runtime_error when there is none.
std::string random_token();

// Compares in time that does not depend on where the texts differ.
bool same_token(const std::string& given, const std::string& token);

}  // namespace glint
