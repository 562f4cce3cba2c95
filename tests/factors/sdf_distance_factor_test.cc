#include "ncslam/factors/sdf_distance_factor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/variable.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

using Sdf = std::function<double(const Eigen::Vector3d&)>;

std::array<double, factors::kCellCorners> CornerValues(const Sdf& sdf, const Eigen::Vector3i& base,
                                                       double h) {
  std::array<double, factors::kCellCorners> s;
  for (int c = 0; c < factors::kCellCorners; ++c) {
    s[c] = sdf(h * (base + factors::CellCornerOffset(c)).cast<double>());
  }
  return s;
}

// The plane z_obj = 0, positive on the +z side, and a camera on that side looking straight at it
// from 1.2 m (camera z = -obj z), rolled about its axis.
double PlaneSdf(const Eigen::Vector3d& x_obj) { return x_obj.z(); }
SE3 FrontalCamera(double range) {
  const Eigen::Matrix3d R_cam_obj = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
  const Eigen::Vector3d c_obj(0.1, -0.2, range);
  return SE3(R_cam_obj, -R_cam_obj * c_obj);
}

TEST(SdfDistanceFactor, RayLabelsOfAFrontalPlane) {
  const double h = 0.05, truncation = 0.05, d = 1.2;
  const SE3 T_cam_obj = FrontalCamera(d);
  auto residual = [&](const Eigen::Vector3d& p_cam, double label) {
    const Eigen::Vector3i base = factors::CellOf(T_cam_obj.Inverse() * p_cam, h);
    return SdfDistanceFactor::Residual(T_cam_obj, CornerValues(PlaneSdf, base, h), base, h, p_cam,
                                       label);
  };
  // The optical axis meets the plane frontally: the label is the field's value exactly, in
  // front of the surface (positive) and behind it (negative).
  for (double delta : {0.04, 0.013, 0.0, -0.021, -0.05}) {
    const double z = d - delta;
    const double label = SdfDistanceFactor::RayLabel(d, z, truncation);
    EXPECT_NEAR(label, delta, 1e-15);
    EXPECT_LT(std::abs(residual(Eigen::Vector3d(0, 0, z), label)), 1e-12) << "delta " << delta;
  }
  // Beyond the band the caller's label is clamped; the (untruncated) field is not.
  EXPECT_EQ(SdfDistanceFactor::RayLabel(d, d - 0.2, truncation), truncation);
  EXPECT_EQ(SdfDistanceFactor::RayLabel(d, d + 0.2, truncation), -truncation);
  EXPECT_NEAR(residual(Eigen::Vector3d(0, 0, d - 0.2), truncation), 0.2 - truncation, 1e-12);
  // Off the axis, at angle theta, the distance along the ray over-states the true one by
  // 1 / cos(theta) (the projective approximation the header documents).
  const Eigen::Vector3d ray = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const double range = d / ray.z(), delta = 0.03;
  EXPECT_NEAR(residual((range - delta) * ray,
                       SdfDistanceFactor::RayLabel(range, range - delta, truncation)),
              delta * (ray.z() - 1.0), 1e-12);
}

TEST(SdfDistanceFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(70);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 0.03;
  for (int trial = 0; trial < 30; ++trial) {
    FactorGraph graph;
    const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 2.0);
    graph.AddPose(PoseKey(2), T_cam_obj);
    const Eigen::Vector3d x_obj(u(rng), u(rng), u(rng));
    const Eigen::Vector3d jitter = (trial % 3 == 0 ? 0.7 * h : 0.0) * test::RandomUnit(rng);
    const Eigen::Vector3i base = factors::CellOf(x_obj + jitter, h);
    const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
    for (Key key : keys) {
      graph.AddVariable(
          key, std::make_unique<VectorVariable>(Eigen::VectorXd::Constant(1, 0.1 * u(rng))));
    }
    SdfDistanceFactor factor(PoseKey(2), keys, base, h, T_cam_obj * x_obj, 0.04 * u(rng),
                             NoiseModel::Isotropic(1, 0.002));
    EXPECT_EQ(factor.keys()[0], PoseKey(2));
    test::ExpectJacobiansMatch(factor, graph);
  }
}

