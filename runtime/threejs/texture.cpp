// Scene textures: data URLs and image files decoded, r92's upload rules
// (flipY, power-of-two fallbacks, generated mipmaps) applied, and sampler
// uniforms bound to texture units.
#include "runtime/threejs/texture.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "runtime/image.h"
#include "runtime/scene.h"
#include "runtime/threejs/scene_loader.h"

namespace glint {

using nlohmann::json;

std::vector<uint8_t> decode_base64(const std::string& text) {
  std::vector<uint8_t> bytes;
  uint32_t accumulator = 0;
  int bits = 0;
  for (char c : text) {
    int value = 0;
    if (c >= 'A' && c <= 'Z') value = c - 'A';
    else if (c >= 'a' && c <= 'z') value = c - 'a' + 26;
    else if (c >= '0' && c <= '9') value = c - '0' + 52;
    else if (c == '+' || c == '-') value = 62;
    else if (c == '/' || c == '_') value = 63;
    else if (c == '=') break;  // padding ends the data
    else if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    else throw std::runtime_error("invalid base64 character '" + std::string(1, c) + "'");
    accumulator = (accumulator << 6) | static_cast<uint32_t>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<uint8_t>((accumulator >> bits) & 0xffu));
    }
  }
  return bytes;
}

TextureLevel level_from_rgba8(const std::vector<uint8_t>& rgba, int width, int height, bool flip_y) {
  if (width < 1 || height < 1 || rgba.size() != static_cast<size_t>(width) * height * 4) {
    throw std::runtime_error("image data of " + std::to_string(rgba.size()) + " bytes does not fit " +
                             std::to_string(width) + "x" + std::to_string(height) + " RGBA");
  }
  TextureLevel level;
  level.width = width;
  level.height = height;
  level.texels.resize(static_cast<size_t>(width) * height);
  for (int row = 0; row < height; ++row) {
    // The image's rows are top first; GL's row 0 is at t = 0.
    const int gl_row = flip_y ? height - 1 - row : row;
    for (int x = 0; x < width; ++x) {
      const uint8_t* pixel = &rgba[(static_cast<size_t>(row) * width + x) * 4];
      level.texels[static_cast<size_t>(gl_row) * width + x] = {pixel[0] / 255.0f, pixel[1] / 255.0f,
                                                               pixel[2] / 255.0f, pixel[3] / 255.0f};
    }
  }
  return level;
}

TextureWrap texture_wrap_from_three(int value) {
  switch (value) {
    case 1000: return TextureWrap::Repeat;
    case 1002: return TextureWrap::MirroredRepeat;
    default: return TextureWrap::ClampToEdge;  // 1001, r92's default
  }
}

TextureFilter texture_filter_from_three(int value) {
  switch (value) {
    case 1003: return TextureFilter::Nearest;
    case 1004: return TextureFilter::NearestMipmapNearest;
    case 1005: return TextureFilter::NearestMipmapLinear;
    case 1006: return TextureFilter::Linear;
    case 1007: return TextureFilter::LinearMipmapNearest;
    default: return TextureFilter::LinearMipmapLinear;  // 1008
  }
}

