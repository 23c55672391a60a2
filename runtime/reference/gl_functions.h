// The GL entry points the reference drivers call, loaded through the
// backend's GetProcAddress rather than linked, so an OSMesa backend and a
// later EGL one (with libGL's own symbols) never bind to each other's copy.
#pragma once

#include <string>

#include <GL/gl.h>
#include <GL/glext.h>

namespace glint {

// X(type, member name, GL name). GL 1.0/1.1 functions have no PFN typedef,
// so their type comes from gl.h's own declaration.
#define GLINT_GL_FUNCTIONS(X)                                                        \
  X(decltype(&::glClear), Clear, "glClear")                                          \
  X(decltype(&::glClearColor), ClearColor, "glClearColor")                           \
  X(decltype(&::glClearDepth), ClearDepth, "glClearDepth")                           \
  X(decltype(&::glClearStencil), ClearStencil, "glClearStencil")                     \
  X(decltype(&::glViewport), Viewport, "glViewport")                                 \
  X(decltype(&::glEnable), Enable, "glEnable")                                       \
  X(decltype(&::glDisable), Disable, "glDisable")                                    \
  X(decltype(&::glCullFace), CullFace, "glCullFace")                                 \
  X(decltype(&::glFrontFace), FrontFace, "glFrontFace")                              \
  X(decltype(&::glDepthFunc), DepthFunc, "glDepthFunc")                              \
  X(decltype(&::glDepthMask), DepthMask, "glDepthMask")                              \
  X(decltype(&::glColorMask), ColorMask, "glColorMask")                              \
  X(decltype(&::glStencilFunc), StencilFunc, "glStencilFunc")                        \
  X(decltype(&::glStencilOp), StencilOp, "glStencilOp")                              \
  X(decltype(&::glStencilMask), StencilMask, "glStencilMask")                        \
  X(decltype(&::glReadPixels), ReadPixels, "glReadPixels")                           \
  X(decltype(&::glPixelStorei), PixelStorei, "glPixelStorei")                        \
  X(decltype(&::glFinish), Finish, "glFinish")                                       \
  X(decltype(&::glGetError), GetError, "glGetError")                                 \
  X(decltype(&::glGetString), GetString, "glGetString")                              \
  X(decltype(&::glGetIntegerv), GetIntegerv, "glGetIntegerv")                        \
  X(decltype(&::glDrawArrays), DrawArrays, "glDrawArrays")                           \
  X(decltype(&::glDrawElements), DrawElements, "glDrawElements")                     \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation, "glBlendEquation")                        \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate, "glBlendFuncSeparate")            \
  X(PFNGLGENBUFFERSPROC, GenBuffers, "glGenBuffers")                                 \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers, "glDeleteBuffers")                        \
  X(PFNGLBINDBUFFERPROC, BindBuffer, "glBindBuffer")                                 \
  X(PFNGLBUFFERDATAPROC, BufferData, "glBufferData")                                 \
  X(PFNGLGETBUFFERSUBDATAPROC, GetBufferSubData, "glGetBufferSubData")               \
  X(PFNGLGENQUERIESPROC, GenQueries, "glGenQueries")                                 \
  X(PFNGLDELETEQUERIESPROC, DeleteQueries, "glDeleteQueries")                        \
  X(PFNGLBEGINQUERYPROC, BeginQuery, "glBeginQuery")                                 \
  X(PFNGLENDQUERYPROC, EndQuery, "glEndQuery")                                       \
  X(PFNGLGETQUERYOBJECTUIVPROC, GetQueryObjectuiv, "glGetQueryObjectuiv")            \
  X(PFNGLCREATESHADERPROC, CreateShader, "glCreateShader")                           \
  X(PFNGLSHADERSOURCEPROC, ShaderSource, "glShaderSource")                           \
  X(PFNGLCOMPILESHADERPROC, CompileShader, "glCompileShader")                        \
  X(PFNGLGETSHADERIVPROC, GetShaderiv, "glGetShaderiv")                              \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog, "glGetShaderInfoLog")               \
  X(PFNGLDELETESHADERPROC, DeleteShader, "glDeleteShader")                           \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram, "glCreateProgram")                        \
  X(PFNGLATTACHSHADERPROC, AttachShader, "glAttachShader")                           \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation, "glBindAttribLocation")         \
  X(PFNGLLINKPROGRAMPROC, LinkProgram, "glLinkProgram")                              \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv, "glGetProgramiv")                           \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog, "glGetProgramInfoLog")            \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram, "glDeleteProgram")                        \
  X(PFNGLUSEPROGRAMPROC, UseProgram, "glUseProgram")                                 \
  X(PFNGLGETACTIVEATTRIBPROC, GetActiveAttrib, "glGetActiveAttrib")                  \
  X(PFNGLGETATTRIBLOCATIONPROC, GetAttribLocation, "glGetAttribLocation")            \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation, "glGetUniformLocation")         \
  X(PFNGLUNIFORM1FVPROC, Uniform1fv, "glUniform1fv")                                 \
  X(PFNGLUNIFORM2FVPROC, Uniform2fv, "glUniform2fv")                                 \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv, "glUniform3fv")                                 \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv, "glUniform4fv")                                 \
  X(PFNGLUNIFORM1IVPROC, Uniform1iv, "glUniform1iv")                                 \
  X(PFNGLUNIFORM2IVPROC, Uniform2iv, "glUniform2iv")                                 \
  X(PFNGLUNIFORM3IVPROC, Uniform3iv, "glUniform3iv")                                 \
  X(PFNGLUNIFORM4IVPROC, Uniform4iv, "glUniform4iv")                                 \
  X(PFNGLUNIFORMMATRIX2FVPROC, UniformMatrix2fv, "glUniformMatrix2fv")               \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv, "glUniformMatrix3fv")               \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv, "glUniformMatrix4fv")               \
  X(PFNGLUNIFORMMATRIX2X3FVPROC, UniformMatrix2x3fv, "glUniformMatrix2x3fv")         \
  X(PFNGLUNIFORMMATRIX2X4FVPROC, UniformMatrix2x4fv, "glUniformMatrix2x4fv")         \
  X(PFNGLUNIFORMMATRIX3X2FVPROC, UniformMatrix3x2fv, "glUniformMatrix3x2fv")         \
  X(PFNGLUNIFORMMATRIX3X4FVPROC, UniformMatrix3x4fv, "glUniformMatrix3x4fv")         \
  X(PFNGLUNIFORMMATRIX4X2FVPROC, UniformMatrix4x2fv, "glUniformMatrix4x2fv")         \
  X(PFNGLUNIFORMMATRIX4X3FVPROC, UniformMatrix4x3fv, "glUniformMatrix4x3fv")         \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray, "glEnableVertexAttribArray")    \
  X(PFNGLDISABLEVERTEXATTRIBARRAYPROC, DisableVertexAttribArray, "glDisableVertexAttribArray") \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer, "glVertexAttribPointer")                \
  X(PFNGLVERTEXATTRIB4FPROC, VertexAttrib4f, "glVertexAttrib4f")                               \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays, "glGenVertexArrays")                            \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray, "glBindVertexArray")                            \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays, "glDeleteVertexArrays")                   \
  X(PFNGLTRANSFORMFEEDBACKVARYINGSPROC, TransformFeedbackVaryings, "glTransformFeedbackVaryings") \
  X(PFNGLGETTRANSFORMFEEDBACKVARYINGPROC, GetTransformFeedbackVarying, "glGetTransformFeedbackVarying") \
  X(PFNGLBEGINTRANSFORMFEEDBACKPROC, BeginTransformFeedback, "glBeginTransformFeedback")       \
  X(PFNGLENDTRANSFORMFEEDBACKPROC, EndTransformFeedback, "glEndTransformFeedback")             \
  X(PFNGLBINDBUFFERBASEPROC, BindBufferBase, "glBindBufferBase")

struct GlFunctions {
#define GLINT_GL_MEMBER(type, member, gl_name) type member = nullptr;
  GLINT_GL_FUNCTIONS(GLINT_GL_MEMBER)
#undef GLINT_GL_MEMBER
};

// Returns a GL function's address by name, or null; e.g. OSMesaGetProcAddress.
using GlProcLoader = void* (*)(const char* name);

// Loads every entry point; throws std::runtime_error naming the first one
// the implementation lacks (e.g. transform feedback on a GL 2.1 driver).
GlFunctions load_gl_functions(GlProcLoader loader);

// "GL_INVALID_OPERATION" for 0x0502, or the number in hex.
std::string gl_error_name(GLenum error);

}  // namespace glint
