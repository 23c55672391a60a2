// Framebuffer: a float colour becomes the byte a driver stores, as GL ES
// 2.0 §2.1.2 rounds it, ties to even, with NaN and out-of-range values clamped.
#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace glint
