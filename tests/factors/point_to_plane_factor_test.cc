#include "ncslam/factors/point_to_plane_factor.h"

#include <gtest/gtest.h>

#include <random>

#include "ncslam/backends/ceres_backend.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

TEST(PointToPlaneFactor, ZeroResidualAtTruthAndOnlyTheNormalDistanceCounts) {
  std::mt19937 rng(20);
  const SE3 T_i = test::RandomPose(rng, 3.0, 5.0);
  const SE3 T_j = test::RandomPose(rng, 3.0, 5.0);
  const Eigen::Vector3d p_obj(0.3, -0.7, 1.1), n_obj = Eigen::Vector3d(1, 2, -2).normalized();
  const Eigen::Vector3d p_i = T_i * p_obj, p_j = T_j * p_obj, n_j = T_j.rotation() * n_obj;
  EXPECT_LT(std::abs(PointToPlaneFactor::Residual(T_i, T_j, p_i, p_j, n_j)), 1e-12);
  // Sliding the associated point within the plane changes nothing; moving it off by 2 cm along
  // the normal gives -2 cm.
  const Eigen::Vector3d along = n_j.cross(Eigen::Vector3d::UnitX()).normalized();
  EXPECT_LT(std::abs(PointToPlaneFactor::Residual(T_i, T_j, p_i, p_j + 0.3 * along, n_j)), 1e-12);
  EXPECT_NEAR(PointToPlaneFactor::Residual(T_i, T_j, p_i, p_j + 0.02 * n_j, n_j), -0.02, 1e-12);

  // The Ceres cost agrees with Residual() away from the truth.
  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_i);
  graph.AddPose(PoseKey(1), T_j);
  const Eigen::Vector3d p_j_off = p_j + Eigen::Vector3d(0.01, 0.02, -0.03);
  PointToPlaneFactor factor(PoseKey(0), PoseKey(1), p_i, p_j_off, 3.0 * n_j, 0.05);
  auto cost = factor.CreateCost();
  std::vector<double*> blocks;
  for (Key k : factor.keys())
    for (int b = 0; b < 2; ++b) blocks.push_back(graph.variable(k).BlockData(b));
  double r = 0.0;
  ASSERT_TRUE(cost->Evaluate(blocks.data(), &r, nullptr));
  EXPECT_NEAR(r, PointToPlaneFactor::Residual(T_i, T_j, p_i, p_j_off, n_j), 1e-12);
  EXPECT_NEAR(r, -n_j.dot(Eigen::Vector3d(0.01, 0.02, -0.03)), 1e-12);
}

// The property the tracker relies on: rolling a cylinder about its own axis changes the
// residuals only to second order (a point leaves its tangent plane by r (1 - cos a)), while a
// tilt of the same angle changes them to first order: the term adds no (biased) information
// about that roll.
TEST(PointToPlaneFactor, RollOfACylinderAboutItsAxisIsFree) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), height(-2.0, 2.0);
  const SE3 T_i(SO3Exp(Eigen::Vector3d(0.2, -0.1, 0.3)), Eigen::Vector3d(0.1, 0.2, 20.0));
  const SE3 T_j(SO3Exp(Eigen::Vector3d(-0.1, 0.3, 0.1)), Eigen::Vector3d(-0.3, 0.1, 18.0));
  const double a = 0.01, radius = 2.0;
  const SE3 roll(SO3Exp(Eigen::Vector3d(0.0, 0.0, a)), Eigen::Vector3d::Zero());  // about z
  const SE3 tilt(SO3Exp(Eigen::Vector3d(a, 0.0, 0.0)), Eigen::Vector3d::Zero());
  double max_roll = 0.0, max_tilt = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double phi = angle(rng);
    const Eigen::Vector3d n_obj(std::cos(phi), std::sin(phi), 0.0);
    const Eigen::Vector3d p_obj = radius * n_obj + Eigen::Vector3d(0, 0, height(rng));
    const Eigen::Vector3d p_i = T_i * p_obj, p_j = T_j * p_obj, n_j = T_j.rotation() * n_obj;
    max_roll =
        std::max(max_roll, std::abs(PointToPlaneFactor::Residual(T_i, T_j * roll, p_i, p_j, n_j)));
    max_tilt =
        std::max(max_tilt, std::abs(PointToPlaneFactor::Residual(T_i, T_j * tilt, p_i, p_j, n_j)));
  }
  EXPECT_LT(max_roll, 1.01 * radius * (1.0 - std::cos(a)));  // 0.1 mm
  EXPECT_GT(max_tilt, 0.01);                                 // centimetres
}

