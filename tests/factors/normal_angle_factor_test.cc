#include "ncslam/factors/normal_angle_factor.h"

#include <gtest/gtest.h>

#include <random>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/factors/pose_prior_factor.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

std::vector<double*> Blocks(const Factor& f, FactorGraph& g) {
  std::vector<double*> blocks;
  for (Key k : f.keys())
    for (int b = 0; b < g.variable(k).NumBlocks(); ++b)
      blocks.push_back(g.variable(k).BlockData(b));
  return blocks;
}

TEST(NormalAngleFactor, ZeroResidualAtTruthAndFiniteGradient) {
  std::mt19937 rng(20);
  const SE3 T_i = test::RandomPose(rng, 3.0, 5.0);
  const SE3 T_j = test::RandomPose(rng, 3.0, 5.0);
  const Eigen::Vector3d p_obj(0.2, 0.1, -0.3), n_obj = Eigen::Vector3d(1, 2, 2).normalized();
  const Eigen::Vector3d p_i = T_i * p_obj, p_j = T_j * p_obj;
  const Eigen::Vector3d n_i = T_i.rotation() * n_obj, n_j = T_j.rotation() * n_obj;
  EXPECT_LT(NormalAngleFactor::Residual(T_i, T_j, p_i, n_i, p_j, n_j).norm(), 1e-12);

  // Exactly parallel normals: the Jacobian must be finite (no NaN from sqrt(0) or acos(1)).
  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_i);
  graph.AddPose(PoseKey(1), T_j);
  NormalAngleFactor factor(PoseKey(0), PoseKey(1), p_i, n_i, p_j, n_j);
  auto cost = factor.CreateCost();
  auto blocks = Blocks(factor, graph);
  Eigen::Vector3d r;
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> J_q_i, J_q_j;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> J_t_i, J_t_j;
  double* jacobians[] = {J_q_i.data(), J_t_i.data(), J_q_j.data(), J_t_j.data()};
  ASSERT_TRUE(cost->Evaluate(blocks.data(), r.data(), jacobians));
  EXPECT_LT(r.norm(), 1e-12);
  EXPECT_TRUE(J_q_i.allFinite() && J_q_j.allFinite());
  EXPECT_GT(J_q_j.norm(), 0.0);  // the angle still responds to rotation at zero
  EXPECT_EQ(J_t_i.norm() + J_t_j.norm(), 0.0);
  test::ExpectJacobiansMatch(factor, graph);
}

TEST(NormalAngleFactor, MagnitudeIsRangeTimesAngleOverPi) {
  const SE3 T_i;  // identity
  const double angle = 30.0 * M_PI / 180.0;
  const SE3 T_j(SO3Exp(Eigen::Vector3d(0.0, 0.0, angle)), Eigen::Vector3d::Zero());
  const Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d p_i(0, 0, 4.0), p_j(0, 0, 6.0);  // lambda = 5 m
  const Eigen::Vector3d r = NormalAngleFactor::Residual(T_i, T_j, p_i, n, p_j, n);
  EXPECT_NEAR(r.norm(), 5.0 * angle / M_PI, 1e-12);
  NormalAngleFactor factor(PoseKey(0), PoseKey(1), p_i, n, p_j, n);
  EXPECT_DOUBLE_EQ(factor.lambda(), 5.0);
  EXPECT_THROW(NormalAngleFactor(PoseKey(0), PoseKey(1), p_i, Eigen::Vector3d::Zero(), p_j, n),
               std::invalid_argument);
}

TEST(NormalAngleFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    FactorGraph graph;
    const SE3 T_i = test::RandomPose(rng, 3.0, 5.0), T_j = test::RandomPose(rng, 3.0, 5.0);
    graph.AddPose(PoseKey(0), T_i);
    graph.AddPose(PoseKey(1), T_j);
    // Normals up to 1.5 rad apart after transfer (matches are pre-filtered by normal
    // consistency); towards pi the numeric reference itself loses accuracy.
    const Eigen::Vector3d n_i = test::RandomUnit(rng);
    const Eigen::Vector3d n_j = test::RandomPose(rng, 1.5, 0.0).rotation() *
                                (T_j.rotation() * (T_i.rotation().conjugate() * n_i));
    NormalAngleFactor factor(PoseKey(0), PoseKey(1), 5.0 * test::RandomUnit(rng), n_i,
                             5.0 * test::RandomUnit(rng), n_j);
    test::ExpectJacobiansMatch(factor, graph);
  }
}

// Normals alone fix the relative rotation: 600 normal pairs, 0.5 degree noise, 30% outliers;
// the translation of pose j is held by a prior that says nothing about rotation.
TEST(NormalAngleFactor, RecoversRelativeRotationWithOutliers) {
  std::mt19937 rng(22);
  std::normal_distribution<double> noise(0.0, 0.5 * M_PI / 180.0);
  std::bernoulli_distribution is_outlier(0.3);
  const SE3 T_i(SO3Exp(Eigen::Vector3d(0.1, 0.2, -0.1)), Eigen::Vector3d(0.0, 0.0, 6.0));
  const SE3 T_j(SO3Exp(Eigen::Vector3d(-0.3, 0.2, 0.4)), Eigen::Vector3d(0.2, 0.0, 5.0));
  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_i);
  graph.SetFixed(PoseKey(0));
  graph.AddPose(PoseKey(1),
                T_j * SE3(SO3Exp(Eigen::Vector3d(0.15, -0.1, 0.1)), Eigen::Vector3d::Zero()));
  graph.AddFactor(std::make_unique<PosePriorFactor>(PoseKey(1), T_j, 0.001, 1e6));
  for (int k = 0; k < 600; ++k) {
    const Eigen::Vector3d p_obj = test::RandomUnit(rng) * 0.8;
    const Eigen::Vector3d n_obj = test::RandomUnit(rng);
    const Eigen::Vector3d n_i = T_i.rotation() * n_obj;
    Eigen::Vector3d n_j =
        SO3Exp(Eigen::Vector3d(noise(rng), noise(rng), noise(rng))) * (T_j.rotation() * n_obj);
    if (is_outlier(rng)) n_j = test::RandomUnit(rng);
    graph.AddFactor(std::make_unique<NormalAngleFactor>(
        PoseKey(0), PoseKey(1), T_i * p_obj, n_i, T_j * p_obj, n_j,
        NoiseModel::Unit(3).Robust(RobustKernel::Huber(0.02))));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  const SE3 T_j_est = graph.Get<PoseVariable>(PoseKey(1)).value();
  // Huber is convex, so the 30% wrong normals keep a small pull on the answer even without noise:
  // measured 0.01-0.04 degrees noise-free and 0.05-0.10 degrees with noise over four seeds
  // (600 pairs), against 0.01-0.04 degrees with no outliers. The bound leaves room for that.
  EXPECT_LT(RotationGeodesicDistance(T_j_est.rotation(), T_j.rotation()), 0.2 * M_PI / 180);
}

}  // namespace
}  // namespace ncslam
