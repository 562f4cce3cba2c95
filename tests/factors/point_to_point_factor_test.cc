#include "ncslam/factors/point_to_point_factor.h"

#include <gtest/gtest.h>

#include <random>

#include "ncslam/backends/ceres_backend.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

TEST(PointToPointFactor, ZeroResidualAtTruth) {
  std::mt19937 rng(10);
  const SE3 T_i = test::RandomPose(rng, 3.0, 5.0);
  const SE3 T_j = test::RandomPose(rng, 3.0, 5.0);
  const Eigen::Vector3d p_obj(0.3, -0.7, 1.1);
  const Eigen::Vector3d p_i = T_i * p_obj, p_j = T_j * p_obj;
  EXPECT_LT(PointToPointFactor::Residual(T_i, T_j, p_i, p_j).norm(), 1e-12);

  // The Ceres cost agrees with Residual(), at the truth and away from it.
  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_i);
  graph.AddPose(PoseKey(1), T_j);
  const Eigen::Vector3d p_j_off = p_j + Eigen::Vector3d(0.01, 0.02, -0.03);
  PointToPointFactor factor(PoseKey(0), PoseKey(1), p_i, p_j_off, 0.05);
  auto cost = factor.CreateCost();
  std::vector<double*> blocks;
  for (Key k : factor.keys())
    for (int b = 0; b < 2; ++b) blocks.push_back(graph.variable(k).BlockData(b));
  Eigen::Vector3d r;
  ASSERT_TRUE(cost->Evaluate(blocks.data(), r.data(), nullptr));
  EXPECT_TRUE(r.isApprox(PointToPointFactor::Residual(T_i, T_j, p_i, p_j_off), 1e-12));
  EXPECT_NEAR(r.norm(), Eigen::Vector3d(0.01, 0.02, -0.03).norm(), 1e-12);
}

TEST(PointToPointFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    FactorGraph graph;
    graph.AddPose(PoseKey(0), test::RandomPose(rng, 3.0, 5.0));
    graph.AddPose(PoseKey(1), test::RandomPose(rng, 3.0, 5.0));
    PointToPointFactor factor(PoseKey(0), PoseKey(1), 3.0 * test::RandomUnit(rng),
                              2.0 * test::RandomUnit(rng), 0.05);
    test::ExpectJacobiansMatch(factor, graph);
  }
}

// Two views of a 2 x 1 x 1 m box 6 m away: 300 matches, 1 mm noise, 30% gross outliers.
TEST(PointToPointFactor, RecoversRelativePoseWithOutliersUnderHuber) {
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::uniform_real_distribution<double> gross(-0.5, 0.5);
  std::bernoulli_distribution is_outlier(0.3);
  const SE3 T_i(SO3Exp(Eigen::Vector3d(0.1, 0.2, -0.1)), Eigen::Vector3d(0.1, -0.2, 6.0));
  const SE3 T_j(SO3Exp(Eigen::Vector3d(0.2, -0.1, 0.3)), Eigen::Vector3d(-0.3, 0.1, 5.5));

  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_i);
  graph.SetFixed(PoseKey(0));
  const SE3 start =
      T_j * SE3(SO3Exp(Eigen::Vector3d(0.1, -0.08, 0.12)), Eigen::Vector3d(0.2, -0.1, 0.15));
  graph.AddPose(PoseKey(1), start);
  int outliers = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d p_obj = test::RandomBoxSurfacePoint(rng, {1.0, 0.5, 0.5}).p;
    Eigen::Vector3d p_i = T_i * p_obj, p_j = T_j * p_obj;
    for (int a = 0; a < 3; ++a) {
      p_i[a] += noise(rng);
      p_j[a] += noise(rng);
    }
    if (is_outlier(rng)) {
      p_j += Eigen::Vector3d(gross(rng), gross(rng), gross(rng));
      ++outliers;
    }
    graph.AddFactor(std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p_i, p_j, 0.005));
  }
  EXPECT_GT(outliers, 60);
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  const SE3 T_j_est = graph.Get<PoseVariable>(PoseKey(1)).value();
  const SE3 rel_est = T_j_est * T_i.Inverse(), rel_true = T_j * T_i.Inverse();
  EXPECT_LT(RotationGeodesicDistance(rel_est.rotation(), rel_true.rotation()), 0.1 * M_PI / 180);
  EXPECT_LT((rel_est.translation() - rel_true.translation()).norm(), 0.002);
  EXPECT_LT(report.final_cost, report.initial_cost);
}

}  // namespace
}  // namespace ncslam
