#include "ncslam/frontends/depth_outliers.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

TEST(DepthOutliersTest, RemovesSmallSurfacesAndKeepsTheTarget) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(200, 150, 200, 150)).setTo(8.0f);  // the target
  depth(cv::Rect(50, 50, 5, 5)).setTo(8.2f);        // a speck in empty space, 25 px
  depth(cv::Rect(250, 200, 4, 4)).setTo(7.0f);      // a 16 px blob 1 m in front of the target
  const DepthOutlierStats stats = RemoveDepthOutliers(depth, DepthOutlierConfig{});
  EXPECT_EQ(stats.removed_small, 25 + 16);
  EXPECT_EQ(stats.removed_far, 0);
  EXPECT_NEAR(stats.median_depth, 8.0, 1e-6);
  EXPECT_EQ(depth.at<float>(52, 52), 0.0f);
  EXPECT_EQ(depth.at<float>(201, 251), 0.0f);
  EXPECT_EQ(cv::countNonZero(depth), 200 * 150 - 16);
}

TEST(DepthOutliersTest, RemovesLargeSurfacesFarFromTheMedianDepth) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(200, 150, 200, 150)).setTo(8.0f);
  depth(cv::Rect(10, 10, 30, 30)).setTo(20.0f);   // 900 px, but 2.5 times the range
  depth(cv::Rect(500, 10, 30, 30)).setTo(10.0f);  // within half the median: kept
  const DepthOutlierStats stats = RemoveDepthOutliers(depth, DepthOutlierConfig{});
  EXPECT_EQ(stats.removed_small, 0);
  EXPECT_EQ(stats.removed_far, 900);
  EXPECT_EQ(depth.at<float>(20, 20), 0.0f);
  EXPECT_EQ(depth.at<float>(20, 510), 10.0f);
}

TEST(DepthOutliersTest, SparseLidarRowsFormOneSurface) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(200, 150, 200, 150)).setTo(30.0f);
  for (int v = 151; v < 300; v += 2) depth.row(v).setTo(0.0f);  // every second row missing
  // A 7-pixel-wide column of 20 rows: 10 pixels per row on 10 rows, 70 pixels in all, bridged
  // across the missing rows into one surface.
  depth(cv::Rect(50, 50, 7, 20)).setTo(30.0f);
  for (int v = 51; v < 70; v += 2) depth.row(v).setTo(0.0f);
  const int before = cv::countNonZero(depth);
  const DepthOutlierStats stats = RemoveDepthOutliers(depth, DepthOutlierConfig{});
  EXPECT_EQ(stats.removed_small, 0);
  EXPECT_EQ(cv::countNonZero(depth), before);
  DepthOutlierConfig no_gaps;
  no_gaps.gap_pixels = 0;  // every row is then its own surface of 7 pixels
  const DepthOutlierStats split = RemoveDepthOutliers(depth, no_gaps);
  EXPECT_EQ(split.removed_small, 70);
}

TEST(DepthOutliersTest, BadConfigThrows) {
  cv::Mat depth(4, 4, CV_32FC1, cv::Scalar(1.0f));
  DepthOutlierConfig config;
  config.max_relative_deviation = 0.0;
  EXPECT_THROW(RemoveDepthOutliers(depth, config), std::invalid_argument);
  cv::Mat bytes(4, 4, CV_8UC1);
  EXPECT_THROW(RemoveDepthOutliers(bytes, DepthOutlierConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
