// Driver libraries (libOSMesa, libEGL) are opened with dlopen on first use
// rather than linked: they pull in LLVM, whose dynamic relocations would
// cost every glint process hundreds of milliseconds at start even when no
// driver is used. Each is opened once per process and never closed, as
// Mesa keeps per-process state.
#pragma once

#include <dlfcn.h>

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace glint {

// Opens the first of `files` that loads; throws std::runtime_error
// "<failure>: <dlerror's reason>" when none does.
void* open_driver_library(std::initializer_list<const char*> files, const std::string& failure);

// Looks `name` up in `handle`; throws std::runtime_error "<library> lacks <name>".
template <typename Function>
void resolve_driver_symbol(void* handle, const std::string& library, const char* name, Function& function) {
  function = reinterpret_cast<Function>(dlsym(handle, name));
  if (function == nullptr) throw std::runtime_error(library + " lacks " + name);
}

}  // namespace glint
