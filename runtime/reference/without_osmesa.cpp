// The reference drivers of a build without OSMesa (GLINT_WITH_OSMESA=OFF):
// Mesa's llvmpipe is still reachable through EGL, and asking for an OSMesa
// driver says how to get one.
#include <stdexcept>

#include "runtime/reference/probe_draw.h"
#include "runtime/reference/reference_driver.h"

namespace glint {

namespace {

[[noreturn]] void refuse(const std::string& name) {
  throw std::runtime_error("reference driver " + name +
                           " is unavailable: glint was built without OSMesa (GLINT_WITH_OSMESA=OFF); use egl, or "
                           "rebuild with libosmesa6-dev installed");
}

}  // namespace

std::vector<std::string> reference_driver_names() { return {"egl"}; }

std::unique_ptr<ReferenceDriver> make_reference_driver(const std::string& name, const ReferenceDriverOptions& options) {
  if (name == "egl") return make_egl_reference_driver(options);
  refuse(name);
}

std::unique_ptr<FloatReferenceDriver> make_float_reference_driver(const std::string& name,
                                                                  const ReferenceDriverOptions& options) {
  if (name == "egl") return make_egl_float_reference_driver(options);
  refuse(name);
}

}  // namespace glint
