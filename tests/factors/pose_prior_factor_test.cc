#include "ncslam/factors/pose_prior_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ncslam/backends/ceres_backend.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

TEST(PosePriorFactor, ZeroAtTruthForEitherQuaternionSign) {
  std::mt19937 rng(30);
  const SE3 T = test::RandomPose(rng, 3.0, 5.0);
  EXPECT_LT(PosePriorFactor::Residual(T, T).norm(), 1e-12);
  Eigen::Quaterniond minus_q = T.rotation();
  minus_q.coeffs() = -minus_q.coeffs();
  // SE3 normalises but keeps the sign, so this is the same pose stored as -q.
  const SE3 T_minus(minus_q, T.translation());
  EXPECT_LT(PosePriorFactor::Residual(T_minus, T).norm(), 1e-12);
}

TEST(PosePriorFactor, SmallErrorsMatchTheSE3Logarithm) {
  std::mt19937 rng(31);
  const SE3 T_prior = test::RandomPose(rng, 3.0, 5.0);
  Vector6d d;
  d << 1e-4, -2e-4, 3e-4, 2e-4, 1e-4, -3e-4;
  const Vector6d r = PosePriorFactor::Residual(T_prior.Plus(d), T_prior);
  // [dt; 2 vec(dq)] agrees with [J_l^-1 dt ; phi] = d to second order.
  EXPECT_TRUE(r.isApprox(d, 1e-3)) << r.transpose();
  // Scaling by sigmas: the whitened residual is r / sigma.
  PosePriorFactor f(PoseKey(0), T_prior, 0.01, 0.1);
  EXPECT_TRUE(f.prior().Matrix().isApprox(T_prior.Matrix()));
  Vector6d whitened;
  whitened << r.head<3>() / 0.01, r.tail<3>() / 0.1;
  EXPECT_TRUE(f.noise().Whiten(r).isApprox(whitened, 1e-12));
  EXPECT_THROW(PosePriorFactor(PoseKey(0), T_prior, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(PosePriorFactor(PoseKey(0), T_prior, 0.01, std::nan("")), std::invalid_argument);
  EXPECT_THROW(PosePriorFactor(PoseKey(0), T_prior, NoiseModel::Unit(3)), std::invalid_argument);
}

TEST(PosePriorFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(32);
  for (int trial = 0; trial < 20; ++trial) {
    FactorGraph graph;
    graph.AddPose(PoseKey(0), test::RandomPose(rng, 3.0, 5.0));
    // The prior is up to 2.5 rad away: the residual flips sign at exactly pi (documented).
    const SE3 T_prior =
        graph.Get<PoseVariable>(PoseKey(0)).value() * test::RandomPose(rng, 2.5, 2.0);
    PosePriorFactor factor(PoseKey(0), T_prior, 0.1, 0.05);
    test::ExpectJacobiansMatch(factor, graph);
  }
}

// 60 priors: 1 cm / 0.5 degree noise, 30% wild; Huber brings the estimate back to the truth.
TEST(PosePriorFactor, RobustAverageOfNoisyPriorsWithOutliers) {
  std::mt19937 rng(33);
  std::normal_distribution<double> n_t(0.0, 0.01), n_r(0.0, 0.5 * M_PI / 180);
  std::bernoulli_distribution is_outlier(0.3);
  const SE3 T_true = test::RandomPose(rng, 2.0, 3.0);
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3());
  for (int k = 0; k < 60; ++k) {
    Vector6d d;
    d << n_t(rng), n_t(rng), n_t(rng), n_r(rng), n_r(rng), n_r(rng);
    SE3 measured = T_true.Plus(d);
    if (is_outlier(rng)) measured = test::RandomPose(rng, 1.0, 2.0) * T_true;
    graph.AddFactor(std::make_unique<PosePriorFactor>(
        PoseKey(0), measured,
        PosePriorFactor::SigmaNoise(0.01, 0.5 * M_PI / 180).Robust(RobustKernel::Huber(2.0))));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  const SE3 T_est = graph.Get<PoseVariable>(PoseKey(0)).value();
  EXPECT_LT(RotationGeodesicDistance(T_est.rotation(), T_true.rotation()), 0.3 * M_PI / 180);
  EXPECT_LT((T_est.translation() - T_true.translation()).norm(), 0.006);
}

}  // namespace
}  // namespace ncslam
