// The prelude three.js r92 (WebGL 1) gives a ShaderMaterial. The names,
// macros and function bodies mean what r92's WebGLProgram prefix and its
// tonemapping_pars / encodings_pars chunks mean; the text is glint's own.
#include "frontend/prelude.h"

#include <string>

namespace glint {

namespace {

// Both stages start alike: r92 forces highp for a ShaderMaterial.
std::string common_head(const MaterialOptions& options, Stage stage) {
  std::string text;
  text += "precision highp float;\n";
  text += "precision highp int;\n";
  text += "#define SHADER_NAME ShaderMaterial\n";
  if (stage == Stage::Vertex) {
    text += "#define VERTEX_TEXTURES\n";
  }
  text += "#define GAMMA_FACTOR 2\n";
  if (stage == Stage::Vertex) {
    text += "#define MAX_BONES 0\n";
  }
  if (options.vertex_colors) {
    text += "#define USE_COLOR\n";
  }
  if (stage == Stage::Vertex) {
    // r92 defines BONE_TEXTURE whenever the renderer supports float vertex textures.
    text += "#define BONE_TEXTURE\n";
  }
  return text;
}

const char* const kVertexDeclarations = R"glsl(uniform mat4 modelMatrix;
uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat4 viewMatrix;
uniform mat3 normalMatrix;
uniform vec3 cameraPosition;
attribute vec3 position;
attribute vec3 normal;
attribute vec2 uv;
#ifdef USE_COLOR
attribute vec3 color;
#endif
#ifdef USE_MORPHTARGETS
attribute vec3 morphTarget0;
attribute vec3 morphTarget1;
attribute vec3 morphTarget2;
attribute vec3 morphTarget3;
#ifdef USE_MORPHNORMALS
attribute vec3 morphNormal0;
attribute vec3 morphNormal1;
attribute vec3 morphNormal2;
attribute vec3 morphNormal3;
#else
attribute vec3 morphTarget4;
attribute vec3 morphTarget5;
attribute vec3 morphTarget6;
attribute vec3 morphTarget7;
#endif
#endif
#ifdef USE_SKINNING
attribute vec4 skinIndex;
attribute vec4 skinWeight;
#endif
)glsl";

// The renderer's default toneMapping is LinearToneMapping, so r92 defines
// TONE_MAPPING and maps toneMapping() to the linear operator.
const char* const kFragmentToneMapping = R"glsl(uniform mat4 viewMatrix;
uniform vec3 cameraPosition;
#define TONE_MAPPING
#ifndef saturate
#define saturate(a) clamp(a, 0.0, 1.0)
#endif
uniform float toneMappingExposure;
uniform float toneMappingWhitePoint;
vec3 LinearToneMapping(vec3 color) {
  return toneMappingExposure * color;
}
vec3 ReinhardToneMapping(vec3 color) {
  vec3 exposed = color * toneMappingExposure;
  return saturate(exposed / (vec3(1.0) + exposed));
}
// John Hable's filmic curve with A=0.15, B=0.50, C=0.10, D=0.20, E=0.02, F=0.30.
#define Uncharted2Helper(x) max(((x * (0.15 * x + 0.10 * 0.50) + 0.20 * 0.02) / (x * (0.15 * x + 0.50) + 0.20 * 0.30)) - 0.02 / 0.30, vec3(0.0))
vec3 Uncharted2ToneMapping(vec3 color) {
  vec3 exposed = color * toneMappingExposure;
  return saturate(Uncharted2Helper(exposed) / Uncharted2Helper(vec3(toneMappingWhitePoint)));
}
vec3 OptimizedCineonToneMapping(vec3 color) {
  vec3 exposed = max(vec3(0.0), color * toneMappingExposure - 0.004);
  return pow((exposed * (6.2 * exposed + 0.5)) / (exposed * (6.2 * exposed + 1.7) + 0.06), vec3(2.2));
}
vec3 toneMapping(vec3 color) { return LinearToneMapping(color); }
)glsl";