// The label shifts the surface factor's residual and nothing else: same cost, minus the label.
TEST(SdfDistanceFactor, IsTheSurfaceFactorMinusTheLabel) {
  std::mt19937 rng(71);
  const double h = 0.04;
  const Sdf sphere = [](const Eigen::Vector3d& x) { return x.norm() - 0.5; };
  for (int k = 0; k < 20; ++k) {
    const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 2.0);
    const Eigen::Vector3d x_obj = 0.55 * test::RandomUnit(rng);
    const Eigen::Vector3i base = factors::CellOf(x_obj, h);
    const auto s = CornerValues(sphere, base, h);
    const Eigen::Vector3d p_cam = T_cam_obj * x_obj;
    EXPECT_NEAR(SdfDistanceFactor::Residual(T_cam_obj, s, base, h, p_cam, 0.03),
                SdfSurfaceFactor::Residual(T_cam_obj, s, base, h, p_cam) - 0.03, 1e-15);
  }
}

struct FieldFit {
  double rms_on_plane = 0.0;   // metres: the recovered SDF on the true surface
  double rms_off_plane = 0.0;  // metres: its error 2 cm in front of and behind it
};

// The pose is known (fixed) and the field free, started 3 cm off the truth everywhere: 600 rays
// of a frontal camera at 3 m (within 1.6 degrees of the axis, so along-ray and true distance
// agree to 0.02 mm), depth noise 2 mm, 20% of the rays with gross depth errors 1.5-8 cm short
// (flying pixels); 8 samples per ray in the truncation band around the measured depth.
FieldFit FitPlaneField(bool robust) {
  std::mt19937 rng(72);
  std::uniform_real_distribution<double> lateral(-0.06, 0.06), outlier_error(0.015, 0.08);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::bernoulli_distribution is_outlier(0.2);
  const double h = 0.03, truncation = 0.06, sigma = 0.002, offset = 0.03;
  std::uniform_real_distribution<double> band(-truncation, truncation);
  const SE3 T_cam_obj = FrontalCamera(3.0);
  const SE3 T_obj_cam = T_cam_obj.Inverse();
  const Eigen::Vector3d c_obj = T_obj_cam.translation();

  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_cam_obj);
  graph.SetFixed(PoseKey(0));
  NoiseModel noise_model = NoiseModel::Isotropic(1, sigma);
  if (robust) noise_model = noise_model.Robust(RobustKernel::Huber(1.345));
  for (int k = 0; k < 600; ++k) {
    const Eigen::Vector3d surface_obj(c_obj.x() + lateral(rng), c_obj.y() + lateral(rng), 0.0);
    const Eigen::Vector3d p_surface = T_cam_obj * surface_obj;
    const Eigen::Vector3d ray = p_surface.normalized();
    const double d = p_surface.norm() + (is_outlier(rng) ? -outlier_error(rng) : noise(rng));
    for (int j = 0; j < 8; ++j) {
      const double z = d + band(rng);
      const Eigen::Vector3d p_sample = z * ray;
      const Eigen::Vector3i base = factors::CellOf(T_obj_cam * p_sample, h);
      const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
      const auto truth = CornerValues(PlaneSdf, base, h);
      for (int c = 0; c < factors::kCellCorners; ++c) {
        if (graph.HasVariable(keys[c])) continue;
        graph.AddVariable(keys[c], std::make_unique<VectorVariable>(
                                       Eigen::VectorXd::Constant(1, truth[c] + offset)));
      }
      graph.AddFactor(std::make_unique<SdfDistanceFactor>(
          PoseKey(0), keys, base, h, p_sample, SdfDistanceFactor::RayLabel(d, z, truncation),
          noise_model));
    }
  }
  const SolveReport report = CeresBackend().Solve(graph);
  EXPECT_TRUE(report.usable) << report.message;

  // The recovered field, interpolated, on a grid of points over the middle of the patch.
  auto field = [&](const Eigen::Vector3d& x_obj) {
    const Eigen::Vector3i base = factors::CellOf(x_obj, h);
    const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
    std::array<double, factors::kCellCorners> s;
    for (int c = 0; c < factors::kCellCorners; ++c) {
      s[c] = graph.Get<VectorVariable>(keys[c]).value()[0];
    }
    return SdfSurfaceFactor::Residual(T_cam_obj, s, base, h, T_cam_obj * x_obj);
  };
  double on = 0.0, off = 0.0;
  int n = 0;
  for (double x = -0.04; x <= 0.04; x += 0.005) {
    for (double y = -0.04; y <= 0.04; y += 0.005) {
      const Eigen::Vector3d x_obj(c_obj.x() + x, c_obj.y() + y, 0.0);
      on += std::pow(field(x_obj), 2);
      for (double dz : {-0.02, 0.02})
        off += std::pow(field(x_obj + Eigen::Vector3d(0, 0, dz)) - dz, 2);
      ++n;
    }
  }
  return {std::sqrt(on / n), std::sqrt(off / (2 * n))};
}

TEST(SdfDistanceFactor, RecoversAFieldOffsetDespiteOutliers) {
  const FieldFit robust = FitPlaneField(true);
  const FieldFit plain = FitPlaneField(false);
  // From 3 cm to about Huber's bias under one-sided outliers: over seeds 1-10 at most 1.4 mm on
  // the surface and 1.1 mm off it.
  EXPECT_LT(robust.rms_on_plane, 0.002);
  EXPECT_LT(robust.rms_off_plane, 0.0015);
  // Least squares pulls the surface towards the camera by the outliers' share (6-8 mm).
  EXPECT_GT(plain.rms_on_plane, 3.0 * robust.rms_on_plane);
  EXPECT_GT(plain.rms_on_plane, 0.005);
}

TEST(SdfDistanceFactor, ConstructorAndRayLabelValidate) {
  const Eigen::Vector3i base(-1, 4, 0);
  const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
  const Eigen::Vector3d p(0.1, 0.2, 1.0);
  const NoiseModel noise = NoiseModel::Isotropic(1, 0.002);
  EXPECT_NO_THROW(SdfDistanceFactor(PoseKey(0), keys, base, 0.02, p, 0.01, noise));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto expect_throw = [&](double h, const Eigen::Vector3d& p_cam, double label, const NoiseModel& n,
                          const std::string& what) {
    try {
      SdfDistanceFactor(PoseKey(0), keys, base, h, p_cam, label, n);
      ADD_FAILURE() << "no exception for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("SdfDistanceFactor"), std::string::npos) << e.what();
    }
  };
  expect_throw(0.02, p, nan, noise, "a NaN label");
  expect_throw(0.02, p, inf, noise, "an infinite label");
  expect_throw(0.02, Eigen::Vector3d(nan, 0, 1), 0.01, noise, "a NaN point");
  expect_throw(0.0, p, 0.01, noise, "a zero voxel size");
  expect_throw(-1.0, p, 0.01, noise, "a negative voxel size");
  expect_throw(inf, p, 0.01, noise, "an infinite voxel size");
  expect_throw(0.02, p, 0.01, NoiseModel::Unit(2), "a 2-D noise model");
  EXPECT_THROW(SdfDistanceFactor::Residual(SE3(), {}, base, 0.02, p, nan), std::invalid_argument);
  EXPECT_THROW(SdfDistanceFactor::RayLabel(1.0, 0.9, 0.0), std::invalid_argument);
  EXPECT_THROW(SdfDistanceFactor::RayLabel(1.0, 0.9, -0.1), std::invalid_argument);
  EXPECT_THROW(SdfDistanceFactor::RayLabel(nan, 0.9, 0.05), std::invalid_argument);
  EXPECT_THROW(SdfDistanceFactor::RayLabel(1.0, inf, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
