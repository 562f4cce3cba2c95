#include "ncslam/factors/sdf_surface_factor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/variable.h"
#include "ncslam/factors/sdf_cell_cost.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

using Sdf = std::function<double(const Eigen::Vector3d&)>;

// A signed distance sampled at the vertices of a cell: the corner values, corner c at
// h * (base + CellCornerOffset(c)).
std::array<double, factors::kCellCorners> CornerValues(const Sdf& sdf, const Eigen::Vector3i& base,
                                                       double h) {
  std::array<double, factors::kCellCorners> s;
  for (int c = 0; c < factors::kCellCorners; ++c) {
    s[c] = sdf(h * (base + factors::CellCornerOffset(c)).cast<double>());
  }
  return s;
}

// Adds the cell's corner variables that the graph lacks, with the field's values there.
void AddCell(FactorGraph& graph, const Sdf& sdf, const Eigen::Vector3i& base, double h,
             bool fixed) {
  const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
  const std::array<double, factors::kCellCorners> s = CornerValues(sdf, base, h);
  for (int c = 0; c < factors::kCellCorners; ++c) {
    if (graph.HasVariable(keys[c])) continue;
    graph.AddVariable(keys[c],
                      std::make_unique<VectorVariable>(Eigen::VectorXd::Constant(1, s[c])));
    graph.SetFixed(keys[c], fixed);
  }
}

// An axis-aligned box of half-sizes `half` centred on the origin (positive outside).
double BoxSdf(const Eigen::Vector3d& x, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = x.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// T_cam_obj of a camera at c_obj looking at target_obj (camera z forward).
SE3 LookAt(const Eigen::Vector3d& c_obj, const Eigen::Vector3d& target_obj) {
  const Eigen::Vector3d z = (target_obj - c_obj).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized();
  Eigen::Matrix3d R_obj_cam;
  R_obj_cam << x, z.cross(x), z;
  const Eigen::Matrix3d R_cam_obj = R_obj_cam.transpose();
  return SE3(R_cam_obj, -R_cam_obj * c_obj);
}

TEST(SdfSurfaceFactor, ZeroOnAPlaneAndTheSignedDistanceOffIt) {
  std::mt19937 rng(60);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double offset = 0.13, h = 0.05;
  const Sdf plane = [&](const Eigen::Vector3d& x) { return n.dot(x) - offset; };
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 2.0);
    // A point on the plane: trilinear interpolation of a linear field is exact.
    Eigen::Vector3d x_obj(u(rng), u(rng), u(rng));
    x_obj -= plane(x_obj) * n;
    const Eigen::Vector3i base = factors::CellOf(x_obj, h);
    const auto s = CornerValues(plane, base, h);
    EXPECT_LT(std::abs(SdfSurfaceFactor::Residual(T_cam_obj, s, base, h, T_cam_obj * x_obj)),
              1e-12);
    // 1.5 cm in front of the surface (outside): +1.5 cm, also when it leaves the cell.
    const Eigen::Vector3d p_front = T_cam_obj * (x_obj + 0.015 * n);
    EXPECT_NEAR(SdfSurfaceFactor::Residual(T_cam_obj, s, base, h, p_front), 0.015, 1e-12);
    const Eigen::Vector3d p_far = T_cam_obj * (x_obj - 0.2 * n);
    EXPECT_NEAR(SdfSurfaceFactor::Residual(T_cam_obj, s, base, h, p_far), -0.2, 1e-12);
  }
  // A sphere of radius 0.5 m: on its surface the residual is the interpolation error, O(h^2).
  const Sdf sphere = [](const Eigen::Vector3d& x) { return x.norm() - 0.5; };
  const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 2.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d x_obj = 0.5 * test::RandomUnit(rng);
    const Eigen::Vector3i base = factors::CellOf(x_obj, h);
    const double r = SdfSurfaceFactor::Residual(T_cam_obj, CornerValues(sphere, base, h), base, h,
                                                T_cam_obj * x_obj);
    EXPECT_LT(std::abs(r), 0.5 * h * h / 0.5) << "point " << x_obj.transpose();
  }
}

TEST(SdfSurfaceFactor, CostAgreesWithResidualAndWhitens) {
  std::mt19937 rng(61);
  const double h = 0.04, sigma = 0.002;
  const Sdf sphere = [](const Eigen::Vector3d& x) { return x.norm() - 0.5; };
  const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 2.0);
  const Eigen::Vector3d x_obj = 0.53 * test::RandomUnit(rng);
  const Eigen::Vector3i base = factors::CellOf(x_obj, h);
  FactorGraph graph;
  graph.AddPose(PoseKey(4), T_cam_obj);
  AddCell(graph, sphere, base, h, false);
  SdfSurfaceFactor factor(PoseKey(4), SdfCornerKeys(base), base, h, T_cam_obj * x_obj,
                          NoiseModel::Isotropic(1, sigma).Robust(RobustKernel::Huber(2.0)));
  EXPECT_EQ(factor.keys().size(), 9u);
  EXPECT_EQ(factor.keys()[0], PoseKey(4));
  EXPECT_EQ(factor.keys()[6], VoxelKey(kSdfKey, base.x() + 1, base.y(), base.z() + 1));  // c = 5
  EXPECT_EQ(factor.TypeName(), "SdfSurface");
  test::CostProbe probe(factor, graph);
  ASSERT_TRUE(probe.ok);
  const double r = SdfSurfaceFactor::Residual(T_cam_obj, CornerValues(sphere, base, h), base, h,
                                              T_cam_obj * x_obj);
  EXPECT_GT(std::abs(r), 0.02);
  EXPECT_NEAR(probe.r[0], r / sigma, 1e-9);
  EXPECT_NE(factor.CreateLoss(), nullptr);
}

