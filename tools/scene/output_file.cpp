#include "tools/scene/output_file.h"

#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include "tools/scene/scene_input.h"
#include "runtime/pipeline/render.h"
#include "runtime/image.h"

namespace glint {

namespace fs = std::filesystem;

namespace {

// A file that starts with the PNG signature is taken to be an earlier image
// glint may replace; anything else is the user's and is never overwritten.
bool is_png_file(const std::string& path) {
  static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::ifstream file(path, std::ios::binary);
  std::array<char, 8> start{};
  if (!file.read(start.data(), start.size())) return false;
  for (size_t i = 0; i < start.size(); ++i) {
    if (static_cast<unsigned char>(start[i]) != kSignature[i]) return false;
  }
  return true;
}

}  // namespace

void check_output_path(const std::string& output, const std::vector<std::string>& inputs) {
  if (output.empty()) throw UsageError("the output file name is empty");
  std::error_code error;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    if (fs::exists(output, error) && fs::equivalent(output, input, error))
      throw UsageError("refusing to write '" + output + "': it is one of the inputs");
  }
  fs::path parent = fs::path(output).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw UsageError("cannot write '" + output + "': folder '" + parent.string() + "' does not exist");
  if (fs::is_directory(output, error)) throw UsageError("cannot write '" + output + "': it is a folder");
  if (fs::exists(output, error) && !is_png_file(output))
    throw UsageError("refusing to write '" + output + "': it exists and is not a PNG image");
  // Another extension would name a format the file is not in.
  const std::string extension = fs::path(output).extension().string();
  std::string lowered;
  for (char c : extension) lowered += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lowered != ".png") {
    const std::string stem = output.substr(0, output.size() - extension.size());
    throw UsageError("cannot write '" + output + "': glint writes PNG images only; name it " + stem + ".png");
  }
}

void write_png_replacing(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
  std::string temporary = path + ".tmp" + std::to_string(::getpid());
  try {
    write_png(temporary, width, height, rgba);
  } catch (const std::exception& failure) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    // The temporary file is glint's own business: name the user's path, with the reason write_png gives.
    const std::string text = failure.what(), mentioned = "'" + temporary + "': ";
    const size_t at = text.find(mentioned);
    const std::string reason = at == std::string::npos ? text : text.substr(at + mentioned.size());
    throw UsageError("cannot write '" + path + "': " + reason);
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw UsageError("cannot write '" + path + "': " + error.message());
  }
}

}  // namespace glint
