#include "ncslam/factors/field_curvature_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/factors/field_prior_factor.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

Key SdfKey(int i) { return VoxelKey(kSdfKey, i, 0, 0); }

TEST(FieldCurvatureFactor, ZeroForLinearFieldsTwiceTheCurvatureOtherwise) {
  std::mt19937 rng(100);
  for (int dim : {1, 6}) {
    const Eigen::VectorXd a = Eigen::VectorXd::Random(dim), b = Eigen::VectorXd::Random(dim);
    const Eigen::VectorXd c = Eigen::VectorXd::Random(dim);
    auto linear = [&](double i) -> Eigen::VectorXd { return a + i * b; };
    auto quadratic = [&](double i) -> Eigen::VectorXd { return a + i * b + i * i * c; };
    for (double i : {-3.0, 0.0, 7.0}) {
      EXPECT_LT(FieldCurvatureFactor::Residual(linear(i - 1), linear(i), linear(i + 1)).norm(),
                1e-14);
      // (i-1)^2 - 2 i^2 + (i+1)^2 = 2: r = 2 c, whatever the slope.
      EXPECT_LT((FieldCurvatureFactor::Residual(quadratic(i - 1), quadratic(i), quadratic(i + 1)) -
                 2.0 * c)
                    .norm(),
                1e-13);
    }
  }
  EXPECT_THROW(FieldCurvatureFactor::Residual(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2),
                                              Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

TEST(FieldCurvatureFactor, JacobiansAreIMinusTwoIAndIAndMatchNumeric) {
  std::mt19937 rng(101);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {1, 3, 6}) {
    for (int trial = 0; trial < 4; ++trial) {
      FactorGraph graph;
      const Key keys[3] = {VoxelKey(kColourKey, 4, trial - 1, 0), VoxelKey(kColourKey, 4, trial, 0),
                           VoxelKey(kColourKey, 4, trial + 1, 0)};
      for (Key key : keys) {
        Eigen::VectorXd value(dim);
        for (int a = 0; a < dim; ++a) value[a] = u(rng);
        graph.AddVariable(key, std::make_unique<VectorVariable>(value));
      }
      Eigen::VectorXd sigmas(dim);
      for (int a = 0; a < dim; ++a) sigmas[a] = 0.01 * (1.0 + a);
      FieldCurvatureFactor factor(keys[0], keys[1], keys[2], dim, NoiseModel::Diagonal(sigmas));
      test::ExpectJacobiansMatch(factor, graph);

      FieldCurvatureFactor unit(keys[0], keys[1], keys[2], dim, NoiseModel::Unit(dim));
      test::CostProbe probe(unit, graph);
      ASSERT_TRUE(probe.ok);
      const double weights[3] = {1.0, -2.0, 1.0};
      for (int b = 0; b < 3; ++b) {
        EXPECT_TRUE(probe.J_ambient[b].isApprox(weights[b] * Eigen::MatrixXd::Identity(dim, dim)))
            << probe.J_ambient[b];
      }
    }
  }
}

// A 1-D chain of SDF vertices across a plane (the signed distance is linear along the chain)
// with noisy priors from the fused field, 4 of them wild: the robust priors and the curvature
// term together smooth the chain back towards the line; the priors alone stay as noisy as they
// are.
TEST(FieldCurvatureFactor, SmoothsANoisyChainBackToTheLinearTruth) {
  std::mt19937 rng(102);
  std::normal_distribution<double> noise(0.0, 0.004);
  const double h = 0.01;
  const int n = 41;
  std::vector<double> truth(n), prior(n);
  for (int i = 0; i < n; ++i) {
    truth[i] = h * i - 0.2;  // the plane x = 0.2 m
    prior[i] = truth[i] + noise(rng);
  }
  for (int i : {5, 17, 18, 33}) prior[i] += (i % 2 == 0 ? 0.05 : -0.04);  // 4-5 voxels off

  auto rms = [&](const std::vector<double>& values) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += (values[i] - truth[i]) * (values[i] - truth[i]);
    return std::sqrt(sum / n);
  };
  auto max_error = [&](const std::vector<double>& values) {
    double m = 0.0;
    for (int i = 0; i < n; ++i) m = std::max(m, std::abs(values[i] - truth[i]));
    return m;
  };

  FactorGraph graph;
  for (int i = 0; i < n; ++i) {
    graph.AddVariable(SdfKey(i),
                      std::make_unique<VectorVariable>(Eigen::VectorXd::Constant(1, prior[i])));
    graph.AddFactor(std::make_unique<FieldPriorFactor>(
        SdfKey(i), Eigen::VectorXd::Constant(1, prior[i]),
        NoiseModel::Isotropic(1, 0.004).Robust(RobustKernel::Huber(1.345))));
  }
  for (int i = 1; i + 1 < n; ++i) {
    graph.AddFactor(std::make_unique<FieldCurvatureFactor>(SdfKey(i - 1), SdfKey(i), SdfKey(i + 1),
                                                           1, NoiseModel::Isotropic(1, 0.0005)));
  }
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  std::vector<double> smoothed(n);
  for (int i = 0; i < n; ++i) smoothed[i] = graph.Get<VectorVariable>(SdfKey(i)).value()[0];

  EXPECT_GT(rms(prior), 0.01);
  EXPECT_LT(rms(smoothed), 0.25 * rms(prior)) << rms(smoothed) << " vs " << rms(prior);
  EXPECT_GT(max_error(prior), 0.045);
  EXPECT_LT(max_error(smoothed), 0.15 * max_error(prior)) << max_error(smoothed);
  // The slope (the SDF's unit gradient along the chain) survives: a first difference would
  // flatten it.
  EXPECT_NEAR((smoothed[n - 1] - smoothed[0]) / (h * (n - 1)), 1.0, 0.03);
}