const char* const kFragmentEncodings = R"glsl(vec4 LinearToLinear(in vec4 value) {
  return value;
}
vec4 GammaToLinear(in vec4 value, in float gammaFactor) {
  return vec4(pow(value.xyz, vec3(gammaFactor)), value.w);
}
vec4 LinearToGamma(in vec4 value, in float gammaFactor) {
  return vec4(pow(value.xyz, vec3(1.0 / gammaFactor)), value.w);
}
vec4 sRGBToLinear(in vec4 value) {
  vec3 curved = pow(value.rgb * 0.9478672986 + vec3(0.0521327014), vec3(2.4));
  vec3 straight = value.rgb * 0.0773993808;
  return vec4(mix(curved, straight, vec3(lessThanEqual(value.rgb, vec3(0.04045)))), value.w);
}
vec4 LinearTosRGB(in vec4 value) {
  vec3 curved = pow(value.rgb, vec3(0.41666)) * 1.055 - vec3(0.055);
  vec3 straight = value.rgb * 12.92;
  return vec4(mix(curved, straight, vec3(lessThanEqual(value.rgb, vec3(0.0031308)))), value.w);
}
vec4 RGBEToLinear(in vec4 value) {
  return vec4(value.rgb * exp2(value.a * 255.0 - 128.0), 1.0);
}
vec4 LinearToRGBE(in vec4 value) {
  float largest = max(max(value.r, value.g), value.b);
  float exponent = clamp(ceil(log2(largest)), -128.0, 127.0);
  return vec4(value.rgb / exp2(exponent), (exponent + 128.0) / 255.0);
}
vec4 RGBMToLinear(in vec4 value, in float maxRange) {
  return vec4(value.xyz * value.w * maxRange, 1.0);
}
vec4 LinearToRGBM(in vec4 value, in float maxRange) {
  float largest = max(value.x, max(value.g, value.b));
  float multiplier = clamp(largest / maxRange, 0.0, 1.0);
  multiplier = ceil(multiplier * 255.0) / 255.0;
  return vec4(value.rgb / (multiplier * maxRange), multiplier);
}
vec4 RGBDToLinear(in vec4 value, in float maxRange) {
  return vec4(value.rgb * ((maxRange / 255.0) / value.a), 1.0);
}
vec4 LinearToRGBD(in vec4 value, in float maxRange) {
  float largest = max(value.x, max(value.g, value.b));
  float divisor = max(maxRange / largest, 1.0);
  divisor = min(floor(divisor) / 255.0, 1.0);
  return vec4(value.rgb * (divisor * (255.0 / maxRange)), divisor);
}
const mat3 cLogLuvM = mat3(0.2209, 0.3390, 0.4184, 0.1138, 0.6780, 0.7319, 0.0102, 0.1130, 0.2969);
vec4 LinearToLogLuv(in vec4 value) {
  vec3 xp_y_xyzp = max(value.rgb * cLogLuvM, vec3(1e-6, 1e-6, 1e-6));
  vec4 result;
  result.xy = xp_y_xyzp.xy / xp_y_xyzp.z;
  float log_luminance = 2.0 * log2(xp_y_xyzp.y) + 127.0;
  result.w = fract(log_luminance);
  result.z = (log_luminance - floor(result.w * 255.0) / 255.0) / 255.0;
  return result;
}
const mat3 cLogLuvInverseM = mat3(6.0014, -2.7008, -1.7996, -1.3320, 3.1029, -5.7721, 0.3008, -1.0882, 5.6268);
vec4 LogLuvToLinear(in vec4 value) {
  float log_luminance = value.z * 255.0 + value.w;
  vec3 xp_y_xyzp;
  xp_y_xyzp.y = exp2((log_luminance - 127.0) / 2.0);
  xp_y_xyzp.z = xp_y_xyzp.y / value.y;
  xp_y_xyzp.x = value.x * xp_y_xyzp.z;
  vec3 rgb = xp_y_xyzp.rgb * cLogLuvInverseM;
  return vec4(max(rgb, 0.0), 1.0);
}
vec4 mapTexelToLinear(vec4 value) { return LinearToLinear(value); }
vec4 envMapTexelToLinear(vec4 value) { return LinearToLinear(value); }
vec4 emissiveMapTexelToLinear(vec4 value) { return LinearToLinear(value); }
vec4 linearToOutputTexel(vec4 value) { return LinearToLinear(value); }
)glsl";

}  // namespace

std::string prelude_text(Stage stage, const MaterialOptions& options) {
  if (options.raw) {
    return "";
  }
  std::string text = common_head(options, stage);
  if (stage == Stage::Vertex) {
    text += kVertexDeclarations;
  } else {
    text += kFragmentToneMapping;
    text += kFragmentEncodings;
  }
  // The text ends with a newline, so the student's first line starts a line of its own.
  return text;
}

}  // namespace glint
