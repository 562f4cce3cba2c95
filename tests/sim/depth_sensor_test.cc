#include "ncslam/sim/depth_sensor.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "tests/sim/sim_test_util.h"

namespace ncslam::sim {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kFx = 300.0;

// A fronto-parallel target filling the image at depth z, seen head-on; the image is random
// grey noise (rich texture) or one flat grey (none).
RenderedFrame MakeFlatFrame(double z, bool textured) {
  RenderedFrame frame;
  frame.width = kWidth;
  frame.height = kHeight;
  frame.K << kFx, 0.0, 0.5 * (kWidth - 1), 0.0, kFx, 0.5 * (kHeight - 1), 0.0, 0.0, 1.0;
  const std::size_t n = static_cast<std::size_t>(kWidth) * kHeight;
  frame.depth.assign(n, static_cast<float>(z));
  frame.mask.assign(n, 255);
  frame.incidence_cos.assign(n, 1.0f);
  frame.rgb.assign(3 * n, 128);
  if (textured) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> grey(0, 255);
    for (std::size_t i = 0; i < n; ++i) {
      const auto g = static_cast<std::uint8_t>(grey(rng));
      frame.rgb[3 * i] = frame.rgb[3 * i + 1] = frame.rgb[3 * i + 2] = g;
    }
  }
  return frame;
}

struct ErrorStats {
  int count = 0;
  double mean = 0.0;
  double std = 0.0;
};

// Statistics of (measured - ideal) over the pixels with a return; `range` compares distances
// along the ray instead of z.
ErrorStats Errors(const RenderedFrame& frame, const std::vector<float>& measured, bool range) {
  const Eigen::Matrix3d K_inv = frame.K.inverse();
  double sum = 0.0, sum_sq = 0.0;
  int count = 0;
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * frame.width + u;
      if (measured[i] <= 0.0f) continue;
      const double scale = range ? (K_inv * Eigen::Vector3d(u, v, 1.0)).norm() : 1.0;
      const double error = (static_cast<double>(measured[i]) - frame.depth[i]) * scale;
      sum += error;
      sum_sq += error * error;
      ++count;
    }
  }
  ErrorStats stats;
  stats.count = count;
  if (count > 1) {
    stats.mean = sum / count;
    stats.std = std::sqrt((sum_sq - count * stats.mean * stats.mean) / (count - 1));
  }
  return stats;
}

double ReturnFraction(const std::vector<float>& depth) {
  int returns = 0;
  for (float z : depth) returns += z > 0.0f;
  return static_cast<double>(returns) / depth.size();
}

TEST(DepthSensor, SensorNamesRoundTripAndUnknownNamesAreRejected) {
  for (SensorKind kind :
       {SensorKind::kIdeal, SensorKind::kStereo, SensorKind::kLidar, SensorKind::kAuto}) {
    EXPECT_EQ(ParseSensorKind(SensorKindName(kind)), kind);
  }
  EXPECT_EQ(ParseSensorKind("lidar"), SensorKind::kLidar);
  try {
    ParseSensorKind("sonar");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    for (const char* name : {"sonar", "ideal", "stereo", "lidar", "auto"}) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

TEST(DepthSensor, IdealReturnsTheRenderedDepth) {
  const RenderedFrame frame = MakeFlatFrame(7.0, false);
  std::vector<float> depth;
  EXPECT_EQ(ApplyDepthSensor(SensorKind::kIdeal, {}, frame, kFx, 1, &depth), SensorKind::kIdeal);
  EXPECT_EQ(depth, frame.depth);
}

TEST(DepthSensor, StereoNoiseIsUnbiasedWithTheDisparityModelsSigma) {
  const DepthSensorParams params;
  for (double z : {2.0, 4.0, 8.0}) {
    const RenderedFrame frame = MakeFlatFrame(z, true);
    std::vector<float> depth;
    ASSERT_EQ(ApplyDepthSensor(SensorKind::kStereo, params, frame, kFx, 3, &depth),
              SensorKind::kStereo);
    const ErrorStats stats = Errors(frame, depth, false);
    const double sigma = z * z * params.stereo_sigma_disparity / (kFx * params.stereo_baseline);
    ASSERT_GT(stats.count, 0.99 * kWidth * kHeight) << "textured, head-on: no holes";
    EXPECT_NEAR(stats.std, sigma, 0.1 * sigma) << "z = " << z;
    EXPECT_LT(std::abs(stats.mean), 4.0 * sigma / std::sqrt(stats.count)) << "z = " << z;
  }
}

TEST(DepthSensor, StereoHasHolesAtGrazingAngles) {
  RenderedFrame frame = MakeFlatFrame(4.0, true);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth / 2; ++u) frame.incidence_cos[v * kWidth + u] = 0.1f;  // ~84 deg
  }
  std::vector<float> depth;
  ApplyDepthSensor(SensorKind::kStereo, {}, frame, kFx, 3, &depth);
  int left = 0, right = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) (u < kWidth / 2 ? left : right) += depth[v * kWidth + u] > 0;
  }
  EXPECT_EQ(left, 0);
  EXPECT_GT(right, 0.99 * kWidth * kHeight / 2);
}

