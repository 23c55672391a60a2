// Framebuffer: a float colour becomes the byte a driver stores, as GL ES
// 2.0 §2.1.2 rounds it, ties to even, with NaN and out-of-range values clamped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "runtime/framebuffer.h"

namespace glint {
namespace {

uint8_t rounded_by_libm(float value) {
  const float clamped = value >= 0.0f ? (value <= 1.0f ? value : 1.0f) : 0.0f;
  return static_cast<uint8_t>(std::nearbyint(clamped * 255.0f));
}

// Every value within 300 floats of each rounding boundary (k + 0.5) / 255,
// where a product rounded twice or a tie broken the wrong way would show.
TEST(Unorm8, AgreesWithNearbyintAroundEveryBoundary) {
  for (int k = 0; k < 255; ++k) {
    float value = (static_cast<float>(k) + 0.5f) / 255.0f;
    for (int step = 0; step < 300; ++step) value = std::nextafter(value, 0.0f);
    for (int step = 0; step < 600; ++step) {
      ASSERT_EQ(unorm8(value), rounded_by_libm(value)) << "at " << value << " near level " << k;
      value = std::nextafter(value, 1.0f);
    }
  }
}

TEST(Unorm8, ClampsNaNInfinitiesAndOutOfRangeValues) {
  EXPECT_EQ(unorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(unorm8(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(unorm8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(unorm8(-0.0f), 0);
  EXPECT_EQ(unorm8(-1e-30f), 0);
  EXPECT_EQ(unorm8(1.0f), 255);
  EXPECT_EQ(unorm8(std::nextafter(1.0f, 2.0f)), 255);
  EXPECT_EQ(unorm8(1e30f), 255);
  // 0.5 * 255 = 127.5 exactly: the tie goes to the even 128.
  EXPECT_EQ(unorm8(0.5f), 128);
}

TEST(Framebuffer, Rgba8QuantizesEveryChannel) {
  Framebuffer frame;
  frame.width = 2;
  frame.height = 1;
  frame.color = {0.0f, 1.0f, 0.5f, std::numeric_limits<float>::quiet_NaN(), 2.0f, -1.0f, 0.25f, 1.0f};
  EXPECT_EQ(frame.rgba8(), (std::vector<uint8_t>{0, 255, 128, 0, 255, 0, 64, 255}));
}

// rgba8 converts sixteen channels at a time where the CPU can; every
// channel of a frame, in the sixteens and in the tail after them, is the
// byte unorm8 gives. The values are the boundaries above, the special
// values, and a stride through all 2^32 bit patterns (negative NaNs,
// subnormals and huge values among them).
TEST(Framebuffer, Rgba8GivesUnorm8OfEveryChannelInBulk) {
  Framebuffer frame;
  std::vector<float>& values = frame.color;
  for (int k = 0; k < 255; ++k) {
    float value = (static_cast<float>(k) + 0.5f) / 255.0f;
    for (int step = 0; step < 8; ++step) value = std::nextafter(value, 0.0f);
    for (int step = 0; step < 16; ++step, value = std::nextafter(value, 1.0f)) values.push_back(value);
  }
  for (float special : {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), -0.0f, 0.0f,
                        std::numeric_limits<float>::denorm_min(), 1.0f, std::nextafter(1.0f, 2.0f), 0.5f})
    values.push_back(special);
  for (uint64_t bits = 0; bits < (uint64_t{1} << 32); bits += 4099) {
    const uint32_t pattern = static_cast<uint32_t>(bits);
    float value;
    std::memcpy(&value, &pattern, sizeof value);
    values.push_back(value);
  }
  while (values.size() % 16 != 7) values.push_back(0.75f);  // a tail past the last sixteen
  frame.width = 1;
  frame.height = static_cast<int>(values.size() / 4);
  const std::vector<uint8_t> bytes = frame.rgba8();
  ASSERT_EQ(bytes.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i)
    ASSERT_EQ(bytes[i], rounded_by_libm(values[i])) << "channel " << i << " of value " << values[i];
}

}  // namespace
}  // namespace glint
