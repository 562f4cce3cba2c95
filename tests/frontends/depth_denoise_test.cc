#include "ncslam/frontends/depth_denoise.h"

#include <gtest/gtest.h>

#include "tests/frontends/frontend_test_util.h"

namespace ncslam {
namespace {

// Mean and standard deviation of (a - b) over the pixels valid in b, inside `roi`.
std::pair<double, double> ErrorStats(const cv::Mat& a, const cv::Mat& b, const cv::Rect& roi) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (!(b.at<float>(v, u) > 0.0f)) continue;
      const double e = a.at<float>(v, u) - b.at<float>(v, u);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  return {mean, std::sqrt(sum2 / n - mean * mean)};
}

TEST(DepthDenoiseTest, EstimatesTheNoiseOfTheFrame) {
  const cv::Mat truth = test::SphereDepth(Eigen::Vector3d(0.0, 0.0, 6.0), 2.0);
  for (const double sigma : {0.003, 0.02, 0.08}) {
    cv::Mat noisy = truth.clone();
    test::AddNoise(noisy, sigma, 2);
    const std::optional<double> estimate = EstimateDepthNoise(noisy, 200);
    ASSERT_TRUE(estimate.has_value());
    EXPECT_NEAR(*estimate, sigma, 0.1 * sigma);
  }
  EXPECT_FALSE(EstimateDepthNoise(cv::Mat(50, 3, CV_32FC1, cv::Scalar(1.0f)), 200).has_value());
}

// Two surfaces in one frame, a near one with 1 cm of noise and a far one with 9 cm (stereo noise
// grows with z^2): the bands give each its own sigma, where one estimate for the frame gives
// the near one's for both.
TEST(DepthDenoiseTest, EstimatesTheNoisePerDepthBand) {
  cv::Mat near(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(3.0f));
  cv::Mat far(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(10.0f));
  test::AddNoise(near, 0.01, 3);
  test::AddNoise(far, 0.09, 4);
  cv::Mat depth = near.clone();
  far(cv::Rect(0, 0, test::kWidth / 3, test::kHeight))
      .copyTo(depth(cv::Rect(0, 0, test::kWidth / 3, test::kHeight)));
  const std::vector<NoiseBand> bands = EstimateDepthNoiseBands(depth, 200, 4);
  ASSERT_EQ(bands.size(), 4u);
  EXPECT_NEAR(bands.front().sigma, 0.01, 0.002);
  EXPECT_NEAR(bands.back().depth, 10.0, 0.3);
  EXPECT_NEAR(bands.back().sigma, 0.09, 0.015);
  EXPECT_NEAR(NoiseAt(bands, 3.0), 0.01, 0.002);
  EXPECT_NEAR(NoiseAt(bands, 12.0), bands.back().sigma, 1e-12);  // constant beyond the bands
  EXPECT_LT(*EstimateDepthNoise(depth, 200), 0.02);              // the frame's one value
  EXPECT_TRUE(EstimateDepthNoiseBands(cv::Mat(50, 3, CV_32FC1, cv::Scalar(1.0f)), 200, 4).empty());
  EXPECT_DOUBLE_EQ(NoiseAt({}, 5.0), 0.0);
  // The far surface is smoothed by its own sigma: with the bands its error falls well below
  // the 9 cm of noise, with one sigma for the frame (the near one's) it barely does.
  const cv::Rect far_roi(20, 20, test::kWidth / 3 - 40, test::kHeight - 40);
  cv::Mat truth = depth.clone();
  truth(far_roi).setTo(10.0f);
  DepthDenoiseConfig banded, single;
  single.noise_bands = 1;
  const double banded_error = ErrorStats(DenoiseDepth(depth, banded), truth, far_roi).second;
  const double single_error = ErrorStats(DenoiseDepth(depth, single), truth, far_roi).second;
  EXPECT_LT(banded_error, 0.5 * 0.09);
  EXPECT_GT(single_error, 0.8 * 0.09);
}

TEST(DepthDenoiseTest, ReducesNoiseOnASlantedPlaneWithoutBias) {
  const cv::Mat truth = test::PlaneDepth(Eigen::Vector3d(0.3, -0.2, 1.0).normalized(), 8.0);
  cv::Mat noisy = truth.clone();
  test::AddNoise(noisy, 0.05, 3);
  double noise = 0.0;
  const cv::Mat filtered = DenoiseDepth(noisy, DepthDenoiseConfig{}, &noise);
  EXPECT_NEAR(noise, 0.05, 0.005);
  const cv::Rect interior(20, 20, test::kWidth - 40, test::kHeight - 40);
  const auto [mean_before, std_before] = ErrorStats(noisy, truth, interior);
  const auto [mean_after, std_after] = ErrorStats(filtered, truth, interior);
  EXPECT_NEAR(std_before, 0.05, 0.002);
  EXPECT_LT(std_after, 0.3 * std_before);
  EXPECT_LT(std::abs(mean_after), 0.002);
}

TEST(DepthDenoiseTest, KeepsDepthEdgesAndNeverUsesInvalidPixels) {
  // Left half at 5 m, right half at 6 m, a square hole in the left half; noiseless, so the
  // range sigma is its floor, 2 mm.
  cv::Mat depth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(5.0f));
  depth(cv::Rect(320, 0, 320, test::kHeight)).setTo(6.0f);
  depth(cv::Rect(100, 100, 50, 50)).setTo(0.0f);
  const cv::Mat filtered = DenoiseDepth(depth, DepthDenoiseConfig{});
  for (int v = 0; v < test::kHeight; ++v) {
    for (int u = 0; u < test::kWidth; ++u) {
      ASSERT_NEAR(filtered.at<float>(v, u), depth.at<float>(v, u), 1e-5) << u << "," << v;
    }
  }
}

