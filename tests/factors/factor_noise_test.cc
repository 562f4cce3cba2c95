// Noise models through real factors: the whitened cost Factor::CreateCost hands Ceres, and what
// a solve does with it.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/factors/point_to_point_factor.h"
#include "ncslam/factors/pose_prior_factor.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

// A random upper-triangular square-root information with diagonal in [lo, hi] and off-diagonal
// entries up to `coupling` times the diagonal's scale.
Eigen::MatrixXd RandomSqrtInformation(std::mt19937& rng, int dim, double lo, double hi,
                                      double coupling) {
  std::uniform_real_distribution<double> diagonal(lo, hi), off(-1.0, 1.0);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(dim, dim);
  for (int i = 0; i < dim; ++i) {
    L(i, i) = diagonal(rng);
    for (int j = i + 1; j < dim; ++j) L(i, j) = coupling * lo * off(rng);
  }
  return L;
}

// ceres::GradientChecker on a factor's whitened cost, through the manifolds of its variables.
void ExpectGradientCheckerPasses(const Factor& factor, FactorGraph& graph) {
  test::CostProbe probe(factor, graph);
  ASSERT_TRUE(probe.ok);
  std::vector<const ceres::Manifold*> manifolds;
  for (const auto& m : probe.manifolds) manifolds.push_back(m.get());
  const ceres::GradientChecker checker(probe.cost.get(), &manifolds, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults results;
  std::vector<const double*> blocks(probe.blocks.begin(), probe.blocks.end());
  EXPECT_TRUE(checker.Probe(blocks.data(), 1e-7, &results)) << results.error_log;
}

// The whitened cost is L r with Jacobians L J, for a diagonal and a full L: compared with the
// same factor under a unit model, and checked against numeric differences on the manifold.
TEST(FactorNoise, WhitenedCostHasJacobiansLTimesJ) {
  std::mt19937 rng(90);
  for (int trial = 0; trial < 10; ++trial) {
    FactorGraph graph;
    graph.AddPose(PoseKey(0), test::RandomPose(rng, 3.0, 5.0));
    graph.AddPose(PoseKey(1), test::RandomPose(rng, 3.0, 5.0));
    const Eigen::Vector3d p_i = 2.0 * test::RandomUnit(rng), p_j = 2.0 * test::RandomUnit(rng);
    // Within 2.5 rad of the pose: the prior's residual flips sign at a half turn.
    const SE3 T_prior =
        graph.Get<PoseVariable>(PoseKey(1)).value() * test::RandomPose(rng, 2.5, 2.0);
    const Eigen::MatrixXd L3 = RandomSqrtInformation(rng, 3, 20.0, 200.0, 0.5);
    const Eigen::MatrixXd L6 = RandomSqrtInformation(rng, 6, 5.0, 50.0, 0.5);
    const Eigen::VectorXd sigmas = Eigen::Vector3d(0.01, 0.02, 0.05);

    struct Case {
      std::unique_ptr<Factor> unit, weighted;
      Eigen::MatrixXd L;
    };
    std::vector<Case> cases;
    cases.push_back({std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p_i, p_j,
                                                          NoiseModel::Unit(3)),
                     std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p_i, p_j,
                                                          NoiseModel::SqrtInformation(L3)),
                     L3});
    cases.push_back({std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p_i, p_j,
                                                          NoiseModel::Unit(3)),
                     std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p_i, p_j,
                                                          NoiseModel::Diagonal(sigmas)),
                     Eigen::MatrixXd(sigmas.cwiseInverse().asDiagonal())});
    cases.push_back(
        {std::make_unique<PosePriorFactor>(PoseKey(1), T_prior, NoiseModel::Unit(6)),
         std::make_unique<PosePriorFactor>(PoseKey(1), T_prior, NoiseModel::SqrtInformation(L6)),
         L6});
    for (const Case& c : cases) {
      const test::CostProbe unit(*c.unit, graph), weighted(*c.weighted, graph);
      ASSERT_TRUE(unit.ok && weighted.ok);
      const double r_scale = (c.L * unit.r).cwiseAbs().maxCoeff();
      EXPECT_LE((weighted.r - c.L * unit.r).cwiseAbs().maxCoeff(), 1e-13 * r_scale);
      for (size_t b = 0; b < unit.J_ambient.size(); ++b) {
        const Eigen::MatrixXd LJ = c.L * unit.J_ambient[b];
        EXPECT_LE((weighted.J_ambient[b] - LJ).cwiseAbs().maxCoeff(),
                  1e-13 * std::max(1.0, LJ.cwiseAbs().maxCoeff()))
            << c.weighted->TypeName() << " block " << b;
      }
      ExpectGradientCheckerPasses(*c.weighted, graph);
      test::ExpectJacobiansMatch(*c.weighted, graph, 1e-7);
    }
  }
}