TEST(DepthSensor, StereoHasHolesWhereTheImageHasNoTexture) {
  std::vector<float> depth;
  ApplyDepthSensor(SensorKind::kStereo, {}, MakeFlatFrame(4.0, false), kFx, 3, &depth);
  EXPECT_EQ(ReturnFraction(depth), 0.0);
  ApplyDepthSensor(SensorKind::kStereo, {}, MakeFlatFrame(4.0, true), kFx, 3, &depth);
  EXPECT_GT(ReturnFraction(depth), 0.99);
}

TEST(DepthSensor, StereoSeesLittleOfARenderedPlainPlane) {
  // A uniformly lit plain plane renders (nearly) flat grey: block matching has nothing to hold.
  const Renderer renderer(test::MakeModel(test::MakeQuad(10.0)));
  const PinholeCamera camera = PinholeCamera::FromFov(160, 120, test::DegToRad(60.0));
  RenderSettings settings = test::QuietSettings();
  settings.sun_direction_cam = {0.3, -0.5, -1.0};
  const RenderedFrame frame =
      renderer.Render(camera, SE3(Eigen::Matrix3d::Identity(), {0.0, 0.0, 3.0}), settings);
  ASSERT_GT(ReturnFraction(frame.depth), 0.999);
  std::vector<float> depth;
  ApplyDepthSensor(SensorKind::kStereo, {}, frame, camera.K(0, 0), 3, &depth);
  EXPECT_LT(ReturnFraction(depth), 0.1);
}

TEST(DepthSensor, StereoHasNoReturnsBeyondItsMaximumRange) {
  DepthSensorParams params;
  std::vector<float> depth;
  ApplyDepthSensor(SensorKind::kStereo, params, MakeFlatFrame(params.stereo_max_range + 0.5, true),
                   kFx, 3, &depth);
  EXPECT_EQ(ReturnFraction(depth), 0.0);
  ApplyDepthSensor(SensorKind::kStereo, params, MakeFlatFrame(params.stereo_max_range - 0.5, true),
                   kFx, 3, &depth);
  EXPECT_GT(ReturnFraction(depth), 0.99);
}

TEST(DepthSensor, LidarRangeNoiseSkippedRowsAndDropouts) {
  for (int row_step : {2, 3}) {
    DepthSensorParams params;
    params.lidar_row_step = row_step;
    params.lidar_dropout = 0.2;
    const RenderedFrame frame = MakeFlatFrame(30.0, false);
    std::vector<float> depth;
    ASSERT_EQ(ApplyDepthSensor(SensorKind::kLidar, params, frame, kFx, 9, &depth),
              SensorKind::kLidar);
    int scanned = 0, returns = 0;
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const bool hit = depth[v * kWidth + u] > 0.0f;
        if (v % row_step != 0) {
          ASSERT_FALSE(hit) << "row " << v << " is not scanned with step " << row_step;
        } else {
          ++scanned;
          returns += hit;
        }
      }
    }
    EXPECT_NEAR(1.0 - static_cast<double>(returns) / scanned, params.lidar_dropout, 0.01);
    const ErrorStats range_errors = Errors(frame, depth, true);
    EXPECT_NEAR(range_errors.std, params.lidar_sigma_range, 0.1 * params.lidar_sigma_range);
    EXPECT_LT(std::abs(range_errors.mean),
              4.0 * params.lidar_sigma_range / std::sqrt(range_errors.count));
    // The noise is along the ray: in z it shrinks by z / range towards the image corners.
    const ErrorStats z_errors = Errors(frame, depth, false);
    EXPECT_LT(z_errors.std, 0.99 * range_errors.std);
  }
}

