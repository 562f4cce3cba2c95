#include "ncslam/frontends/descriptor_matching.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

// Frame j is frame i's image shifted by (12, 7) pixels, the same plane depth everywhere.
TEST(DescriptorMatchingTest, MatchesAShiftedImageForEveryDetector) {
  const cv::Mat depth = test::PlaneDepth(Eigen::Vector3d(0, 0, 1), 4.0);
  const cv::Mat image_i = test::TexturedImage(21);
  cv::Mat image_j(image_i.size(), image_i.type(), cv::Scalar::all(0));
  image_i(cv::Rect(0, 0, test::kWidth - 12, test::kHeight - 7))
      .copyTo(image_j(cv::Rect(12, 7, test::kWidth - 12, test::kHeight - 7)));
  const RgbdFrame frame_i = test::MakeFrame(depth, image_i);
  const RgbdFrame frame_j = test::MakeFrame(depth, image_j);
  for (const FeatureDetector detector :
       {FeatureDetector::kOrb, FeatureDetector::kAkaze, FeatureDetector::kSift}) {
    FeatureConfig config;
    config.detector = detector;
    const FrameFeatures f_i = ExtractFeatures(frame_i, Preprocess(frame_i, {}), config);
    const FrameFeatures f_j = ExtractFeatures(frame_j, Preprocess(frame_j, {}), config);
    const std::vector<DescriptorMatch> matches = MatchFeatures(f_i, f_j, MatchConfig{});
    const std::string name = FeatureDetectorName(detector);
    ASSERT_GT(matches.size(), 50u) << name;
    int correct = 0;
    for (size_t m = 0; m < matches.size(); ++m) {
      if (m > 0) {
        EXPECT_GE(matches[m].distance, matches[m - 1].distance);
      }
      const cv::Point2f shift = f_j.keypoints[matches[m].j].pt - f_i.keypoints[matches[m].i].pt;
      correct += std::hypot(shift.x - 12.0f, shift.y - 7.0f) < 1.5f ? 1 : 0;
    }
    EXPECT_GT(correct, 0.9 * matches.size()) << name;
    // Lifted to 3D: the pairs' points lie on the plane, shifted by the pixel shift.
    const std::vector<PointMatch> pairs = ToPointMatches(f_i, f_j, matches);
    ASSERT_EQ(pairs.size(), matches.size());
    EXPECT_EQ(pairs[0].p_i, f_i.p_cam[matches[0].i]);
    EXPECT_EQ(pairs[0].n_j, f_j.n_cam[matches[0].j]);
  }
}

cv::Mat Rows(std::initializer_list<std::initializer_list<uchar>> rows) {
  cv::Mat m(static_cast<int>(rows.size()), 4, CV_8UC1, cv::Scalar(0));
  int r = 0;
  for (const auto& row : rows) {
    int c = 0;
    for (uchar x : row) m.at<uchar>(r, c++) = x;
    ++r;
  }
  return m;
}

TEST(DescriptorMatchingTest, RatioTestDropsAmbiguousMatches) {
  // i0 has two equally good partners in j (j0, j1): ambiguous. i1's best (j2) is unique.
  const cv::Mat d_i = Rows({{0x0F, 0, 0, 0}, {0xF0, 0xFF, 0, 0}});
  const cv::Mat d_j = Rows({{0x0F, 0, 0, 0}, {0x0F, 0, 0, 0}, {0xF0, 0xFF, 0, 1}});
  MatchConfig config;
  const std::vector<DescriptorMatch> matches = MatchDescriptors(d_i, d_j, config);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].i, 1);
  EXPECT_EQ(matches[0].j, 2);
  EXPECT_EQ(matches[0].distance, 1.0f);  // Hamming: one bit
}

TEST(DescriptorMatchingTest, MutualCheckDropsOneSidedMatches) {
  // j0 is the best for both i0 and i1, but j0's best is i1: i0 -> j0 is not mutual.
  const cv::Mat d_i = Rows({{0xFF, 0x0F, 0, 0}, {0xFF, 0xFF, 0, 0}});
  const cv::Mat d_j = Rows({{0xFF, 0xFF, 0x01, 0}, {0, 0, 0xFF, 0xFF}});
  MatchConfig config;
  config.ratio = 1.0;
  std::vector<DescriptorMatch> matches = MatchDescriptors(d_i, d_j, config);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].i, 1);
  EXPECT_EQ(matches[0].j, 0);
  config.mutual_check = false;
  matches = MatchDescriptors(d_i, d_j, config);
  EXPECT_EQ(matches.size(), 2u);
}

TEST(DescriptorMatchingTest, FloatDescriptorsUseL2AndTypesMustAgree) {
  cv::Mat d_i = (cv::Mat_<float>(2, 2) << 0, 0, 10, 10);
  cv::Mat d_j = (cv::Mat_<float>(2, 2) << 10, 11, 0, 1);
  const std::vector<DescriptorMatch> matches = MatchDescriptors(d_i, d_j, MatchConfig{});
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_FLOAT_EQ(matches[0].distance, 1.0f);
  EXPECT_EQ(matches[0].i + matches[0].j, 1);
  EXPECT_THROW(MatchDescriptors(d_i, Rows({{1, 2, 3, 4}}), MatchConfig{}), std::invalid_argument);
  EXPECT_TRUE(MatchDescriptors(cv::Mat(), d_j, MatchConfig{}).empty());
}

}  // namespace
}  // namespace ncslam
