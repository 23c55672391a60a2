// PNG writing and reading: a round trip, and one-line errors for bad paths
// and bad data.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/pipeline/render.h"
#include "runtime/image.h"

namespace glint {
namespace {

std::string scratch_path(const std::string& name) {
  const std::filesystem::path directory = std::filesystem::path(GLINT_BINARY_DIR) / "image_test_files";
  std::filesystem::create_directories(directory);
  return (directory / name).string();
}

// The message of the std::runtime_error `action` throws; fails the test if none.
template <typename Action>
std::string error_of(Action action) {
  try {
    action();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error was thrown";
  return "";
}

TEST(Image, PngRoundTripKeepsEveryByte) {
  const int width = 7, height = 5;
  std::vector<uint8_t> rgba(width * height * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<uint8_t>((i * 37 + 11) % 256);
  const std::string path = scratch_path("round_trip.png");
  write_png(path, width, height, rgba);
  int read_width = 0, read_height = 0;
  const std::vector<uint8_t> back = read_png(path, read_width, read_height);
  EXPECT_EQ(read_width, width);
  EXPECT_EQ(read_height, height);
  EXPECT_EQ(back, rgba);
}

// Every byte of a large frame with noise, flat runs and every alpha comes
// back, whatever the filters and compression level chose per row.
TEST(Image, LargeOddSizedFrameRoundTrips) {
  const int width = 1013, height = 677;
  std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4);
  uint32_t state = 12345;
  for (size_t i = 0; i < rgba.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    const size_t pixel = i / 4;
    const bool flat = (pixel / width) % 3 == 0;  // every third row one colour, as the background is
    rgba[i] = flat ? uint8_t(40) : static_cast<uint8_t>(state >> 24);
  }
  const std::string path = scratch_path("large.png");
  write_png(path, width, height, rgba);
  int read_width = 0, read_height = 0;
  EXPECT_EQ(read_png(path, read_width, read_height), rgba);
  EXPECT_EQ(read_width, width);
  EXPECT_EQ(read_height, height);
}

// A disk that fills up says so, in one line, instead of leaving a short file unnoticed.
TEST(Image, AFullDiskIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  // A small file fails when it is flushed, a large one while its rows are written.
  for (int side : {64, 1500}) {
    std::vector<uint8_t> rgba(static_cast<size_t>(side) * side * 4);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<uint8_t>((i * 2654435761u) >> 13);
    const std::string error = error_of([&] { write_png("/dev/full", side, side, rgba); });
    EXPECT_NE(error.find("cannot write PNG '/dev/full'"), std::string::npos) << error;
    EXPECT_NE(error.find("No space left on device"), std::string::npos) << side << ": " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
  }
}

TEST(Image, BadPathsGiveOneLineErrors) {
  const std::vector<uint8_t> rgba(4 * 4 * 4, 255);
  const std::string missing_directory = scratch_path("no/such/directory/out.png");
  const std::string write_error = error_of([&] { write_png(missing_directory, 4, 4, rgba); });
  EXPECT_NE(write_error.find(missing_directory), std::string::npos) << write_error;
  EXPECT_EQ(write_error.find('\n'), std::string::npos);

  int width = 0, height = 0;
  const std::string missing_file = scratch_path("does_not_exist.png");
  const std::string read_error = error_of([&] { read_png(missing_file, width, height); });
  EXPECT_NE(read_error.find(missing_file), std::string::npos) << read_error;
  EXPECT_EQ(read_error.find('\n'), std::string::npos);

  const std::string not_png = scratch_path("not_a.png");
  std::ofstream(not_png) << "this is not a PNG file\n";
  const std::string format_error = error_of([&] { read_png(not_png, width, height); });
  EXPECT_NE(format_error.find("cannot read PNG"), std::string::npos) << format_error;
  EXPECT_EQ(format_error.find('\n'), std::string::npos);

  const std::string directory_error =
      error_of([&] { read_png(std::filesystem::path(not_png).parent_path().string(), width, height); });
  EXPECT_EQ(directory_error.find('\n'), std::string::npos);
}

TEST(Image, WrongPixelCountIsRefused) {
  const std::string path = scratch_path("short.png");
  std::filesystem::remove(path);
  const std::string error = error_of([&] { write_png(path, 4, 4, std::vector<uint8_t>(10)); });
  EXPECT_NE(error.find("10 bytes"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(path)) << "nothing is written for refused data";
  error_of([&] { write_png(path, 0, 4, {}); });
}

TEST(Image, RenderedFrameWritesAsTopRowFirst) {
  // A frame whose top row is red and bottom row green comes back in order.
  Framebuffer frame;
  frame.width = 2;
  frame.height = 2;
  frame.color = {1, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1};
  const std::string path = scratch_path("frame.png");
  write_png(path, 2, 2, frame.rgba8());
  int width = 0, height = 0;
  const std::vector<uint8_t> back = read_png(path, width, height);
  ASSERT_EQ(back.size(), 16u);
  EXPECT_EQ(back[0], 255);
  EXPECT_EQ(back[1], 0);
  EXPECT_EQ(back[8], 0);
  EXPECT_EQ(back[9], 255);
}

}  // namespace
}  // namespace glint
