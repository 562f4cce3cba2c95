#include "ncslam/factors/field_prior_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "ncslam/backends/ceres_backend.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

TEST(FieldPriorFactor, ZeroAtThePriorAndTheDifferenceElsewhere) {
  Eigen::VectorXd prior(6);
  prior << 0.4, 0.5, 0.6, 0.01, -0.02, 0.03;
  EXPECT_LT(FieldPriorFactor::Residual(prior, prior).norm(), 1e-15);
  Eigen::VectorXd value = prior;
  value[2] += 0.1;
  value[4] -= 0.05;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(6);
  expected[2] = 0.1;
  expected[4] = -0.05;
  EXPECT_LT((FieldPriorFactor::Residual(value, prior) - expected).norm(), 1e-15);
  EXPECT_THROW(FieldPriorFactor::Residual(Eigen::VectorXd::Zero(5), prior), std::invalid_argument);

  // Through the graph: the whitened residual is (v - v_prior) / sigma.
  FactorGraph graph;
  const Key key = VoxelKey(kColourKey, 1, 2, 3);
  graph.AddVariable(key, std::make_unique<VectorVariable>(value));
  FieldPriorFactor factor(key, prior, NoiseModel::Isotropic(6, 0.01));
  EXPECT_EQ(factor.ResidualSize(), 6);
  EXPECT_TRUE(factor.prior().isApprox(prior));
  test::CostProbe probe(factor, graph);
  ASSERT_TRUE(probe.ok);
  EXPECT_LT((probe.r - expected / 0.01).norm(), 1e-12);
}

TEST(FieldPriorFactor, JacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(90);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {1, 2, 6, 9}) {
    for (int trial = 0; trial < 5; ++trial) {
      FactorGraph graph;
      const Key key = VoxelKey(kSdfKey, trial, -trial, dim);
      Eigen::VectorXd value(dim), prior(dim);
      for (int a = 0; a < dim; ++a) {
        value[a] = u(rng);
        prior[a] = u(rng);
      }
      graph.AddVariable(key, std::make_unique<VectorVariable>(value));
      // A full square-root information: whitening mixes the rows.
      Eigen::MatrixXd L = Eigen::MatrixXd::Identity(dim, dim) * 20.0;
      for (int r = 0; r < dim; ++r) {
        for (int c = r + 1; c < dim; ++c) L(r, c) = 5.0 * u(rng);
      }
      FieldPriorFactor factor(key, prior, NoiseModel::SqrtInformation(L));
      test::ExpectJacobiansMatch(factor, graph);
    }
  }
}

// 40 priors on one appearance vector, 1 cm noise, 25% wild: Huber recovers the truth, the plain
// mean is pulled away. Huber is convex, so one-sided outliers still bias it, by at most
// (outliers / inliers) * width * sigma (each outlier pulls with the bounded force width * sigma);
// the tolerance is that bound plus three standard errors of the inliers' mean.
TEST(FieldPriorFactor, RobustMeanOfNoisyPriorsWithOutliers) {
  std::mt19937 rng(91);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> wild(0.0, 1.0);
  std::bernoulli_distribution is_outlier(0.25);
  Eigen::VectorXd truth(3);
  truth << 0.2, 0.35, 0.1;
  const Key key = VoxelKey(kColourKey, 0, 0, 0);
  Eigen::VectorXd estimate[2];
  std::vector<Eigen::VectorXd> priors;
  int outliers = 0;
  for (int n = 0; n < 40; ++n) {
    Eigen::VectorXd p = truth + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (is_outlier(rng)) {
      p = Eigen::Vector3d(wild(rng), wild(rng), wild(rng));
      ++outliers;
    }
    priors.push_back(p);
  }
  const int inliers = 40 - outliers;
  ASSERT_GE(outliers, 6);
  const double sigma = 0.01, width = 1.345;
  for (bool robust : {true, false}) {
    FactorGraph graph;
    graph.AddVariable(key, std::make_unique<VectorVariable>(Eigen::VectorXd::Constant(3, 0.5)));
    NoiseModel noise_model = NoiseModel::Isotropic(3, sigma);
    if (robust) noise_model = noise_model.Robust(RobustKernel::Huber(width));
    for (const Eigen::VectorXd& p : priors) {
      graph.AddFactor(std::make_unique<FieldPriorFactor>(key, p, noise_model));
    }
    const SolveReport report = CeresBackend().Solve(graph);
    ASSERT_TRUE(report.usable) << report.message;
    estimate[robust ? 0 : 1] = graph.Get<VectorVariable>(key).value();
  }
  const double robust_error = (estimate[0] - truth).norm();
  const double plain_error = (estimate[1] - truth).norm();
  const double bound = static_cast<double>(outliers) / inliers * width * sigma +
                       3.0 * std::sqrt(3.0 / inliers) * sigma;
  EXPECT_LT(robust_error, bound) << estimate[0].transpose() << " outliers " << outliers;
  EXPECT_GT(plain_error, 0.05);
  EXPECT_GT(plain_error, 5.0 * robust_error);
}

TEST(FieldPriorFactor, ConstructorRejectsBadInput) {
  const Key key = VoxelKey(kSdfKey, 0, 0, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(FieldPriorFactor(key, Eigen::VectorXd::Zero(1), NoiseModel::Unit(1)));
  EXPECT_THROW(FieldPriorFactor(key, Eigen::VectorXd(), NoiseModel::Unit(1)),
               std::invalid_argument);
  EXPECT_THROW(FieldPriorFactor(key, Eigen::VectorXd::Constant(1, nan), NoiseModel::Unit(1)),
               std::invalid_argument);
  EXPECT_THROW(
      FieldPriorFactor(key, Eigen::VectorXd::Constant(2, std::numeric_limits<double>::infinity()),
                       NoiseModel::Unit(2)),
      std::invalid_argument);
  try {
    FieldPriorFactor(key, Eigen::VectorXd::Zero(6), NoiseModel::Isotropic(3, 0.1));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FieldPriorFactor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncslam
