#include "runtime/reference/gl_functions.h"

#include <cstdio>
#include <stdexcept>

namespace glint {

GlFunctions load_gl_functions(GlProcLoader loader) {
  GlFunctions functions;
#define GLINT_GL_LOAD(type, member, gl_name)                                                        \
  functions.member = reinterpret_cast<type>(loader(gl_name));                                       \
  if (functions.member == nullptr)                                                                  \
    throw std::runtime_error(std::string("the GL implementation lacks ") + gl_name);
  GLINT_GL_FUNCTIONS(GLINT_GL_LOAD)
#undef GLINT_GL_LOAD
  return functions;
}

std::string gl_error_name(GLenum error) {
  switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    default: {
      char text[16];
      std::snprintf(text, sizeof text, "0x%04x", static_cast<unsigned>(error));
      return text;
    }
  }
}

}  // namespace glint
