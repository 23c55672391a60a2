// PNG images as 8-bit RGBA, rows top first: the files glint writes and the
// textures and reference images it reads. Includes nothing of glint's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace glint {

// Writes 8-bit RGBA to a PNG file; throws std::runtime_error with a one-line reason.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);
// Reads a PNG file as 8-bit RGBA; throws std::runtime_error with a one-line reason.
std::vector<uint8_t> read_png(const std::string& path, int& width, int& height);

// A PNG held in memory as RGBA8, rows top first. Throws std::runtime_error.
std::vector<uint8_t> read_png_memory(const std::vector<uint8_t>& bytes, int& width, int& height);

}  // namespace glint
