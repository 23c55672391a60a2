// GLSL ES 1.00 §8.7 Texture Lookup Functions: texture2D, texture2DProj (vec3
// and vec4), texture2DLod, texture2DProjLod, textureCube, textureCubeLod and
// the bias overloads, each one Texture2D or TextureCube op.
#include "frontend/builtins/builtins.h"
#include "interp/texture.h"

namespace glint {

bool lower_texture(Lowerer& lowerer, const BuiltinCall& call, Value& result) {
  bool sampling = call.op > glslang::EOpTextureGuardBegin && call.op < glslang::EOpSparseTextureGuardBegin;
  if (!sampling) return false;
  const bool projective = call.op == glslang::EOpTextureProj || call.op == glslang::EOpTextureProjLod;
  const bool explicit_lod = call.op == glslang::EOpTextureLod || call.op == glslang::EOpTextureProjLod;
  const bool known = call.op == glslang::EOpTexture || projective || explicit_lod;
  if (!known || call.arguments.size() < 2 || !call.arguments[0].type.is_sampler()) {
    std::string name = builtin_name(call.op);
    if (name.empty()) name = "texture lookup";
    lowerer.fail("the texture function '" + name + "' is not part of GLSL ES 1.00", call.node);
  }
  const Value& sampler = call.arguments[0];
  const Value& coordinate = call.arguments[1];
  const bool cube = sampler.type.base == Type::Base::SamplerCube;
  const size_t size = cube ? 3 : 2;

  Value coordinates;
  coordinates.type = vector_type(ScalarKind::Float, static_cast<int>(size));
  if (projective) {
    // §8.7: the Proj forms divide s and t by the last component (q), so a
    // vec4's z is ignored.
    uint32_t q = coordinate.registers.back();
    for (size_t i = 0; i < size; ++i) {
      coordinates.registers.push_back(lowerer.scalar(Op::FloatDivide, ScalarKind::Float, coordinate.registers[i], q));
    }
  } else {
    coordinates.registers.assign(coordinate.registers.begin(), coordinate.registers.begin() + size);
  }
  coordinates = lowerer.contiguous(coordinates);

  int32_t flags = 0;
  uint32_t lod_or_bias = lowerer.float_constant(0.0f);
  if (call.arguments.size() >= 3) {
    lod_or_bias = call.arguments[2].registers[0];
    flags = explicit_lod ? kTextureExplicitLod : kTextureBias;
  }
  result = lowerer.new_value(vector_type(ScalarKind::Float, 4));
  lowerer.emit(cube ? Op::TextureCube : Op::Texture2D, result.registers[0], sampler.registers[0],
               coordinates.registers[0], lod_or_bias, flags);
  return true;
}

}  // namespace glint
