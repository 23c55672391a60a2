// GLSL ES 1.00 §8.7 Texture Lookup Functions. Sampling needs the runtime's
// textures, which glint does not have yet, so every lookup is reported.
#include "frontend/builtins/builtins.h"

namespace glint {

bool lower_texture(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  bool sampling = call.op > glslang::EOpTextureGuardBegin && call.op < glslang::EOpSparseTextureGuardBegin;
  if (!sampling) return false;
  std::string name = builtin_name(call.op);
  if (name.empty()) name = "texture lookup";
  lowerer.fail("the texture function '" + name + "' is not supported yet (glint has no textures so far)", call.node);
}

}  // namespace glint
