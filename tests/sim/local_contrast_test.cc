#include "ncslam/sim/local_contrast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ncslam::sim {
namespace {

std::vector<std::uint8_t> GreyImage(int width, int height, int (*grey)(int u, int v)) {
  std::vector<std::uint8_t> rgb(3 * width * height);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      for (int c = 0; c < 3; ++c) rgb[3 * (v * width + u) + c] = grey(u, v);
    }
  }
  return rgb;
}

TEST(LocalContrast, AFlatImageHasNoTexture) {
  const auto rgb = GreyImage(40, 30, [](int, int) { return 200; });
  for (float s : LocalIntensityStd(rgb, 40, 30, 5)) ASSERT_NEAR(s, 0.0f, 1e-3f);
}

TEST(LocalContrast, MatchesTheWindowStdOfAStripePattern) {
  // Vertical stripes 0/100 alternating per column: a 3x3 window inside the image holds 6 of one
  // and 3 of the other, std = 100 * sqrt(2) / 3.
  const auto rgb = GreyImage(20, 10, [](int u, int) { return u % 2 == 0 ? 0 : 100; });
  const std::vector<float> s = LocalIntensityStd(rgb, 20, 10, 3);
  EXPECT_NEAR(s[5 * 20 + 7], 100.0 * std::sqrt(2.0) / 3.0, 1e-3);
  // At the left border the window is clipped to 2 columns (one of each): std = 50.
  EXPECT_NEAR(s[5 * 20 + 0], 50.0, 1e-3);
  // A window of 1 pixel has no spread.
  for (float x : LocalIntensityStd(rgb, 20, 10, 1)) ASSERT_NEAR(x, 0.0f, 1e-3f);
}

TEST(LocalContrast, UsesLumaWeights) {
  // Pure green (luma 0.587 * 255) next to black.
  std::vector<std::uint8_t> rgb(3 * 2, 0);
  rgb[1] = 255;
  const std::vector<float> s = LocalIntensityStd(rgb, 2, 1, 3);
  EXPECT_NEAR(s[0], 0.5 * 0.587 * 255.0, 1e-3);
}

TEST(LocalContrast, RejectsBadArguments) {
  const std::vector<std::uint8_t> rgb(3 * 4 * 4, 0);
  EXPECT_THROW(LocalIntensityStd(rgb, 4, 4, 4), std::invalid_argument);
  EXPECT_THROW(LocalIntensityStd(rgb, 4, 5, 3), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::sim
