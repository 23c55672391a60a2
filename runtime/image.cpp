// PNG files through libpng's simplified API (libpng 1.6).
#include <png.h>

#include <csetjmp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "runtime/image.h"

#include "runtime/framebuffer.h"

namespace glint {

namespace {

// What libpng's error callback leaves for write_rows' caller.
struct WriteFailure {
  char message[200] = "";
};

[[noreturn]] void on_write_error(png_structp png, png_const_charp message) {
  auto* failure = static_cast<WriteFailure*>(png_get_error_ptr(png));
  std::snprintf(failure->message, sizeof failure->message, "%s", message);
  png_longjmp(png, 1);
}

void on_write_warning(png_structp, png_const_charp) {}

// What the system says when the file takes fewer bytes than given (a full disk).
struct PngOutput {
  FILE* file = nullptr;
  WriteFailure* failure = nullptr;
};

void on_write_bytes(png_structp png, png_bytep bytes, size_t count) {
  auto* output = static_cast<PngOutput*>(png_get_io_ptr(png));
  if (std::fwrite(bytes, 1, count, output->file) == count) return;
  std::snprintf(output->failure->message, sizeof output->failure->message, "%s", std::strerror(errno));
  png_longjmp(png, 1);
}

void on_flush(png_structp png) { std::fflush(static_cast<PngOutput*>(png_get_io_ptr(png))->file); }

// Encodes the rows into `file`. libpng reports errors by longjmp, so nothing
// here has a destructor: it returns false with the message in `failure`.
// zlib level 3 with the Sub and Up filters writes a 160x160 frame in half
// the time of libpng's defaults (level 6, every filter) at 1% more bytes,
// and a 2000x2000 one in 40% of the time at half as many again.
bool write_rows(PngOutput& output, int width, int height, const uint8_t* rgba) {
  WriteFailure& failure = *output.failure;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, on_write_error, on_write_warning);
  if (png == nullptr) {
    std::snprintf(failure.message, sizeof failure.message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    if (failure.message[0] == '\0') std::snprintf(failure.message, sizeof failure.message, "out of memory");
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &output, on_write_bytes, on_flush);
  png_set_compression_level(png, 3);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB | PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < height; ++row)
    png_write_row(png, rgba + static_cast<size_t>(row) * static_cast<size_t>(width) * 4);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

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
  WriteFailure failure;
  PngOutput output{file, &failure};
  const bool written = write_rows(output, width, height, rgba.data());
  // A full disk may show only when the buffered bytes are flushed.
  const bool flushed = std::fflush(file) == 0 && !std::ferror(file);
  const int flush_error = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written) throw std::runtime_error(where + failure.message);
  if (!flushed || !closed) throw std::runtime_error(where + std::strerror(flushed ? errno : flush_error));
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
