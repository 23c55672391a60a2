// Textures of a three.js scene: its JSON `images` and `textures`, decoded
// into interp's TextureUnit the way r92's WebGLTextures uploads them, and
// bound to a program's sampler uniforms.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "interp/program.h"
#include "interp/texture.h"

namespace glint {

struct Material;

struct Texture {
  std::string uuid;
  std::string name;
  std::shared_ptr<const TextureUnit> unit;
};

// The bytes of a base64 text (RFC 4648; whitespace skipped). Throws
// std::runtime_error on any other character.
std::vector<uint8_t> decode_base64(const std::string& text);


// One RGBA8 image (rows top first) as a texture level in GL's row order:
// flip_y puts the image's bottom row first (UNPACK_FLIP_Y_WEBGL).
TextureLevel level_from_rgba8(const std::vector<uint8_t>& rgba, int width, int height, bool flip_y);

// three.js r92 constants (constants.js) to GL state.
TextureWrap texture_wrap_from_three(int value);
TextureFilter texture_filter_from_three(int value);

// Reads `images` and `textures` of an Object Format 4 root. Image URLs are
// data URLs or paths relative to `scene_directory`. Warnings (a non-power-of-
// two image given the fallback filter, …) are appended. Throws SceneError.
std::vector<std::shared_ptr<Texture>> load_textures_json(const nlohmann::json& root, const std::string& scene_directory,
                                                         std::vector<std::string>& warnings);

// Sets each material's `textures` from its uniforms whose value names a
// texture uuid (r92's ShaderMaterial.toJSON writes the uuid).
void attach_textures(const std::vector<std::shared_ptr<Texture>>& textures,
                     const std::vector<std::shared_ptr<Material>>& materials);

// Sampler uniforms take texture units in declaration order, an array one
// unit per element; resolve_uniforms writes these numbers into the sampler
// registers. Returns the first unit of every sampler uniform by name.
std::map<std::string, int> sampler_units(const Program& program);

// The units `program` reads, from the material's textures; a sampler
// without a texture gets none (it samples as (0, 0, 0, 1)) and a warning.
TextureUnits bind_textures(const Program& program, const Material& material, std::vector<std::string>& warnings);

}  // namespace glint
