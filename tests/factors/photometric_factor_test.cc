#include "ncslam/factors/photometric_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

using Appearance = PhotometricFactor::Appearance;
using factors::kCellCorners;

const Key kExposure = MakeKey(kExposureKey, 0);

// An appearance field linear in position, A(x) = A0 + M x, which trilinear interpolation (and
// its extrapolation) reproduces exactly.
struct LinearAppearance {
  Appearance A0;
  Eigen::Matrix<double, 6, 3> M;
  Appearance At(const Eigen::Vector3d& x_obj) const { return A0 + M * x_obj; }
  Appearance AtVertex(const Eigen::Vector3i& vertex, double h) const {
    return At(h * vertex.cast<double>());
  }
};

LinearAppearance RandomLinearAppearance(std::mt19937& rng, double gradient) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LinearAppearance field;
  for (int k = 0; k < 3; ++k) field.A0[k] = 0.5 + 0.2 * u(rng);  // albedo
  for (int k = 3; k < 6; ++k) field.A0[k] = 0.1 * u(rng);        // view term
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 3; ++c) field.M(r, c) = gradient * u(rng);
  }
  return field;
}

// The model written out independently of the factor: C = g (a + (b . v) 1) + o at x_obj.
Eigen::Vector3d ModelColour(const LinearAppearance& field, const SE3& T_cam_obj,
                            const Eigen::Vector2d& exposure, const Eigen::Vector3d& p_cam) {
  const Eigen::Vector3d x_obj = T_cam_obj.Inverse() * p_cam;
  const Eigen::Vector3d v_obj = T_cam_obj.rotation().conjugate() * p_cam.normalized();
  const Appearance A = field.At(x_obj);
  const double view = A.tail<3>().dot(v_obj);
  return exposure[0] * (A.head<3>().array() + view).matrix() +
         Eigen::Vector3d::Constant(exposure[1]);
}

std::array<Appearance, kCellCorners> CornerValues(const LinearAppearance& field,
                                                  const Eigen::Vector3i& base, double h) {
  std::array<Appearance, kCellCorners> corners;
  for (int c = 0; c < kCellCorners; ++c) {
    corners[c] = field.AtVertex(base + factors::CellCornerOffset(c), h);
  }
  return corners;
}

// Adds every colour vertex of the cells [lo, hi) with the field's values.
void AddColourVertices(FactorGraph& graph, const LinearAppearance& field, const Eigen::Vector3i& lo,
                       const Eigen::Vector3i& hi, double h, bool fixed) {
  for (int i = lo.x(); i <= hi.x(); ++i) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int k = lo.z(); k <= hi.z(); ++k) {
        const Key key = VoxelKey(kColourKey, i, j, k);
        graph.AddVariable(
            key, std::make_unique<VectorVariable>(field.AtVertex(Eigen::Vector3i(i, j, k), h)));
        graph.SetFixed(key, fixed);
      }
    }
  }
}

void AddExposure(FactorGraph& graph, Key key, const Eigen::Vector2d& value) {
  graph.AddVariable(key, std::make_unique<VectorVariable>(Eigen::VectorXd(value)));
}

TEST(PhotometricFactor, ColourCornerKeysFollowTheCellsCornerOrder) {
  const Eigen::Vector3i base(3, -2, 7);
  const std::array<Key, kCellCorners> keys = ColourCornerKeys(base);
  EXPECT_EQ(keys[0], VoxelKey(kColourKey, 3, -2, 7));
  EXPECT_EQ(keys[1], VoxelKey(kColourKey, 4, -2, 7));
  EXPECT_EQ(keys[2], VoxelKey(kColourKey, 3, -1, 7));
  EXPECT_EQ(keys[5], VoxelKey(kColourKey, 4, -2, 8));
  EXPECT_EQ(keys[7], VoxelKey(kColourKey, 4, -1, 8));
}

TEST(PhotometricFactor, ZeroAtTruthOfALinearFieldInsideAndOutsideTheCell) {
  std::mt19937 rng(80);
  std::uniform_real_distribution<double> u(-0.5, 1.5);  // also outside the cell: extrapolated
  const double h = 0.02;
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 1.0) *
                          SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 1.5));
    const LinearAppearance field = RandomLinearAppearance(rng, 3.0);
    const Eigen::Vector2d exposure(0.8 + 0.1 * trial / 20.0, 0.03);
    const Eigen::Vector3i base(5, -3, 2);
    const Eigen::Vector3d x_obj =
        h * (base.cast<double>() + Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Vector3d p_cam = T_cam_obj * x_obj;
    const Eigen::Vector3d I = ModelColour(field, T_cam_obj, exposure, p_cam);
    const std::array<Appearance, kCellCorners> corners = CornerValues(field, base, h);
    EXPECT_LT(PhotometricFactor::Residual(T_cam_obj, exposure, corners, base, h, p_cam, I).norm(),
              1e-12);
    // Off the truth the residual is the colour difference: a gain 10% high adds 0.1 * (a + b.v).
    const Eigen::Vector2d high_gain(1.1 * exposure[0], exposure[1]);
    const Eigen::Vector3d expected = ModelColour(field, T_cam_obj, high_gain, p_cam) - I;
    EXPECT_GT(expected.norm(), 1e-3);
    EXPECT_LT(
        (PhotometricFactor::Residual(T_cam_obj, high_gain, corners, base, h, p_cam, I) - expected)
            .norm(),
        1e-12);
  }
}

TEST(PhotometricFactor, WhitenedCostIsZeroAtTruthAndTheGraphChecksBlockSizes) {
  std::mt19937 rng(81);
  const double h = 0.05;
  const SE3 T_cam_obj(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, 1.0));
  const LinearAppearance field = RandomLinearAppearance(rng, 2.0);
  const Eigen::Vector2d exposure(1.2, -0.02);
  const Eigen::Vector3i base(0, 0, 0);
  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_cam_obj);
  AddExposure(graph, kExposure, exposure);
  AddColourVertices(graph, field, base, base + Eigen::Vector3i::Ones(), h, false);
  const Eigen::Vector3d p_cam = T_cam_obj * Eigen::Vector3d(0.01, 0.03, 0.02);
  const Eigen::Vector3d I = ModelColour(field, T_cam_obj, exposure, p_cam);
  PhotometricFactor factor(PoseKey(0), kExposure, ColourCornerKeys(base), base, h, p_cam, I,
                           NoiseModel::Isotropic(3, 0.01));
  ASSERT_EQ(factor.keys().size(), 10u);
  EXPECT_EQ(factor.keys()[0], PoseKey(0));
  EXPECT_EQ(factor.keys()[1], kExposure);
  test::CostProbe probe(factor, graph);
  ASSERT_TRUE(probe.ok);
  EXPECT_EQ(probe.blocks.size(), 11u);
  EXPECT_LT(probe.r.norm(), 1e-10);
  // A corner variable of the wrong size does not fit the factor's cost.
  FactorGraph wrong;
  wrong.AddPose(PoseKey(0), T_cam_obj);
  AddExposure(wrong, kExposure, exposure);
  for (Key key : ColourCornerKeys(base)) {
    wrong.AddVariable(key, std::make_unique<VectorVariable>(Eigen::VectorXd::Zero(3)));
  }
  EXPECT_THROW(
      wrong.AddFactor(std::make_unique<PhotometricFactor>(
          PoseKey(0), kExposure, ColourCornerKeys(base), base, h, p_cam, I, NoiseModel::Unit(3))),
      std::invalid_argument);
}

TEST(PhotometricFactor, JacobiansMatchNumericAndAutoDiffAtRandomStates) {
  std::mt19937 rng(82);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 0.03;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3i base(-4 + trial, 2, -1);
    const SE3 T_cam_obj = test::RandomPose(rng, 3.0, 0.5);
    FactorGraph graph;
    graph.AddPose(PoseKey(0), T_cam_obj);
    AddExposure(graph, kExposure, Eigen::Vector2d(1.0 + 0.5 * u(rng), 0.1 * u(rng)));
    const std::array<Key, kCellCorners> keys = ColourCornerKeys(base);
    for (Key key : keys) {
      graph.AddVariable(
          key, std::make_unique<VectorVariable>(Eigen::VectorXd(Appearance::Random() * 0.5)));
    }
    // A point in or near the cell, seen from the camera at 0.5-2 m.
    const Eigen::Vector3d x_obj =
        h * (base.cast<double>() +
             Eigen::Vector3d(0.5 + 0.7 * u(rng), 0.5 + 0.7 * u(rng), 0.5 + 0.7 * u(rng)));
    const Eigen::Vector3d p_cam = T_cam_obj * x_obj;
    if (p_cam.norm() < 0.1) continue;
    const Eigen::Vector3d I(0.5 + 0.3 * u(rng), 0.4, 0.6);
    PhotometricFactor factor(PoseKey(0), kExposure, keys, base, h, p_cam, I,
                             NoiseModel::Diagonal(Eigen::Vector3d(0.01, 0.02, 0.015)));
    test::ExpectJacobiansMatch(factor, graph);

    // The analytic ambient Jacobians equal AutoDiff's of the same functor, entry by entry.
    PhotometricFactor unit(PoseKey(0), kExposure, keys, base, h, p_cam, I, NoiseModel::Unit(3));
    test::CostProbe analytic(unit, graph);
    ASSERT_TRUE(analytic.ok);
    const std::unique_ptr<ceres::CostFunction> autodiff = unit.CreateAutoDiffResidualCost();
    Eigen::Vector3d r_autodiff;
    std::vector<std::vector<double>> J_autodiff(analytic.blocks.size());
    std::vector<double*> jacobians;
    for (size_t b = 0; b < analytic.blocks.size(); ++b) {
      J_autodiff[b].resize(3 * analytic.sizes[b]);
      jacobians.push_back(J_autodiff[b].data());
    }
    ASSERT_TRUE(autodiff->Evaluate(analytic.blocks.data(), r_autodiff.data(), jacobians.data()));
    EXPECT_LT((analytic.r - r_autodiff).norm(), 1e-14);
    for (size_t b = 0; b < analytic.blocks.size(); ++b) {
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
          J(J_autodiff[b].data(), 3, analytic.sizes[b]);
      EXPECT_LT((analytic.J_ambient[b] - J).cwiseAbs().maxCoeff(),
                1e-10 * std::max(1.0, J.cwiseAbs().maxCoeff()))
          << "block " << b << "\nanalytic:\n"
          << analytic.J_ambient[b] << "\nAutoDiff:\n"
          << J;
    }
  }
}

// Observations of a fixed, known field from a fixed pose: 20% of the colours are replaced by
// uniform junk. The exposure (g, o) of the keyframe is recovered under Huber; plain least squares
// is pulled towards the junk's mean.
struct ExposureFit {
  Eigen::Vector2d robust;
  Eigen::Vector2d plain;
};
ExposureFit FitExposure(const Eigen::Vector2d& truth, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::bernoulli_distribution is_outlier(0.2);
  const double h = 0.05;
  const Eigen::Vector3i lo(-2, -2, -2), hi(2, 2, 2);  // 4^3 cells, 20 cm
  const LinearAppearance field = RandomLinearAppearance(rng, 1.5);
  const SE3 T_cam_obj(SO3Exp(Eigen::Vector3d(0.3, -0.2, 0.1)), Eigen::Vector3d(0.05, 0.0, 0.8));
  struct Observation {
    Eigen::Vector3i base;
    Eigen::Vector3d p_cam, rgb;
  };
  std::vector<Observation> observations;
  for (int n = 0; n < 400; ++n) {
    const Eigen::Vector3d x_obj =
        h * (lo.cast<double>() + (hi - lo).cast<double>().cwiseProduct(
                                     Eigen::Vector3d(unit(rng), unit(rng), unit(rng))));
    const Eigen::Vector3d p_cam = T_cam_obj * x_obj;
    Eigen::Vector3d rgb = ModelColour(field, T_cam_obj, truth, p_cam) +
                          Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (is_outlier(rng)) rgb = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    observations.push_back({factors::CellOf(x_obj, h), p_cam, rgb});
  }
  ExposureFit fit;
  for (bool robust : {true, false}) {
    FactorGraph graph;
    graph.AddPose(PoseKey(0), T_cam_obj);
    graph.SetFixed(PoseKey(0));
    AddExposure(graph, kExposure, Eigen::Vector2d(1.0, 0.0));
    AddColourVertices(graph, field, lo, hi, h, true);
    NoiseModel noise_model = NoiseModel::Isotropic(3, 0.01);
    if (robust) noise_model = noise_model.Robust(RobustKernel::Huber(1.345));
    for (const Observation& o : observations) {
      graph.AddFactor(std::make_unique<PhotometricFactor>(
          PoseKey(0), kExposure, ColourCornerKeys(o.base), o.base, h, o.p_cam, o.rgb, noise_model));
    }
    const SolveReport report = CeresBackend().Solve(graph);
    EXPECT_TRUE(report.usable) << report.message;
    (robust ? fit.robust : fit.plain) = graph.Get<VectorVariable>(kExposure).value();
  }
  return fit;
}

TEST(PhotometricFactor, RecoversExposureFromNoisyColoursWithOutliersUnderHuber) {
  const Eigen::Vector2d truth(1.3, -0.05);
  const ExposureFit fit = FitExposure(truth, 83);
  EXPECT_NEAR(fit.robust[0], truth[0], 0.015);
  EXPECT_NEAR(fit.robust[1], truth[1], 0.01);
  const double robust_error = (fit.robust - truth).norm();
  const double plain_error = (fit.plain - truth).norm();
  EXPECT_GT(plain_error, 0.05);
  EXPECT_GT(plain_error, 5.0 * robust_error)
      << fit.plain.transpose() << " vs " << fit.robust.transpose();
}

// One cell seen by 8 keyframes from random directions (poses and exposures known and fixed):
// the appearance (albedo and view term) at the 8 corners is recovered from 600 noisy colours
// with 20% junk under Huber; plain least squares is measurably worse.
TEST(PhotometricFactor, RecoversCornerAppearanceWithPosesFixedUnderHuber) {
  std::mt19937 rng(84);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::bernoulli_distribution is_outlier(0.2);
  const double h = 0.04;
  const Eigen::Vector3i base(1, -1, 2);
  const Eigen::Vector3d centre = h * (base.cast<double>() + Eigen::Vector3d::Constant(0.5));
  std::array<Appearance, kCellCorners> truth;
  for (Appearance& A : truth) {
    A << 0.3 + 0.4 * unit(rng), 0.3 + 0.4 * unit(rng), 0.3 + 0.4 * unit(rng), 0.1 * sym(rng),
        0.1 * sym(rng), 0.1 * sym(rng);
  }
  constexpr int kFrames = 8;
  std::vector<SE3> poses;
  std::vector<Eigen::Vector2d> exposures;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Quaterniond R = test::RandomPose(rng, M_PI, 0.0).rotation();
    poses.emplace_back(R, Eigen::Vector3d(0.0, 0.0, 0.6) - R * centre);  // centre 0.6 m ahead
    exposures.emplace_back(0.9 + 0.2 * unit(rng), 0.02 * sym(rng));
  }
  struct Observation {
    int frame;
    Eigen::Vector3d p_cam, rgb;
  };
  std::vector<Observation> observations;
  for (int n = 0; n < 600; ++n) {
    const int f = n % kFrames;
    const Eigen::Vector3d x_obj =
        h * (base.cast<double>() + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    const Eigen::Vector3d p_cam = poses[f] * x_obj;
    Eigen::Vector3d rgb = PhotometricFactor::Residual(poses[f], exposures[f], truth, base, h, p_cam,
                                                      Eigen::Vector3d::Zero()) +
                          Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (is_outlier(rng)) rgb = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    observations.push_back({f, p_cam, rgb});
  }
  double rms[2];
  for (bool robust : {true, false}) {
    FactorGraph graph;
    for (int f = 0; f < kFrames; ++f) {
      graph.AddPose(PoseKey(f), poses[f]);
      graph.SetFixed(PoseKey(f));
      AddExposure(graph, MakeKey(kExposureKey, f), exposures[f]);
      graph.SetFixed(MakeKey(kExposureKey, f));
    }
    Appearance initial;
    initial << 0.5, 0.5, 0.5, 0.0, 0.0, 0.0;
    for (Key key : ColourCornerKeys(base)) {
      graph.AddVariable(key, std::make_unique<VectorVariable>(Eigen::VectorXd(initial)));
    }
    NoiseModel noise_model = NoiseModel::Isotropic(3, 0.01);
    if (robust) noise_model = noise_model.Robust(RobustKernel::Huber(1.345));
    for (const Observation& o : observations) {
      graph.AddFactor(std::make_unique<PhotometricFactor>(
          PoseKey(o.frame), MakeKey(kExposureKey, o.frame), ColourCornerKeys(base), base, h,
          o.p_cam, o.rgb, noise_model));
    }
    const SolveReport report = CeresBackend().Solve(graph);
    EXPECT_TRUE(report.usable) << report.message;
    double sum = 0.0;
    const std::array<Key, kCellCorners> keys = ColourCornerKeys(base);
    for (int c = 0; c < kCellCorners; ++c) {
      sum += (graph.Get<VectorVariable>(keys[c]).value() - truth[c]).squaredNorm();
    }
    rms[robust ? 0 : 1] = std::sqrt(sum / (kCellCorners * PhotometricFactor::kAppearanceSize));
  }
  EXPECT_LT(rms[0], 0.01);
  EXPECT_GT(rms[1], 3.0 * rms[0]) << "robust " << rms[0] << " plain " << rms[1];
}

