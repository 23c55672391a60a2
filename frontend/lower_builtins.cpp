// Dispatch of built-in function calls to the §8 groups in builtins/.
#include "frontend/builtins/builtins.h"

namespace glint {

const char* builtin_name(glslang::TOperator op) {
  switch (op) {
    case glslang::EOpSinh: return "sinh";
    case glslang::EOpCosh: return "cosh";
    case glslang::EOpTanh: return "tanh";
    case glslang::EOpAsinh: return "asinh";
    case glslang::EOpAcosh: return "acosh";
    case glslang::EOpAtanh: return "atanh";
    case glslang::EOpTrunc: return "trunc";
    case glslang::EOpRound: return "round";
    case glslang::EOpRoundEven: return "roundEven";
    case glslang::EOpModf: return "modf";
    case glslang::EOpIsNan: return "isnan";
    case glslang::EOpIsInf: return "isinf";
    case glslang::EOpFloatBitsToInt: return "floatBitsToInt";
    case glslang::EOpIntBitsToFloat: return "intBitsToFloat";
    case glslang::EOpPackSnorm2x16: return "packSnorm2x16";
    case glslang::EOpUnpackSnorm2x16: return "unpackSnorm2x16";
    case glslang::EOpPackUnorm2x16: return "packUnorm2x16";
    case glslang::EOpUnpackUnorm2x16: return "unpackUnorm2x16";
    case glslang::EOpPackHalf2x16: return "packHalf2x16";
    case glslang::EOpUnpackHalf2x16: return "unpackHalf2x16";
    case glslang::EOpMatrixInverse: return "inverse";
    case glslang::EOpDeterminant: return "determinant";
    case glslang::EOpTexture: return "texture2D";
    case glslang::EOpTextureProj: return "texture2DProj";
    case glslang::EOpTextureLod: return "texture2DLod";
    case glslang::EOpTextureProjLod: return "texture2DProjLod";
    case glslang::EOpTextureGrad: return "textureGrad";
    case glslang::EOpTextureFetch: return "texelFetch";
    case glslang::EOpTextureQuerySize: return "textureSize";
    default: return "";
  }
}

Value lower_builtin(Lowerer& lowerer, const BuiltinCall& call) {
  Value result;
  bool known = lower_trigonometry(lowerer, call, result) || lower_exponential(lowerer, call, result) ||
               lower_common(lowerer, call, result) || lower_geometric(lowerer, call, result) ||
               lower_matrix(lowerer, call, result) || lower_relational(lowerer, call, result) ||
               lower_texture(lowerer, call, result);
  if (known) return result;
  std::string name = builtin_name(call.op);
  if (name.empty()) name = "operator #" + std::to_string(static_cast<int>(call.op));
  lowerer.fail("the built-in function '" + name + "' is not supported yet", call.node);
}

}  // namespace glint