TEST(SdfSurfaceFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 0.05;
  for (int trial = 0; trial < 30; ++trial) {
    FactorGraph graph;
    const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 2.0);
    graph.AddPose(PoseKey(0), T_cam_obj);
    const Eigen::Vector3d x_obj(u(rng), u(rng), u(rng));
    // Some points lie outside their cell (the residual extrapolates there).
    const Eigen::Vector3d jitter = (trial % 3 == 0 ? 0.7 * h : 0.0) * test::RandomUnit(rng);
    const Eigen::Vector3i base = factors::CellOf(x_obj + jitter, h);
    const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
    for (Key key : keys) {
      graph.AddVariable(
          key, std::make_unique<VectorVariable>(Eigen::VectorXd::Constant(1, 0.1 * u(rng))));
    }
    SdfSurfaceFactor factor(PoseKey(0), keys, base, h, T_cam_obj * x_obj,
                            NoiseModel::Isotropic(1, 0.003));
    test::ExpectJacobiansMatch(factor, graph);
  }
}

// The analytic cost against AutoDiff of the same functor, in ambient coordinates and also for a
// quaternion off the unit sphere (where only the tangent part is meaningful, but both use the
// same formula).
TEST(SdfSurfaceFactor, AnalyticJacobiansEqualAutoDiff) {
  std::mt19937 rng(63);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    factors::SdfCellResidual residual;
    residual.p_cam = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    residual.voxel_size = 0.02 + 0.05 * std::abs(u(rng));
    const SE3 T = test::RandomPose(rng, 3.0, 2.0);
    // The point in or near its cell (far from it the cubic terms dwarf the rest).
    residual.cell_base = factors::CellOf(
        T.Inverse() * residual.p_cam + 0.5 * residual.voxel_size * test::RandomUnit(rng),
        residual.voxel_size);
    residual.label = 0.05 * u(rng);
    const Eigen::Vector4d q_xyzw = T.Xyzw();
    std::vector<double> q(q_xyzw.data(), q_xyzw.data() + 4);
    if (trial % 2 == 1) {
      for (double& a : q) a *= 1.3;
    }
    std::vector<double> t(T.translation().data(), T.translation().data() + 3);
    std::array<double, factors::kCellCorners> s;
    for (double& v : s) v = 0.1 * u(rng);
    std::vector<const double*> blocks = {q.data(), t.data()};
    for (const double& v : s) blocks.push_back(&v);

    const auto analytic = factors::MakeSdfCellCost(residual);
    const auto autodiff = factors::MakeSdfCellAutoDiffCost(residual);
    double r[2], J[2][15];
    for (int which = 0; which < 2; ++which) {
      double* jacobians[10] = {J[which], J[which] + 4};
      for (int c = 0; c < factors::kCellCorners; ++c) jacobians[2 + c] = J[which] + 7 + c;
      ASSERT_TRUE(
          (which == 0 ? analytic : autodiff)->Evaluate(blocks.data(), &r[which], jacobians));
    }
    EXPECT_NEAR(r[0], r[1], 1e-14 * std::max(1.0, std::abs(r[1])));
    for (int k = 0; k < 15; ++k) {
      EXPECT_NEAR(J[0][k], J[1][k], 1e-11 * std::max(1.0, std::abs(J[1][k])))
          << "trial " << trial << " entry " << k;
    }
    // Residuals alone, and some Jacobians skipped.
    double r_only = 0.0;
    ASSERT_TRUE(analytic->Evaluate(blocks.data(), &r_only, nullptr));
    EXPECT_EQ(r_only, r[0]);
    double J_t[3];
    double* some[10] = {nullptr, J_t,     nullptr, nullptr, nullptr,
                        nullptr, nullptr, nullptr, nullptr, nullptr};
    ASSERT_TRUE(analytic->Evaluate(blocks.data(), &r_only, some));
    for (int a = 0; a < 3; ++a) EXPECT_EQ(J_t[a], J[0][4 + a]);
  }
}

struct BoxFit {
  double translation_error = 0.0;  // metres
  double rotation_error = 0.0;     // radians
};

