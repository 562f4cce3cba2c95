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

DepthOutlierConfig FarSurfacesRemoved() {
  DepthOutlierConfig config;
  config.remove_far_surfaces = true;
  return config;
}

TEST(DepthOutliersTest, RemovesLargeSurfacesFarFromTheTargetWhenAsked) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(200, 150, 200, 150)).setTo(8.0f);
  depth(cv::Rect(10, 10, 30, 30)).setTo(20.0f);   // 900 px, but 2.5 times the range
  depth(cv::Rect(500, 10, 30, 30)).setTo(10.0f);  // within half the median: kept
  cv::Mat by_default = depth.clone();
  const DepthOutlierStats stats = RemoveDepthOutliers(depth, FarSurfacesRemoved());
  EXPECT_EQ(stats.removed_small, 0);
  EXPECT_EQ(stats.removed_far, 900);
  EXPECT_EQ(depth.at<float>(20, 20), 0.0f);
  EXPECT_EQ(depth.at<float>(20, 510), 10.0f);
  // Off by default: in space only the target returns depth.
  EXPECT_EQ(RemoveDepthOutliers(by_default, DepthOutlierConfig{}).removed_far, 0);
  EXPECT_EQ(by_default.at<float>(20, 20), 20.0f);
}

TEST(DepthOutliersTest, KeepsAWingThatOccludesTheBodyFarInFrontOfIt) {
  // The body at 10 m and, in front of it, a wing at 3 m that covers more pixels (the median of
  // all pixels is on the wing): 7 m apart in depth, 5 pixels apart in the image (the occlusion
  // band). Both are the target; a per-pixel median test removed the body.
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(100, 100, 100, 100)).setTo(10.0f);  // body, 10000 px
  depth(cv::Rect(205, 100, 150, 100)).setTo(3.0f);   // wing, 15000 px
  depth(cv::Rect(500, 400, 30, 30)).setTo(20.0f);    // something else, apart from both
  const DepthOutlierStats stats = RemoveDepthOutliers(depth, FarSurfacesRemoved());
  EXPECT_EQ(stats.removed_far, 900);
  EXPECT_EQ(depth.at<float>(150, 150), 10.0f);
  EXPECT_EQ(depth.at<float>(150, 250), 3.0f);
  EXPECT_EQ(depth.at<float>(410, 510), 0.0f);
  EXPECT_NEAR(stats.median_depth, 3.0, 1e-6);  // of what is kept
  // Farther apart in the image than touch_pixels, the body is another object.
  cv::Mat apart(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  apart(cv::Rect(100, 100, 100, 100)).setTo(10.0f);
  apart(cv::Rect(220, 100, 150, 100)).setTo(3.0f);
  EXPECT_EQ(RemoveDepthOutliers(apart, FarSurfacesRemoved()).removed_far, 10000);
}

TEST(DepthOutliersTest, NeverCutsOneSurface) {
  // One slanted surface from 4 m to 12 m (within the connection rule from pixel to pixel):
  // far from its median at both ends, but one surface, so all of it stays.
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  for (int u = 100; u < 500; ++u) {
    depth(cv::Rect(u, 100, 1, 200)).setTo(4.0f + 8.0f * (u - 100) / 400.0f);
  }
  const int before = cv::countNonZero(depth);
  const DepthOutlierStats stats = RemoveDepthOutliers(depth, FarSurfacesRemoved());
  EXPECT_EQ(stats.removed_far, 0);
  EXPECT_EQ(cv::countNonZero(depth), before);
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
  config = DepthOutlierConfig{};
  config.touch_pixels = -1;
  EXPECT_THROW(RemoveDepthOutliers(depth, config), std::invalid_argument);
  cv::Mat bytes(4, 4, CV_8UC1);
  EXPECT_THROW(RemoveDepthOutliers(bytes, DepthOutlierConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
