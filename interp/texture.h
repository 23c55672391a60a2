// Textures as the interpreter samples them: mip levels of RGBA float texels
// with GL ES 2.0's wrap modes and filters (§3.7). The runtime fills these in
// from a scene; interp/ knows nothing of images or files.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "interp/executor.h"
#include "interp/program.h"

namespace glint {

enum class TextureWrap : uint8_t { Repeat, ClampToEdge, MirroredRepeat };

enum class TextureFilter : uint8_t {
  Nearest,
  Linear,
  NearestMipmapNearest,
  LinearMipmapNearest,
  NearestMipmapLinear,
  LinearMipmapLinear,
};

bool is_mipmap_filter(TextureFilter filter);

struct Texel {
  float r = 0, g = 0, b = 0, a = 0;
};

// One mip level; row 0 is the row at t = 0 (GL's first row in memory).
struct TextureLevel {
  int width = 0, height = 0;
  std::vector<Texel> texels;  // width * height, row-major
  const Texel& at(int x, int y) const { return texels[static_cast<size_t>(y) * width + x]; }
};

// What one texture unit has bound: a 2D texture (faces[0] only) or a cube
// map (faces in GL's order +X, -X, +Y, -Y, +Z, -Z), each a mip chain.
struct TextureUnit {
  bool cube = false;
  std::array<std::vector<TextureLevel>, 6> faces;
  TextureWrap wrap_s = TextureWrap::ClampToEdge;
  TextureWrap wrap_t = TextureWrap::ClampToEdge;
  TextureFilter min_filter = TextureFilter::LinearMipmapLinear;
  TextureFilter mag_filter = TextureFilter::Linear;

  const std::vector<TextureLevel>& levels() const { return faces[0]; }
  // GL ES 2.0 §3.7.10: an incomplete texture samples as (0, 0, 0, 1).
  bool complete() const;
};

// The full mip chain of `base` by 2×2 box filtering (as glGenerateMipmap
// does on common drivers), down to 1×1.
std::vector<TextureLevel> build_mipmaps(TextureLevel base);

// GL ES 2.0 §3.7.7 and §3.7.8: filters one face at level of detail `lambda`.
Texel sample_face(const TextureUnit& unit, int face, float s, float t, float lambda);
// Samples a 2D texture; an incomplete unit gives (0, 0, 0, 1).
Texel sample_2d(const TextureUnit& unit, float s, float t, float lambda);

// GL ES 2.0 §3.7.5, table 3.21: the face a direction selects and its (s, t).
struct CubeFaceCoordinate {
  int face = 0;  // 0..5 = +X, -X, +Y, -Y, +Z, -Z
  float s = 0, t = 0;
};
CubeFaceCoordinate select_cube_face(float rx, float ry, float rz);
Texel sample_cube(const TextureUnit& unit, float rx, float ry, float rz, float lambda);

// GL ES 2.0 §3.7.7: lambda = log2(rho), rho = max of the lengths of the
// texel-space derivatives along x and along y.
float level_of_detail(float ds_dx, float dt_dx, float ds_dy, float dt_dy);

// Flags in a texture op's imm.
enum TextureOpFlags : int32_t {
  kTextureExplicitLod = 1,  // register c is the lod itself (…Lod functions)
  kTextureBias = 2,         // register c is a bias added to the computed lod
};

// Runs one Texture-group instruction over a batch (used by the executor).
// Lanes whose `active_bits` are 0 keep their values unless `all_active`.
void execute_texture_instruction(Scalar* registers, const uint32_t* active_bits, bool all_active,
                                 const Instruction& instruction, const TextureUnits& units, Stage stage);

}  // namespace glint
