// libOSMesa's entry points, opened on first use as every driver library is
// (driver_library.h). Only the OSMesa backends include this, so the rest of
// runtime/reference/ builds without OSMesa's header (GLINT_WITH_OSMESA=OFF).
#pragma once

#include <GL/osmesa.h>

#include "runtime/reference/driver_library.h"

namespace glint {

// The OSMesa entry points glint calls, shared by the image and the float-target drivers.
struct OsmesaLibrary {
  decltype(&::OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
  decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&::OSMesaGetCurrentContext) GetCurrentContext = nullptr;
  decltype(&::OSMesaGetIntegerv) GetIntegerv = nullptr;
  decltype(&::OSMesaGetProcAddress) GetProcAddress = nullptr;
};

// libOSMesa, opened on the first call; throws std::runtime_error when it cannot be loaded.
const OsmesaLibrary& osmesa();
// A GL entry point of the current OSMesa context, for load_gl_functions.
void* osmesa_proc_address(const char* name);

}  // namespace glint