TEST(PointToPlaneFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 20; ++trial) {
    FactorGraph graph;
    graph.AddPose(PoseKey(0), test::RandomPose(rng, 3.0, 5.0));
    graph.AddPose(PoseKey(1), test::RandomPose(rng, 3.0, 5.0));
    PointToPlaneFactor factor(PoseKey(0), PoseKey(1), 3.0 * test::RandomUnit(rng),
                              2.0 * test::RandomUnit(rng), test::RandomUnit(rng), 0.05);
    test::ExpectJacobiansMatch(factor, graph);
  }
}

// Two views of a 2 x 1 x 1 m box 6 m away: 400 surface points each associated with a different
// point of the same face (ICP associations are not point identities), 1 mm noise along the
// normal, 30% gross outliers.
TEST(PointToPlaneFactor, RecoversRelativePoseWithOutliersUnderHuber) {
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, 0.001), slide(0.0, 0.05);
  std::uniform_real_distribution<double> gross(-0.5, 0.5);
  std::bernoulli_distribution is_outlier(0.3);
  const SE3 T_i(SO3Exp(Eigen::Vector3d(0.1, 0.2, -0.1)), Eigen::Vector3d(0.1, -0.2, 6.0));
  const SE3 T_j(SO3Exp(Eigen::Vector3d(0.2, -0.1, 0.3)), Eigen::Vector3d(-0.3, 0.1, 5.5));

  FactorGraph graph;
  graph.AddPose(PoseKey(0), T_i);
  graph.SetFixed(PoseKey(0));
  const SE3 start =
      T_j * SE3(SO3Exp(Eigen::Vector3d(0.05, -0.04, 0.06)), Eigen::Vector3d(0.05, -0.03, 0.04));
  graph.AddPose(PoseKey(1), start);
  int outliers = 0;
  for (int k = 0; k < 400; ++k) {
    const test::SurfacePoint s = test::RandomBoxSurfacePoint(rng, {1.0, 0.5, 0.5});
    // Another point of the same face plane: slide within the plane.
    Eigen::Vector3d t = s.n.cross(Eigen::Vector3d(0.3, 0.5, 0.8)).normalized();
    const Eigen::Vector3d q_obj = s.p + slide(rng) * t + noise(rng) * s.n;
    Eigen::Vector3d p_j = T_j * q_obj;
    if (is_outlier(rng)) {
      p_j += Eigen::Vector3d(gross(rng), gross(rng), gross(rng));
      ++outliers;
    }
    graph.AddFactor(std::make_unique<PointToPlaneFactor>(PoseKey(0), PoseKey(1), T_i * s.p, p_j,
                                                         T_j.rotation() * s.n, 0.005));
  }
  EXPECT_GT(outliers, 80);
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  const SE3 T_j_est = graph.Get<PoseVariable>(PoseKey(1)).value();
  const SE3 rel_est = T_j_est * T_i.Inverse(), rel_true = T_j * T_i.Inverse();
  EXPECT_LT(RotationGeodesicDistance(rel_est.rotation(), rel_true.rotation()), 0.2 * M_PI / 180);
  EXPECT_LT((rel_est.translation() - rel_true.translation()).norm(), 0.005);
  EXPECT_LT(report.final_cost, report.initial_cost);
}

TEST(PointToPlaneFactor, RejectsBadInput) {
  const Eigen::Vector3d p(1, 2, 3), n(0, 0, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PointToPlaneFactor(PoseKey(0), PoseKey(1), p, p, Eigen::Vector3d::Zero(), 0.01),
               std::invalid_argument);
  EXPECT_THROW(PointToPlaneFactor(PoseKey(0), PoseKey(1), Eigen::Vector3d(nan, 0, 0), p, n, 0.01),
               std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
