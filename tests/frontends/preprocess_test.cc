#include "ncslam/frontends/preprocess.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

TEST(PreprocessTest, GivenMaskIsRespected) {
  const cv::Mat depth = test::PlaneDepth(Eigen::Vector3d(0, 0, 1), 5.0);
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(100, 100, 200, 100)).setTo(255);
  const PreprocessedFrame pre = Preprocess(test::MakeFrame(depth, cv::Mat(), mask), {});
  EXPECT_EQ(pre.num_points, 200 * 100);
  EXPECT_EQ(cv::countNonZero(pre.mask), 200 * 100);
  EXPECT_EQ(cv::countNonZero(pre.mask != mask), 0);
  EXPECT_EQ(cv::countNonZero(pre.depth), 200 * 100);  // no depth outside the given mask
  EXPECT_EQ(pre.depth.at<float>(50, 50), 0.0f);
  EXPECT_EQ(pre.stats.removed_range, depth.total() - 200 * 100);
  // The centroid of the rectangle's points: u in [100, 299], v in [100, 199] at z = 5.
  const Eigen::Vector3d expected = BackProject(test::TestK(), 199.5, 149.5, 5.0);
  EXPECT_LT((pre.centroid_cam - expected).norm(), 1e-4);
}

// A wing at 3 m (1 cm of noise) over the body at 10 m (9 cm), the wing on most pixels: the far
// part's depth and noise are reported apart from the frame's one estimate (the wing's), for the
// match thresholds.
TEST(PreprocessTest, ReportsTheDepthAndNoiseOfTheFarPart) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  cv::Mat wing(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(3.0f));
  cv::Mat body(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(10.0f));
  test::AddNoise(wing, 0.01, 5);
  test::AddNoise(body, 0.09, 6);
  wing(cv::Rect(200, 100, 300, 300)).copyTo(depth(cv::Rect(200, 100, 300, 300)));
  body(cv::Rect(60, 100, 130, 300)).copyTo(depth(cv::Rect(60, 100, 130, 300)));
  const PreprocessedFrame pre = Preprocess(test::MakeFrame(depth), {});
  EXPECT_LT(pre.stats.depth_noise, 0.02);
  EXPECT_NEAR(pre.stats.far_depth, 10.0, 0.3);
  EXPECT_NEAR(pre.stats.far_depth_noise, 0.09, 0.015);
  EXPECT_LT(pre.stats.median_depth, 3.5);
}

TEST(PreprocessTest, GivenMaskWithoutDepthIsNotTarget) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(100, 100, 100, 100)).setTo(5.0f);
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(100, 100, 300, 100)).setTo(255);  // reaches beyond the depth
  const PreprocessedFrame pre = Preprocess(test::MakeFrame(depth, cv::Mat(), mask), {});
  EXPECT_EQ(pre.mask.at<uchar>(150, 150), 255);
  EXPECT_EQ(pre.mask.at<uchar>(150, 350), 0);
  EXPECT_EQ(cv::countNonZero(pre.mask), 100 * 100);
}

TEST(PreprocessTest, MaskIsDerivedFromValidDepthWithoutGivenMask) {
  // A sphere in empty space, sensed on every second row (lidar): the mask is the whole disk.
  const Eigen::Vector3d c(0.0, 0.0, 10.0);
  cv::Mat depth = test::SphereDepth(c, 2.0);
  const int disk = cv::countNonZero(depth);
  for (int v = 1; v < test::kHeight; v += 2) depth.row(v).setTo(0.0f);
  const PreprocessedFrame pre = Preprocess(test::MakeFrame(depth), {});
  EXPECT_NEAR(cv::countNonZero(pre.mask), disk, 0.03 * disk);
  EXPECT_EQ(pre.mask.at<uchar>(239, 319), 255);  // a missing row inside the disk
  EXPECT_EQ(pre.mask.at<uchar>(10, 10), 0);
  EXPECT_NEAR(pre.num_points, disk / 2, 0.02 * disk);
  // The centroid of the visible cap lies on the optical axis in front of the centre.
  EXPECT_NEAR(pre.centroid_cam.x(), 0.0, 0.01);
  EXPECT_NEAR(pre.centroid_cam.y(), 0.0, 0.02);
  EXPECT_GT(pre.centroid_cam.z(), 8.0);
  EXPECT_LT(pre.centroid_cam.z(), 10.0);
  EXPECT_GT(pre.stats.with_normal, 0.95 * pre.num_points);
}

TEST(PreprocessTest, RemovesFlyingPixelsOutliersAndOutOfRangeDepth) {
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  depth(cv::Rect(100, 100, 200, 200)).setTo(4.0f);
  depth(cv::Rect(301, 100, 200, 200)).setTo(5.5f);
  depth(cv::Rect(300, 100, 1, 200)).setTo(4.75f);  // flying pixels between the two
  depth(cv::Rect(20, 20, 3, 3)).setTo(4.1f);       // a speck
  depth.at<float>(400, 600) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(401, 600) = 500.0f;  // beyond max_depth
  const PreprocessedFrame pre = Preprocess(test::MakeFrame(depth), {});
  EXPECT_EQ(pre.stats.removed_range, 1);  // NaN is "no measurement", not a removal
  EXPECT_EQ(pre.stats.removed_flying, 200);
  EXPECT_EQ(pre.stats.removed_small, 9);
  EXPECT_EQ(pre.num_points, 2 * 200 * 200);
  for (int v = 100; v < 300; v += 11) EXPECT_EQ(pre.depth.at<float>(v, 300), 0.0f);
  EXPECT_FLOAT_EQ(pre.depth.at<float>(150, 299), 4.0f);
  EXPECT_FLOAT_EQ(pre.depth.at<float>(150, 301), 5.5f);
  // Points and normals are consistent with the depth.
  const Eigen::Vector3d p = test::At(pre.points, 150, 150);
  EXPECT_LT((p - BackProject(test::TestK(), 150, 150, 4.0)).norm(), 1e-5);
  EXPECT_LT(test::AngleDeg(test::At(pre.normals, 150, 150), Eigen::Vector3d(0, 0, -1)), 1e-3);
}

TEST(PreprocessTest, EmptyDepthGivesAnEmptyTarget) {
  const cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(0.0f));
  const PreprocessedFrame pre = Preprocess(test::MakeFrame(depth), {});
  EXPECT_EQ(pre.num_points, 0);
  EXPECT_EQ(cv::countNonZero(pre.mask), 0);
  EXPECT_EQ(pre.centroid_cam, Eigen::Vector3d::Zero());
  EXPECT_TRUE(ExtractCloud(pre).p_cam.empty());
}

TEST(PreprocessTest, BadInputThrows) {
  RgbdFrame frame = test::MakeFrame(cv::Mat(10, 10, CV_16UC1, cv::Scalar(1)));
  EXPECT_THROW(Preprocess(frame, {}), std::invalid_argument);
  frame = test::MakeFrame(cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f)), cv::Mat(),
                          cv::Mat(5, 5, CV_8UC1, cv::Scalar(255)));
  EXPECT_THROW(Preprocess(frame, {}), std::invalid_argument);
  PreprocessConfig config;
  config.max_depth = 0.0;
  EXPECT_THROW(Preprocess(test::MakeFrame(cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f))), config),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
