// PNG files through libpng's simplified API (libpng 1.6).
#include <png.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "runtime/image.h"

#include "runtime/framebuffer.h"

namespace glint {

void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
  const std::string where = "cannot write PNG '" + path + "': ";
  if (width < 1 || height < 1 || width > kMaxFramebufferSide || height > kMaxFramebufferSide) {
    throw std::runtime_error(where + "size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is outside 1.." + std::to_string(kMaxFramebufferSide));
  }
  if (rgba.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 4) {
    throw std::runtime_error(where + "pixel data holds " + std::to_string(rgba.size()) + " bytes, not " +
                             std::to_string(static_cast<size_t>(width) * height * 4));
  }
  // Open the file ourselves so that the reason is the system's own.
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw std::runtime_error(where + std::strerror(errno));

  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGBA;
  const int written = png_image_write_to_stdio(&image, file, 0, rgba.data(), 0, nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  const bool closed = std::fclose(file) == 0;
  if (!written) throw std::runtime_error(where + message);
  if (!closed) throw std::runtime_error(where + std::strerror(errno));
}

namespace {

// Decodes a whole PNG held in memory; `where` starts every error message.
std::vector<uint8_t> decode_png(const std::vector<uint8_t>& bytes, const std::string& where, int& width,
                                int& height) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error(where + message);
  }
  if (image.width < 1 || image.height < 1 || image.width > static_cast<png_uint_32>(kMaxFramebufferSide) ||
      image.height > static_cast<png_uint_32>(kMaxFramebufferSide)) {
    const std::string size = std::to_string(image.width) + "x" + std::to_string(image.height);
    png_image_free(&image);
    throw std::runtime_error(where + "size " + size + " is outside 1.." + std::to_string(kMaxFramebufferSide));
  }
  image.format = PNG_FORMAT_RGBA;
  std::vector<uint8_t> rgba(PNG_IMAGE_SIZE(image));
  const int finished = png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  if (!finished) throw std::runtime_error(where + message);
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return rgba;
}

}  // namespace

std::vector<uint8_t> read_png(const std::string& path, int& width, int& height) {
  const std::string where = "cannot read PNG '" + path + "': ";
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) throw std::runtime_error(where + "it is a directory");
  // Read the file ourselves so that the reason is the system's own.
  FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error(where + std::strerror(errno));
  std::vector<uint8_t> bytes;
  uint8_t buffer[1 << 16];
  size_t count;
  while ((count = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.insert(bytes.end(), buffer, buffer + count);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw std::runtime_error(where + "read error");
  return decode_png(bytes, where, width, height);
}

std::vector<uint8_t> read_png_memory(const std::vector<uint8_t>& bytes, int& width, int& height) {
  return decode_png(bytes, "cannot read the embedded PNG: ", width, height);
}

}  // namespace glint