namespace {

struct DecodedImage {
  std::vector<uint8_t> rgba;  // rows top first
  int width = 0, height = 0;
  bool from_data = false;     // a DataTexture's array: three.js uploads it as given
};

DecodedImage decode_url(const std::string& url, const std::string& scene_directory) {
  DecodedImage image;
  const std::string png_prefix = "data:image/png;base64,";
  if (url.rfind("data:", 0) == 0) {
    if (url.rfind(png_prefix, 0) != 0) {
      throw SceneError("image data URL '" + url.substr(0, 30) + "…' is not a base64 PNG, the only kind glint reads");
    }
    image.rgba = read_png_memory(decode_base64(url.substr(png_prefix.size())), image.width, image.height);
    return image;
  }
  std::filesystem::path path(url);
  if (path.is_relative() && !scene_directory.empty()) path = std::filesystem::path(scene_directory) / path;
  try {
    image.rgba = read_png(path.string(), image.width, image.height);
  } catch (const std::runtime_error& error) {
    throw SceneError(error.what());
  }
  return image;
}

// One `images` entry: a URL, a list of six (a cube), or {data, width, height}.
std::vector<DecodedImage> decode_image(const json& entry, const std::string& scene_directory) {
  std::vector<DecodedImage> images;
  auto decode_one = [&](const json& value) {
    if (value.is_string()) {
      images.push_back(decode_url(value.get<std::string>(), scene_directory));
    } else if (value.is_object() && value.contains("data")) {
      DecodedImage image;
      image.width = value.value("width", 0);
      image.height = value.value("height", 0);
      image.from_data = true;
      for (const json& byte : value["data"]) {
        if (!byte.is_number()) throw SceneError("image data must be numbers 0..255");
        image.rgba.push_back(static_cast<uint8_t>(std::clamp(byte.get<double>(), 0.0, 255.0)));
      }
      // Three components a texel (RGBFormat) become opaque RGBA.
      if (image.rgba.size() == static_cast<size_t>(image.width) * image.height * 3) {
        std::vector<uint8_t> rgba;
        for (size_t i = 0; i < image.rgba.size(); i += 3) {
          rgba.insert(rgba.end(), {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2], 255});
        }
        image.rgba = std::move(rgba);
      }
      images.push_back(std::move(image));
    } else {
      throw SceneError("an image must be a URL or {data, width, height}");
    }
  };
  const json* source = &entry;
  if (entry.contains("url")) source = &entry["url"];
  if (source->is_array()) {
    for (const json& value : *source) decode_one(value);
  } else if (source->is_object() && !source->contains("data") && entry.contains("data")) {
    decode_one(entry);
  } else {
    decode_one(*source);
  }
  return images;
}

bool is_power_of_two(int size) { return size > 0 && (size & (size - 1)) == 0; }

int json_int(const json& entry, const char* key, int fallback) {
  auto found = entry.find(key);
  return found != entry.end() && found->is_number() ? found->get<int>() : fallback;
}

}  // namespace

std::vector<std::shared_ptr<Texture>> load_textures_json(const json& root, const std::string& scene_directory,
                                                         std::vector<std::string>& warnings) {
  std::map<std::string, std::vector<DecodedImage>> images;
  auto image_list = root.find("images");
  if (image_list != root.end() && image_list->is_array()) {
    for (const json& entry : *image_list) {
      if (!entry.is_object()) throw SceneError("an 'images' entry is not an object");
      const std::string uuid = entry.value("uuid", "");
      try {
        images[uuid] = decode_image(entry, scene_directory);
      } catch (const std::runtime_error& error) {
        throw SceneError("image '" + uuid + "': " + error.what());
      }
    }
  }
  std::vector<std::shared_ptr<Texture>> textures;
  auto texture_list = root.find("textures");
  if (texture_list == root.end() || !texture_list->is_array()) return textures;
  for (const json& entry : *texture_list) {
    if (!entry.is_object()) throw SceneError("a 'textures' entry is not an object");
    auto texture = std::make_shared<Texture>();
    texture->uuid = entry.value("uuid", "");
    texture->name = entry.value("name", "");
    const std::string what = "texture '" + (texture->name.empty() ? texture->uuid : texture->name) + "'";
    const std::string image_uuid = entry.value("image", "");
    auto found = images.find(image_uuid);
    if (found == images.end()) throw SceneError(what + " names image '" + image_uuid + "', which the file lacks");
    const std::vector<DecodedImage>& faces = found->second;

    auto unit = std::make_shared<TextureUnit>();
    // r92: CubeReflectionMapping (301) and CubeRefractionMapping (302) are cube textures.
    const int mapping = json_int(entry, "mapping", 300);
    unit->cube = mapping == 301 || mapping == 302 || faces.size() == 6;
    if (unit->cube && faces.size() != 6) throw SceneError(what + " is a cube texture but has " + std::to_string(faces.size()) + " images, not 6");
    if (!unit->cube && faces.size() != 1) throw SceneError(what + " has " + std::to_string(faces.size()) + " images, not 1");
    auto wrap = entry.find("wrap");
    if (wrap != entry.end() && wrap->is_array() && wrap->size() == 2) {
      unit->wrap_s = texture_wrap_from_three((*wrap)[0].is_number() ? (*wrap)[0].get<int>() : 1001);
      unit->wrap_t = texture_wrap_from_three((*wrap)[1].is_number() ? (*wrap)[1].get<int>() : 1001);
    }
    unit->min_filter = texture_filter_from_three(json_int(entry, "minFilter", 1008));
    unit->mag_filter = json_int(entry, "magFilter", 1006) == 1003 ? TextureFilter::Nearest : TextureFilter::Linear;
    // r92 defaults flipY to true, but a CubeTexture and a DataTexture to false.
    const bool from_data = faces[0].from_data;
    const bool flip_y = entry.contains("flipY") && entry["flipY"].is_boolean() ? entry["flipY"].get<bool>()
                                                                              : !(unit->cube || from_data);
    const bool generate_mipmaps = entry.value("generateMipmaps", true);

    const int width = faces[0].width, height = faces[0].height;
    const bool power_of_two = is_power_of_two(width) && is_power_of_two(height);
    if (!power_of_two && (unit->wrap_s != TextureWrap::ClampToEdge || unit->wrap_t != TextureWrap::ClampToEdge ||
                          is_mipmap_filter(unit->min_filter))) {
      // r92 resizes such HTML images to a power of two; glint does not, and
      // instead applies the fallback r92 uses for non-power-of-two textures.
      warnings.push_back(what + " is " + std::to_string(width) + "x" + std::to_string(height) +
                         ", not a power of two: sampled with CLAMP_TO_EDGE and no mipmaps");
    }
    if (!power_of_two) {
      // r92 WebGLTextures.setTextureParameters: clamp, and filterFallback().
      unit->wrap_s = unit->wrap_t = TextureWrap::ClampToEdge;
      const TextureFilter min = unit->min_filter;
      unit->min_filter = min == TextureFilter::Nearest || min == TextureFilter::NearestMipmapNearest ||
                                 min == TextureFilter::NearestMipmapLinear
                             ? TextureFilter::Nearest
                             : TextureFilter::Linear;
    }
    for (size_t face = 0; face < faces.size(); ++face) {
      try {
        TextureLevel base = level_from_rgba8(faces[face].rgba, faces[face].width, faces[face].height, flip_y);
        if (power_of_two && generate_mipmaps && is_mipmap_filter(unit->min_filter)) {
          unit->faces[face] = build_mipmaps(std::move(base));
        } else {
          unit->faces[face].push_back(std::move(base));
        }
      } catch (const std::runtime_error& error) {
        throw SceneError(what + ": " + error.what());
      }
    }
    if (!unit->complete()) warnings.push_back(what + " is incomplete in GL's sense; it samples as (0, 0, 0, 1)");
    texture->unit = std::move(unit);
    textures.push_back(std::move(texture));
  }
  return textures;
}

