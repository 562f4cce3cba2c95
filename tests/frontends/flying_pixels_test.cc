#include "ncslam/frontends/flying_pixels.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

// Foreground at 4 m left of column 300, background at 6 m right of it, and `band` columns of
// mixed depths interpolated between them (what a sensor returns across a depth edge).
cv::Mat EdgeWithFlyingBand(int band) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(4.0f));
  depth(cv::Rect(300 + band, 0, test::kWidth - 300 - band, test::kHeight)).setTo(6.0f);
  for (int k = 0; k < band; ++k) {
    depth.col(300 + k).setTo(4.0f + 2.0f * (k + 1) / (band + 1));
  }
  return depth;
}

TEST(FlyingPixelsTest, RemovesMixedPixelsAtADepthEdgeAndKeepsBothSurfaces) {
  for (int band = 1; band <= 3; ++band) {
    cv::Mat depth = EdgeWithFlyingBand(band);
    const int removed = RemoveFlyingPixels(depth, FlyingPixelConfig{});
    EXPECT_EQ(removed, band * test::kHeight) << "band " << band;
    for (int v = 0; v < test::kHeight; v += 7) {
      for (int k = 0; k < band; ++k) EXPECT_EQ(depth.at<float>(v, 300 + k), 0.0f);
      EXPECT_EQ(depth.at<float>(v, 299), 4.0f);         // the last foreground pixel
      EXPECT_EQ(depth.at<float>(v, 300 + band), 6.0f);  // the first background pixel
    }
  }
}

TEST(FlyingPixelsTest, KeepsSteepButContinuousSurfacesAndSilhouettes) {
  // A plane turned 70 degrees about the y axis, 5 m away on the optical axis, seen between
  // columns 250 (77 degrees between ray and normal) and 399, with empty space around it.
  const double angle = 70.0 * M_PI / 180.0;
  cv::Mat depth = test::PlaneDepth(Eigen::Vector3d(std::sin(angle), 0.0, std::cos(angle)), 1.7);
  depth(cv::Rect(0, 0, 250, test::kHeight)).setTo(0.0f);
  depth(cv::Rect(400, 0, 240, test::kHeight)).setTo(0.0f);
  ASSERT_GT(depth.at<float>(240, 250), 5.5f);
  ASSERT_LT(depth.at<float>(240, 399), 4.5f);
  EXPECT_EQ(RemoveFlyingPixels(depth, FlyingPixelConfig{}), 0);
}

TEST(FlyingPixelsTest, RemovesSpikesAndWorksOnSparseRows) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(10.0f));
  for (int v = 1; v < test::kHeight; v += 2) depth.row(v).setTo(0.0f);  // lidar: every 2nd row
  depth.at<float>(100, 100) = 9.0f;                                     // a spike in front
  depth.at<float>(200, 200) = 12.0f;                                    // and one behind
  EXPECT_EQ(RemoveFlyingPixels(depth, FlyingPixelConfig{}), 2);
  EXPECT_EQ(depth.at<float>(100, 100), 0.0f);
  EXPECT_EQ(depth.at<float>(200, 200), 0.0f);
  EXPECT_EQ(depth.at<float>(100, 102), 10.0f);
}

TEST(FlyingPixelsTest, DisabledAndBadConfig) {
  cv::Mat depth = EdgeWithFlyingBand(1);
  FlyingPixelConfig config;
  config.enabled = false;
  EXPECT_EQ(RemoveFlyingPixels(depth, config), 0);
  config.enabled = true;
  config.step = 0;
  EXPECT_THROW(RemoveFlyingPixels(depth, config), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