// The pose enters through x and v: with a textured (linear, steep) field fixed, a keyframe pose
// off by 1 cm and 1 degree is pulled back by the image's colours alone.
TEST(PhotometricFactor, RefinesAPoseFromColour) {
  std::mt19937 rng(85);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005);
  const double h = 0.05;
  const Eigen::Vector3i lo(-2, -2, -2), hi(2, 2, 2);
  LinearAppearance field = RandomLinearAppearance(rng, 0.5);
  field.M.topRows<3>() << 3.0, 0.5, -0.5, -0.5, 3.0, 0.5, 0.5, -0.5, 3.0;  // 3 per metre
  const SE3 T_true(SO3Exp(Eigen::Vector3d(0.2, 0.3, -0.1)), Eigen::Vector3d(0.02, -0.03, 0.7));
  const Eigen::Vector2d exposure(1.1, 0.02);
  FactorGraph graph;
  Vector6d delta;
  delta << 0.006, -0.006, 0.005, 0.01, -0.01, 0.008;  // ~1 cm, ~1 degree
  graph.AddPose(PoseKey(0), T_true.Plus(delta));
  AddExposure(graph, kExposure, exposure);
  graph.SetFixed(kExposure);
  AddColourVertices(graph, field, lo, hi, h, true);
  for (int n = 0; n < 300; ++n) {
    const Eigen::Vector3d x_obj =
        h * (lo.cast<double>() + (hi - lo).cast<double>().cwiseProduct(
                                     Eigen::Vector3d(unit(rng), unit(rng), unit(rng))));
    const Eigen::Vector3d p_cam = T_true * x_obj;
    const Eigen::Vector3d rgb = ModelColour(field, T_true, exposure, p_cam) +
                                Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const Eigen::Vector3i base = factors::CellOf(x_obj, h);
    graph.AddFactor(std::make_unique<PhotometricFactor>(PoseKey(0), kExposure,
                                                        ColourCornerKeys(base), base, h, p_cam, rgb,
                                                        NoiseModel::Isotropic(3, 0.005)));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  const SE3 T_est = graph.PoseValue(PoseKey(0));
  EXPECT_LT((T_est.translation() - T_true.translation()).norm(), 0.001);
  EXPECT_LT(RotationGeodesicDistance(T_est.rotation(), T_true.rotation()), 0.1 * M_PI / 180);
}

TEST(PhotometricFactor, ConstructorRejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3i base(0, 0, 0);
  const std::array<Key, kCellCorners> keys = ColourCornerKeys(base);
  const Eigen::Vector3d p(0.01, 0.02, 0.5), rgb(0.2, 0.3, 0.4);
  const NoiseModel noise = NoiseModel::Isotropic(3, 0.01);
  auto make = [&](double h, const Eigen::Vector3d& p_cam, const Eigen::Vector3d& colour,
                  const NoiseModel& n) {
    PhotometricFactor f(PoseKey(0), kExposure, keys, base, h, p_cam, colour, n);
  };
  EXPECT_NO_THROW(make(0.02, p, rgb, noise));
  EXPECT_THROW(make(0.0, p, rgb, noise), std::invalid_argument);
  EXPECT_THROW(make(-0.02, p, rgb, noise), std::invalid_argument);
  EXPECT_THROW(make(nan, p, rgb, noise), std::invalid_argument);
  EXPECT_THROW(make(std::numeric_limits<double>::infinity(), p, rgb, noise), std::invalid_argument);
  EXPECT_THROW(make(0.02, Eigen::Vector3d::Zero(), rgb, noise), std::invalid_argument);
  EXPECT_THROW(make(0.02, Eigen::Vector3d(nan, 0.0, 1.0), rgb, noise), std::invalid_argument);
  EXPECT_THROW(make(0.02, p, Eigen::Vector3d(0.1, nan, 0.2), noise), std::invalid_argument);
  EXPECT_THROW(make(0.02, p, rgb, NoiseModel::Unit(1)), std::invalid_argument);
  try {
    make(0.02, p, rgb, NoiseModel::Unit(6));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PhotometricFactor"), std::string::npos) << e.what();
  }
  std::array<Appearance, kCellCorners> corners;
  for (Appearance& A : corners) A.setZero();
  EXPECT_THROW(
      PhotometricFactor::Residual(SE3(), Eigen::Vector2d(1, 0), corners, base, 0.0, p, rgb),
      std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