void attach_textures(const std::vector<std::shared_ptr<Texture>>& textures,
                     const std::vector<std::shared_ptr<Material>>& materials) {
  for (const std::shared_ptr<Material>& material : materials) {
    if (!material || !material->uniforms.is_object()) continue;
    for (auto it = material->uniforms.begin(); it != material->uniforms.end(); ++it) {
      if (!it->is_object() || !it->contains("value") || !(*it)["value"].is_string()) continue;
      const std::string uuid = (*it)["value"].get<std::string>();
      for (const std::shared_ptr<Texture>& texture : textures) {
        if (texture->uuid == uuid) material->textures[it.key()] = texture;
      }
    }
  }
}

std::map<std::string, int> sampler_units(const Program& program) {
  std::map<std::string, int> units;
  int next = 0;
  for (const Variable& uniform : program.uniforms) {
    if (!uniform.type.is_sampler()) continue;
    units[uniform.name] = next;
    next += static_cast<int>(std::max<uint32_t>(1, uniform.type.array_size));
  }
  return units;
}

TextureUnits bind_textures(const Program& program, const Material& material, std::vector<std::string>& warnings) {
  TextureUnits bound;
  for (const auto& [name, unit] : sampler_units(program)) {
    const Variable* uniform = program.find_uniform(name);
    if (uniform == nullptr || uniform->first_register == kNoRegister) continue;
    if (bound.size() <= static_cast<size_t>(unit)) bound.resize(unit + 1);
    auto found = material.textures.find(name);
    if (found == material.textures.end() || !found->second || !found->second->unit) {
      warnings.push_back("sampler '" + name + "' has no texture in the material; it samples (0, 0, 0, 1)");
      continue;
    }
    const bool cube = uniform->type.base == Type::Base::SamplerCube;
    if (found->second->unit->cube != cube) {
      warnings.push_back("sampler '" + name + "' is a " + uniform->type.glsl_name() + " but its texture is " +
                         (cube ? "2D" : "a cube map") + "; it samples (0, 0, 0, 1)");
      continue;
    }
    bound[unit] = found->second->unit;
  }
  return bound;
}

}  // namespace glint