TEST(DepthDenoiseTest, NoisyEdgesAboveTheRangeKernelAreKept) {
  // A 30 cm step at 5 m with 1 cm noise: sigma_r = 2.5 cm, the step is 12 sigma_r.
  cv::Mat truth(test::kHeight, test::kWidth, CV_32FC1, cv::Scalar(5.0f));
  truth(cv::Rect(320, 0, 320, test::kHeight)).setTo(5.3f);
  cv::Mat noisy = truth.clone();
  test::AddNoise(noisy, 0.01, 4);
  const cv::Mat filtered = DenoiseDepth(noisy, DepthDenoiseConfig{});
  const cv::Rect edge_columns(318, 10, 4, test::kHeight - 20);
  const auto [mean, std] = ErrorStats(filtered, truth, edge_columns);
  EXPECT_LT(std::abs(mean), 0.002);  // nothing leaks across the edge
  EXPECT_LT(std, 0.006);
}

TEST(DepthDenoiseTest, FixedRangeKernelScalesWithDepth) {
  // Without estimation, sigma_r = 2 cm + 0.5 cm per metre. A 4 cm step is 0.6 sigma_r at 10 m
  // (sigma_r = 7 cm) and is smoothed; at 0.5 m it is 1.8 sigma_r (sigma_r = 2.25 cm) and
  // mostly kept.
  DepthDenoiseConfig config;
  config.estimate_noise = false;
  auto blur_at = [&](float z) {
    cv::Mat depth(41, 41, CV_32FC1, cv::Scalar(z));
    depth(cv::Rect(21, 0, 20, 41)).setTo(z + 0.04f);
    const cv::Mat filtered = DenoiseDepth(depth, config);
    return filtered.at<float>(20, 20) - z;  // the pixel next to the step
  };
  EXPECT_GT(blur_at(10.0f), 2.0f * blur_at(0.5f));
  EXPECT_GT(blur_at(10.0f), 0.005f);
}

TEST(DepthDenoiseTest, DisabledCopiesAndBadConfigThrows) {
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(1.0f));
  depth.at<float>(5, 5) = 1.5f;
  DepthDenoiseConfig config;
  config.enabled = false;
  EXPECT_EQ(cv::norm(DenoiseDepth(depth, config), depth, cv::NORM_INF), 0.0);
  config.enabled = true;
  config.radius = 0;
  EXPECT_THROW(DenoiseDepth(depth, config), std::invalid_argument);
  EXPECT_THROW(DenoiseDepth(cv::Mat(4, 4, CV_16UC1), DepthDenoiseConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