TEST(DepthSensor, LidarHasNoReturnsBeyondItsMaximumRange) {
  const DepthSensorParams params;
  std::vector<float> depth;
  ApplyDepthSensor(SensorKind::kLidar, params, MakeFlatFrame(params.lidar_max_range + 1.0, false),
                   kFx, 3, &depth);
  EXPECT_EQ(ReturnFraction(depth), 0.0);
}

TEST(DepthSensor, AutoChoosesStereoNearAndLidarFar) {
  const DepthSensorParams params;
  for (double z : {5.0, 30.0}) {
    const RenderedFrame frame = MakeFlatFrame(z, true);
    const SensorKind expected =
        z < params.auto_switch_range ? SensorKind::kStereo : SensorKind::kLidar;
    std::vector<float> automatic, direct;
    EXPECT_EQ(ApplyDepthSensor(SensorKind::kAuto, params, frame, kFx, 4, &automatic), expected);
    ApplyDepthSensor(expected, params, frame, kFx, 4, &direct);
    EXPECT_EQ(automatic, direct) << "z = " << z;
  }
  // Only the target's pixels count: near background clutter does not make it stereo.
  RenderedFrame frame = MakeFlatFrame(30.0, true);
  for (std::size_t i = 0; i < frame.depth.size() / 2; ++i) {
    frame.depth[i] = 2.0f;
    frame.mask[i] = 0;
  }
  std::vector<float> depth;
  EXPECT_EQ(ApplyDepthSensor(SensorKind::kAuto, params, frame, kFx, 4, &depth), SensorKind::kLidar);
}

TEST(DepthSensor, NoiseIsDeterministicPerSeed) {
  for (SensorKind kind : {SensorKind::kStereo, SensorKind::kLidar}) {
    const RenderedFrame frame = MakeFlatFrame(6.0, true);
    std::vector<float> a, b, c;
    ApplyDepthSensor(kind, {}, frame, kFx, 11, &a);
    ApplyDepthSensor(kind, {}, frame, kFx, 11, &b);
    ApplyDepthSensor(kind, {}, frame, kFx, 12, &c);
    EXPECT_EQ(a, b) << SensorKindName(kind);
    EXPECT_NE(a, c) << SensorKindName(kind);
  }
}

TEST(DepthSensor, TheOutputMayReplaceTheFramesOwnDepth) {
  RenderedFrame frame = MakeFlatFrame(6.0, true);
  std::vector<float> expected;
  ApplyDepthSensor(SensorKind::kStereo, {}, frame, kFx, 2, &expected);
  ApplyDepthSensor(SensorKind::kStereo, {}, frame, kFx, 2, &frame.depth);
  EXPECT_EQ(frame.depth, expected);
}

TEST(DepthSensor, InvalidInputsAreRejected) {
  const RenderedFrame frame = MakeFlatFrame(4.0, true);
  std::vector<float> depth;
  DepthSensorParams params;
  params.texture_window = 4;
  EXPECT_THROW(ApplyDepthSensor(SensorKind::kStereo, params, frame, kFx, 1, &depth),
               std::invalid_argument);
  params = DepthSensorParams();
  params.lidar_row_step = 0;
  EXPECT_THROW(ApplyDepthSensor(SensorKind::kLidar, params, frame, kFx, 1, &depth),
               std::invalid_argument);
  EXPECT_THROW(ApplyDepthSensor(SensorKind::kStereo, {}, frame, 0.0, 1, &depth),
               std::invalid_argument);
  EXPECT_THROW(ApplyDepthSensor(SensorKind::kStereo, {}, frame, kFx, 1, nullptr),
               std::invalid_argument);
  RenderedFrame broken = frame;
  broken.mask.pop_back();
  EXPECT_THROW(ApplyDepthSensor(SensorKind::kIdeal, {}, broken, kFx, 1, &depth),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::sim