// Two priors on one pose, 1 cm and 3 cm (isotropic): the solve is their information-weighted
// mean, t = (t_1 / s_1^2 + t_2 / s_2^2) / (1 / s_1^2 + 1 / s_2^2), 9 : 1 towards the first. With
// full translation models the same holds with the information matrices A_k = L_k^T L_k:
// t = (A_1 + A_2)^-1 (A_1 t_1 + A_2 t_2).
TEST(FactorNoise, SolveWeighsFactorsByTheirSigmas) {
  std::mt19937 rng(91);
  const Eigen::Quaterniond q = SO3Exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  const Eigen::Vector3d t_1(1.0, 2.0, 3.0), t_2(1.4, 1.6, 3.2);
  {
    FactorGraph graph;
    graph.AddPose(PoseKey(0),
                  SE3(q * SO3Exp(Eigen::Vector3d(0.1, 0.0, 0.0)), Eigen::Vector3d::Zero()));
    graph.AddFactor(std::make_unique<PosePriorFactor>(PoseKey(0), SE3(q, t_1), 0.01, 0.01));
    graph.AddFactor(std::make_unique<PosePriorFactor>(PoseKey(0), SE3(q, t_2), 0.03, 0.01));
    const SolveReport report = CeresBackend().Solve(graph);
    ASSERT_TRUE(report.usable) << report.message;
    const SE3 T = graph.Get<PoseVariable>(PoseKey(0)).value();
    // Solver tolerance: measured 1e-8; the unweighted mean is 0.2 m away.
    EXPECT_LT((T.translation() - (0.9 * t_1 + 0.1 * t_2)).norm(), 1e-6) << T.translation();
    EXPECT_LT(RotationGeodesicDistance(T.rotation(), q), 1e-6);
  }
  // The prior's residual is in the prior's frame (dt = R^T (t - t_k)); both priors share R, so
  // A_k in the SRF is R A_k R^T.
  const Eigen::Matrix3d R = q.toRotationMatrix();
  Eigen::Matrix3d A_sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b_sum = Eigen::Vector3d::Zero();
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3(q, Eigen::Vector3d::Zero()));
  for (const Eigen::Vector3d& t_k : {t_1, t_2}) {
    Eigen::MatrixXd L = Eigen::MatrixXd::Identity(6, 6) * 100.0;  // rotation: 0.01 rad
    L.topLeftCorner<3, 3>() = RandomSqrtInformation(rng, 3, 20.0, 200.0, 1.0);
    const Eigen::Matrix3d L_t = L.topLeftCorner<3, 3>();
    const Eigen::Matrix3d A = R * L_t.transpose() * L_t * R.transpose();
    A_sum += A;
    b_sum += A * t_k;
    graph.AddFactor(
        std::make_unique<PosePriorFactor>(PoseKey(0), SE3(q, t_k), NoiseModel::SqrtInformation(L)));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  const Eigen::Vector3d expected = A_sum.ldlt().solve(b_sum);
  const SE3 T = graph.Get<PoseVariable>(PoseKey(0)).value();
  EXPECT_LT((T.translation() - expected).norm(), 1e-6)
      << T.translation().transpose() << " vs " << expected.transpose();
}

// A kernel on a sigma-weighted residual has its width in sigmas: the same data and kernel width
// 1.5 under sigmas of 1 mm and 1 cm treat the same 5 mm outlier differently (linear under 1 mm,
// quadratic under 1 cm), so the two solves differ as the weights say.
TEST(FactorNoise, KernelWidthIsInSigmas) {
  const Eigen::Vector3d t_true(0.0, 0.0, 5.0);
  auto solve = [&](double sigma) {
    FactorGraph graph;
    graph.AddPose(PoseKey(0), SE3(Eigen::Quaterniond::Identity(), t_true));
    graph.SetFixed(PoseKey(0));
    graph.AddPose(PoseKey(1), SE3());
    const NoiseModel noise = NoiseModel::Isotropic(3, sigma).Robust(RobustKernel::Huber(1.5));
    // Ten exact matches of frame 1 = frame 0 and one 5 mm off, all along x.
    for (int k = 0; k < 11; ++k) {
      const Eigen::Vector3d p(0.1 * k, 0.05 * (k % 3), 0.2 * (k % 2));
      const Eigen::Vector3d offset =
          k == 10 ? Eigen::Vector3d(0.005, 0.0, 0.0) : Eigen::Vector3d::Zero();
      graph.AddFactor(
          std::make_unique<PointToPointFactor>(PoseKey(0), PoseKey(1), p, p + offset, noise));
    }
    EXPECT_TRUE(CeresBackend().Solve(graph).usable);
    return graph.Get<PoseVariable>(PoseKey(1)).value();
  };
  const SE3 coarse = solve(0.01), fine = solve(0.001);
  // Under 1 cm the outlier is 0.5 sigma: least squares. Under 1 mm it is 5 sigma: Huber caps its
  // pull, so the estimate moves less towards it.
  const double pull_coarse = (coarse.translation() - t_true).norm();
  const double pull_fine = (fine.translation() - t_true).norm();
  EXPECT_GT(pull_coarse, 0.0);
  EXPECT_LT(pull_fine, 0.5 * pull_coarse) << pull_fine << " vs " << pull_coarse;
}

}  // namespace
}  // namespace ncslam