// A keyframe sees the corner of a box (three faces: all 6 DoF constrained) whose field is given
// exactly (fixed); 300 surface points, 2 mm noise, 20% gross outliers 5-30 cm in front of the
// surface along the ray (occluders, flying pixels); the pose starts 2 cm / 3 degrees off.
BoxFit FitBoxCorner(bool robust) {
  std::mt19937 rng(64);
  std::uniform_real_distribution<double> face_coordinate(-0.25, 0.25), outlier_offset(0.05, 0.3);
  std::uniform_int_distribution<int> face(0, 2);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::bernoulli_distribution is_outlier(0.2);
  const Eigen::Vector3d half(0.4, 0.4, 0.4);
  const double h = 0.02, sigma = 0.002;
  const Sdf box = [&](const Eigen::Vector3d& x) { return BoxSdf(x, half); };
  const SE3 T_true = LookAt(Eigen::Vector3d(1.5, 1.2, 1.3), Eigen::Vector3d::Zero());
  Vector6d d;
  d << 0.012, -0.01, 0.013, 0.03, -0.025, 0.02;  // 2 cm, 2.6 degrees about the box centre
  const SE3 T_init = T_true.Plus(d);

  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_init);
  NoiseModel noise_model = NoiseModel::Isotropic(1, sigma);
  if (robust) noise_model = noise_model.Robust(RobustKernel::Huber(1.345));
  for (int k = 0; k < 300; ++k) {
    Eigen::Vector3d x_obj(face_coordinate(rng), face_coordinate(rng), face_coordinate(rng));
    x_obj[face(rng)] = half.x();  // on the +x, +y or +z face, the ones the camera sees
    Eigen::Vector3d p_cam = T_true * x_obj;
    if (is_outlier(rng)) {
      p_cam *= 1.0 - outlier_offset(rng) / p_cam.norm();
    } else {
      p_cam += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    const Eigen::Vector3i base = factors::CellOf(T_init.Inverse() * p_cam, h);
    AddCell(graph, box, base, h, /*fixed=*/true);
    graph.AddFactor(std::make_unique<SdfSurfaceFactor>(PoseKey(0), SdfCornerKeys(base), base, h,
                                                       p_cam, noise_model));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  EXPECT_TRUE(report.usable) << report.message;
  const SE3 T_est = graph.Get<PoseVariable>(PoseKey(0)).value();
  // The error of the box centre in the camera (T_cam_obj's translation) and of the rotation.
  BoxFit fit;
  fit.translation_error = (T_est.translation() - T_true.translation()).norm();
  fit.rotation_error = RotationGeodesicDistance(T_est.rotation(), T_true.rotation());
  return fit;
}

TEST(SdfSurfaceFactor, RecoversAPoseFromABoxCornerDespiteOutliers) {
  const BoxFit robust = FitBoxCorner(true);
  const BoxFit plain = FitBoxCorner(false);
  // Huber's bias from the one-sided outliers is ~1 sigma; over seeds 1-10 the worst was 2.3 mm
  // and 0.27 degrees.
  EXPECT_LT(robust.translation_error, 0.0035);
  EXPECT_LT(robust.rotation_error, 0.4 * M_PI / 180);
  // Least squares is dragged towards the outliers: 2-3.5 cm and 1-3.4 degrees over those seeds.
  EXPECT_GT(plain.translation_error, 5.0 * robust.translation_error);
  EXPECT_GT(plain.translation_error, 0.01);
  EXPECT_GT(plain.rotation_error, 2.0 * robust.rotation_error);
}

TEST(SdfSurfaceFactor, ConstructorAndCornerKeysValidate) {
  const Eigen::Vector3i base(2, -3, 5);
  const std::array<Key, factors::kCellCorners> keys = SdfCornerKeys(base);
  for (int c = 0; c < factors::kCellCorners; ++c) {
    const Eigen::Vector3i v = base + factors::CellCornerOffset(c);
    EXPECT_EQ(keys[c], VoxelKey(kSdfKey, v.x(), v.y(), v.z())) << "corner " << c;
  }
  EXPECT_THROW(SdfCornerKeys(Eigen::Vector3i(kVoxelAxisLimit - 1, 0, 0)), std::out_of_range);

  const Eigen::Vector3d p(0.1, 0.2, 1.0);
  const NoiseModel noise = NoiseModel::Isotropic(1, 0.002);
  EXPECT_NO_THROW(SdfSurfaceFactor(PoseKey(0), keys, base, 0.02, p, noise));
  auto expect_throw = [&](double h, const Eigen::Vector3d& p_cam, const NoiseModel& n,
                          const std::string& what) {
    try {
      SdfSurfaceFactor(PoseKey(0), keys, base, h, p_cam, n);
      ADD_FAILURE() << "no exception for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("SdfSurfaceFactor"), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_throw(0.02, Eigen::Vector3d(0.1, nan, 1.0), noise, "a NaN point");
  expect_throw(0.02, Eigen::Vector3d(inf, 0.2, 1.0), noise, "an infinite point");
  expect_throw(0.0, p, noise, "a zero voxel size");
  expect_throw(-0.02, p, noise, "a negative voxel size");
  expect_throw(nan, p, noise, "a NaN voxel size");
  expect_throw(inf, p, noise, "an infinite voxel size");
  expect_throw(0.02, p, NoiseModel::Isotropic(3, 0.002), "a 3-D noise model");
  EXPECT_THROW(SdfSurfaceFactor::Residual(SE3(), {}, base, 0.0, p), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
