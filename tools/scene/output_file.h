// Writing what glint produces without ever losing what the user gave it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace glint {

// Throws UsageError when `output` is one of the inputs, cannot be written,
// or does not end in .png (glint writes PNG only, and another extension
// would name a format the file is not in).
void check_output_path(const std::string& output, const std::vector<std::string>& inputs);

// Writes the PNG to a temporary file beside `path`, then renames it over
// `path`, so a failed write never leaves a truncated image behind. Throws
// UsageError naming `path` and the system's reason.
void write_png_replacing(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);

}  // namespace glint