TEST(FieldCurvatureFactor, LeavesAnExactPlaneUntouched) {
  FactorGraph graph;
  const int n = 10;
  for (int i = 0; i < n; ++i) {
    const double s = 0.02 * i - 0.05;
    graph.AddVariable(SdfKey(i), std::make_unique<VectorVariable>(Eigen::VectorXd::Constant(1, s)));
    graph.AddFactor(std::make_unique<FieldPriorFactor>(SdfKey(i), Eigen::VectorXd::Constant(1, s),
                                                       NoiseModel::Isotropic(1, 0.01)));
  }
  for (int i = 1; i + 1 < n; ++i) {
    graph.AddFactor(std::make_unique<FieldCurvatureFactor>(SdfKey(i - 1), SdfKey(i), SdfKey(i + 1),
                                                           1, NoiseModel::Isotropic(1, 1e-4)));
  }
  // Start off the truth so the solver has to move.
  for (int i = 0; i < n; ++i) graph.Get<VectorVariable>(SdfKey(i)).value()[0] += 0.003 * (i % 3);
  const SolveReport report = CeresBackend().Solve(graph);
  ASSERT_TRUE(report.usable) << report.message;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(graph.Get<VectorVariable>(SdfKey(i)).value()[0], 0.02 * i - 0.05, 1e-7) << i;
  }
}

TEST(FieldCurvatureFactor, ConstructorRejectsBadInput) {
  const Key a = SdfKey(0), b = SdfKey(1), c = SdfKey(2);
  EXPECT_NO_THROW(FieldCurvatureFactor(a, b, c, 1, NoiseModel::Unit(1)));
  EXPECT_NO_THROW(FieldCurvatureFactor(a, b, c, 6, NoiseModel::Isotropic(6, 0.1)));
  EXPECT_THROW(FieldCurvatureFactor(a, b, c, 0, NoiseModel::Unit(1)), std::invalid_argument);
  EXPECT_THROW(FieldCurvatureFactor(a, b, c, -1, NoiseModel::Unit(1)), std::invalid_argument);
  EXPECT_THROW(FieldCurvatureFactor(a, b, c, 6, NoiseModel::Unit(1)), std::invalid_argument);
  EXPECT_THROW(FieldCurvatureFactor(a, a, c, 1, NoiseModel::Unit(1)), std::invalid_argument);
  EXPECT_THROW(FieldCurvatureFactor(a, b, a, 1, NoiseModel::Unit(1)), std::invalid_argument);
  try {
    FieldCurvatureFactor(a, b, c, 3, NoiseModel::Unit(2));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FieldCurvatureFactor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncslam
