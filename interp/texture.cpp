// Texture sampling per GL ES 2.0 §3.7: wrap modes, nearest and linear
// filtering, mipmap selection by level of detail, cube face selection.
#include "interp/texture.h"

#include <algorithm>
#include <cmath>

namespace glint {

namespace {

bool is_power_of_two(int size) { return size > 0 && (size & (size - 1)) == 0; }

// A texel-space coordinate far outside any texture still converts to int safely.
int floor_to_int(float value) {
  if (!(value == value)) return 0;  // NaN
  return static_cast<int>(std::floor(std::clamp(value, -1.0e8f, 1.0e8f)));
}

// GL ES 2.0 §3.7.6: MIRRORED_REPEAT reflects the coordinate in every odd unit interval.
float mirror(float s) {
  const float whole = std::floor(s);
  const float fraction = s - whole;
  return std::fmod(whole, 2.0f) == 0.0f ? fraction : 1.0f - fraction;
}

int wrap_index(int i, int size, TextureWrap wrap) {
  if (wrap == TextureWrap::Repeat) return ((i % size) + size) % size;
  return std::clamp(i, 0, size - 1);  // clamp to edge, and mirrored after mirror()
}

Texel mix_texels(const Texel& x, const Texel& y, float weight) {
  return {x.r + (y.r - x.r) * weight, x.g + (y.g - x.g) * weight, x.b + (y.b - x.b) * weight,
          x.a + (y.a - x.a) * weight};
}

Texel filter_level(const TextureLevel& level, TextureWrap wrap_s, TextureWrap wrap_t, float s, float t,
                   bool linear) {
  if (wrap_s == TextureWrap::MirroredRepeat) s = mirror(s);
  if (wrap_t == TextureWrap::MirroredRepeat) t = mirror(t);
  const float u = s * static_cast<float>(level.width);
  const float v = t * static_cast<float>(level.height);
  if (!linear) {
    return level.at(wrap_index(floor_to_int(u), level.width, wrap_s), wrap_index(floor_to_int(v), level.height, wrap_t));
  }
  // §3.7.7: LINEAR weighs the 2×2 texels around (u - 1/2, v - 1/2).
  const float u0 = u - 0.5f, v0 = v - 0.5f;
  const int i0 = floor_to_int(u0), j0 = floor_to_int(v0);
  const float alpha = u0 - std::floor(u0), beta = v0 - std::floor(v0);
  const int x0 = wrap_index(i0, level.width, wrap_s), x1 = wrap_index(i0 + 1, level.width, wrap_s);
  const int y0 = wrap_index(j0, level.height, wrap_t), y1 = wrap_index(j0 + 1, level.height, wrap_t);
  const Texel bottom = mix_texels(level.at(x0, y0), level.at(x1, y0), alpha);
  const Texel top = mix_texels(level.at(x0, y1), level.at(x1, y1), alpha);
  return mix_texels(bottom, top, beta);
}

Texel opaque_black() { return {0.0f, 0.0f, 0.0f, 1.0f}; }

}  // namespace

bool is_mipmap_filter(TextureFilter filter) {
  return filter != TextureFilter::Nearest && filter != TextureFilter::Linear;
}

bool TextureUnit::complete() const {
  const int face_count = cube ? 6 : 1;
  const std::vector<TextureLevel>& first = faces[0];
  if (first.empty() || first[0].width <= 0 || first[0].height <= 0) return false;
  if (cube && first[0].width != first[0].height) return false;
  for (int face = 0; face < face_count; ++face) {
    const std::vector<TextureLevel>& levels = faces[face];
    if (levels.empty() || levels[0].width != first[0].width || levels[0].height != first[0].height) return false;
    for (const TextureLevel& level : levels) {
      if (level.texels.size() != static_cast<size_t>(level.width) * level.height) return false;
    }
  }
  // GL ES 2.0 §3.8.2: a non-power-of-two texture needs CLAMP_TO_EDGE and no mipmaps.
  const bool power_of_two = is_power_of_two(first[0].width) && is_power_of_two(first[0].height);
  if (!power_of_two && (is_mipmap_filter(min_filter) || wrap_s != TextureWrap::ClampToEdge ||
                        wrap_t != TextureWrap::ClampToEdge)) {
    return false;
  }
  if (is_mipmap_filter(min_filter)) {
    // §3.7.10: every level down to 1×1 must be there, each half the last.
    for (int face = 0; face < face_count; ++face) {
      const std::vector<TextureLevel>& levels = faces[face];
      for (size_t i = 1; i < levels.size(); ++i) {
        if (levels[i].width != std::max(1, levels[i - 1].width / 2) ||
            levels[i].height != std::max(1, levels[i - 1].height / 2)) {
          return false;
        }
      }
      if (levels.back().width != 1 || levels.back().height != 1) return false;
    }
  }
  return true;
}

std::vector<TextureLevel> build_mipmaps(TextureLevel base) {
  std::vector<TextureLevel> levels;
  levels.push_back(std::move(base));
  while (levels.back().width > 1 || levels.back().height > 1) {
    const TextureLevel& above = levels.back();
    TextureLevel next;
    next.width = std::max(1, above.width / 2);
    next.height = std::max(1, above.height / 2);
    next.texels.resize(static_cast<size_t>(next.width) * next.height);
    for (int y = 0; y < next.height; ++y) {
      for (int x = 0; x < next.width; ++x) {
        const int x0 = std::min(2 * x, above.width - 1), x1 = std::min(2 * x + 1, above.width - 1);
        const int y0 = std::min(2 * y, above.height - 1), y1 = std::min(2 * y + 1, above.height - 1);
        const Texel& a = above.at(x0, y0);
        const Texel& b = above.at(x1, y0);
        const Texel& c = above.at(x0, y1);
        const Texel& d = above.at(x1, y1);
        next.texels[static_cast<size_t>(y) * next.width + x] = {(a.r + b.r + c.r + d.r) * 0.25f,
                                                                (a.g + b.g + c.g + d.g) * 0.25f,
                                                                (a.b + b.b + c.b + d.b) * 0.25f,
                                                                (a.a + b.a + c.a + d.a) * 0.25f};
      }
    }
    levels.push_back(std::move(next));
  }
  return levels;
}

Texel sample_face(const TextureUnit& unit, int face, float s, float t, float lambda) {
  const std::vector<TextureLevel>& levels = unit.faces[face];
  const TextureFilter min_filter = unit.min_filter;
  // §3.7.8: the switch-over point c is 0.5 when magnification is LINEAR and
  // minification is NEAREST_MIPMAP_*, else 0, so that the two filters agree there.
  const bool nearest_mipmap =
      min_filter == TextureFilter::NearestMipmapNearest || min_filter == TextureFilter::NearestMipmapLinear;
  const float switch_over = unit.mag_filter == TextureFilter::Linear && nearest_mipmap ? 0.5f : 0.0f;
  if (!(lambda > switch_over)) {  // also NaN: magnify
    return filter_level(levels[0], unit.wrap_s, unit.wrap_t, s, t, unit.mag_filter == TextureFilter::Linear);
  }
  const int last = static_cast<int>(levels.size()) - 1;
  switch (min_filter) {
    case TextureFilter::Nearest:
    case TextureFilter::Linear:
      return filter_level(levels[0], unit.wrap_s, unit.wrap_t, s, t, min_filter == TextureFilter::Linear);
    case TextureFilter::NearestMipmapNearest:
    case TextureFilter::LinearMipmapNearest: {
      // §3.7.7: d = ceil(lambda + 1/2) - 1 past 1/2, clamped to the last level.
      const int level = lambda <= 0.5f ? 0 : std::min(last, floor_to_int(std::ceil(lambda + 0.5f)) - 1);
      return filter_level(levels[level], unit.wrap_s, unit.wrap_t, s, t,
                          min_filter == TextureFilter::LinearMipmapNearest);
    }
    case TextureFilter::NearestMipmapLinear:
    case TextureFilter::LinearMipmapLinear: {
      const bool linear = min_filter == TextureFilter::LinearMipmapLinear;
      const int lower = std::min(last, floor_to_int(lambda));
      const int upper = std::min(last, lower + 1);
      const Texel first = filter_level(levels[lower], unit.wrap_s, unit.wrap_t, s, t, linear);
      if (upper == lower) return first;
      const Texel second = filter_level(levels[upper], unit.wrap_s, unit.wrap_t, s, t, linear);
      return mix_texels(first, second, lambda - std::floor(lambda));
    }
  }
  return opaque_black();
}

Texel sample_2d(const TextureUnit& unit, float s, float t, float lambda) {
  if (unit.cube || !unit.complete()) return opaque_black();
  return sample_face(unit, 0, s, t, lambda);
}

CubeFaceCoordinate select_cube_face(float rx, float ry, float rz) {
  const float ax = std::fabs(rx), ay = std::fabs(ry), az = std::fabs(rz);
  CubeFaceCoordinate result;
  float sc = 0, tc = 0, ma = 0;
  // Table 3.21; ties go to x, then y, as Mesa breaks them.
  if (ax >= ay && ax >= az) {
    result.face = rx >= 0 ? 0 : 1;
    sc = rx >= 0 ? -rz : rz;
    tc = -ry;
    ma = ax;
  } else if (ay >= az) {
    result.face = ry >= 0 ? 2 : 3;
    sc = rx;
    tc = ry >= 0 ? rz : -rz;
    ma = ay;
  } else {
    result.face = rz >= 0 ? 4 : 5;
    sc = rz >= 0 ? rx : -rx;
    tc = -ry;
    ma = az;
  }
  if (ma == 0.0f) return result;  // the zero vector: undefined, glint picks +X at (0, 0)
  result.s = (sc / ma + 1.0f) * 0.5f;
  result.t = (tc / ma + 1.0f) * 0.5f;
  return result;
}

Texel sample_cube(const TextureUnit& unit, float rx, float ry, float rz, float lambda) {
  if (!unit.cube || !unit.complete()) return opaque_black();
  const CubeFaceCoordinate coordinate = select_cube_face(rx, ry, rz);
  return sample_face(unit, coordinate.face, coordinate.s, coordinate.t, lambda);
}

float level_of_detail(float ds_dx, float dt_dx, float ds_dy, float dt_dy) {
  const float along_x = std::sqrt(ds_dx * ds_dx + dt_dx * dt_dx);
  const float along_y = std::sqrt(ds_dy * ds_dy + dt_dy * dt_dy);
  return std::log2(std::max(along_x, along_y));
}

namespace {

// The (s, t) of `direction` projected onto `face`, for derivatives across a quad.
void project_onto_face(int face, float rx, float ry, float rz, float& s, float& t) {
  float sc = 0, tc = 0, ma = 0;
  switch (face) {
    case 0: sc = -rz, tc = -ry, ma = rx; break;
    case 1: sc = rz, tc = -ry, ma = -rx; break;
    case 2: sc = rx, tc = rz, ma = ry; break;
    case 3: sc = rx, tc = -rz, ma = -ry; break;
    case 4: sc = rx, tc = -ry, ma = rz; break;
    default: sc = -rx, tc = -ry, ma = -rz; break;
  }
  if (ma == 0.0f) ma = 1.0f;
  s = (sc / std::fabs(ma) + 1.0f) * 0.5f;
  t = (tc / std::fabs(ma) + 1.0f) * 0.5f;
}

}  // namespace

void execute_texture_instruction(Scalar* registers, const uint32_t* active_bits, bool all_active,
                                 const Instruction& instruction, const TextureUnits& units, Stage stage) {
  auto lanes = [&](uint32_t reg) { return registers + static_cast<size_t>(reg) * kBatchLanes; };
  const bool cube = instruction.op == Op::TextureCube;
  const Scalar* sampler = lanes(instruction.a);
  const Scalar* coordinate[3] = {lanes(instruction.b), lanes(instruction.b + 1),
                                 cube ? lanes(instruction.b + 2) : nullptr};
  const Scalar* lod_or_bias = lanes(instruction.c);
  const bool explicit_lod = (instruction.imm & kTextureExplicitLod) != 0;
  // The level of detail comes from the 2×2 quad's differences only in
  // fragment shaders; elsewhere it is 0 (GLSL ES 1.00 §8.7) unless given.
  const bool from_derivatives = !explicit_lod && stage == Stage::Fragment;

  alignas(64) float result[4][kBatchLanes];
  for (int quad = 0; quad < kBatchLanes; quad += 4) {
    const int first_unit = sampler[quad].i;
    const TextureUnit* unit =
        first_unit >= 0 && static_cast<size_t>(first_unit) < units.size() ? units[first_unit].get() : nullptr;
    float quad_lambda = 0.0f;
    if (from_derivatives && unit != nullptr && unit->complete()) {
      // One lambda per quad, from its top row and left column, as GPUs do.
      float s[4], t[4];
      const TextureLevel& base = unit->levels()[0];
      for (int lane = 0; lane < 4; ++lane) {
        if (cube) {
          const int face = select_cube_face(coordinate[0][quad].f, coordinate[1][quad].f, coordinate[2][quad].f).face;
          project_onto_face(face, coordinate[0][quad + lane].f, coordinate[1][quad + lane].f,
                            coordinate[2][quad + lane].f, s[lane], t[lane]);
        } else {
          s[lane] = coordinate[0][quad + lane].f;
          t[lane] = coordinate[1][quad + lane].f;
        }
        s[lane] *= static_cast<float>(base.width);
        t[lane] *= static_cast<float>(base.height);
      }
      quad_lambda = level_of_detail(s[1] - s[0], t[1] - t[0], s[2] - s[0], t[2] - t[0]);
    }
    for (int lane = quad; lane < quad + 4; ++lane) {
      const int index = sampler[lane].i;
      const TextureUnit* lane_unit =
          index >= 0 && static_cast<size_t>(index) < units.size() ? units[index].get() : nullptr;
      float lambda = explicit_lod ? lod_or_bias[lane].f : quad_lambda;
      if (!explicit_lod && (instruction.imm & kTextureBias) != 0) lambda += lod_or_bias[lane].f;
      Texel texel{0.0f, 0.0f, 0.0f, 1.0f};
      if (lane_unit != nullptr) {
        texel = cube ? sample_cube(*lane_unit, coordinate[0][lane].f, coordinate[1][lane].f, coordinate[2][lane].f, lambda)
                     : sample_2d(*lane_unit, coordinate[0][lane].f, coordinate[1][lane].f, lambda);
      }
      result[0][lane] = texel.r;
      result[1][lane] = texel.g;
      result[2][lane] = texel.b;
      result[3][lane] = texel.a;
    }
  }
  for (int component = 0; component < 4; ++component) {
    Scalar* dst = lanes(instruction.dst + component);
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      if (all_active || active_bits[lane] != 0) dst[lane].f = result[component][lane];
    }
  }
}

}  // namespace glint
