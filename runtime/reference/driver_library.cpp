#include "runtime/reference/driver_library.h"

namespace glint {

void* open_driver_library(std::initializer_list<const char*> files, const std::string& failure) {
  std::string reason;
  for (const char* file : files) {
    if (void* handle = dlopen(file, RTLD_NOW | RTLD_LOCAL)) return handle;
    const char* error = dlerror();
    if (reason.empty() && error != nullptr) reason = error;
  }
  throw std::runtime_error(failure + ": " + (reason.empty() ? "not found" : reason));
}

}  // namespace glint
