#include "ncslam/frontends/trfe/trfe_origin_regressor.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "ncslam/frontends/trfe/area_uniform_points.h"

namespace ncslam::trfe {
namespace {

// Known answer from noisy data: offsets that are a linear map of the features (a different map
// per category) plus noise are recovered, and a category without clouds answers the reference.
TEST(FitOriginRegressor, RecoversAKnownLinearMapPerCategory) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const int width = 12;
  std::vector<Eigen::MatrixXd> truth;
  for (int k = 0; k < 2; ++k) truth.push_back(Eigen::MatrixXd::Random(width, 3));
  std::vector<Eigen::VectorXd> features;
  std::vector<Eigen::Vector3d> offsets;
  std::vector<int> categories;
  for (int i = 0; i < 2000; ++i) {
    Eigen::VectorXd x(width);
    for (int j = 0; j < width - 1; ++j) x[j] = n(rng);
    x[width - 1] = 1.0;
    const int k = i % 2;
    const Eigen::Vector3d noise(0.01 * n(rng), 0.01 * n(rng), 0.01 * n(rng));
    features.push_back(x);
    offsets.push_back(truth[k].transpose() * x + noise);
    categories.push_back(k);
  }
  const TrfeOriginRegressor r = FitOriginRegressor(features, offsets, categories, 3, 1e-6);
  ASSERT_EQ(r.weights.size(), 3u);
  EXPECT_EQ(r.clouds, (std::vector<int>{1000, 1000, 0}));
  for (int k = 0; k < 2; ++k) EXPECT_LT((r.weights[k] - truth[k]).cwiseAbs().maxCoeff(), 2e-3);
  OriginGeometry g;
  g.reference = Eigen::Vector3d(0.1, -0.2, 0.3);
  EXPECT_LT(
      (r.Predict(1, features[1], g) - (g.reference + truth[1].transpose() * features[1])).norm(),
      1e-2);
  EXPECT_EQ(r.Predict(2, features[0], g), g.reference);  // no clouds: zero weights
}

// The ridge weight pulls the map towards zero (the answer towards the reference).
TEST(FitOriginRegressor, ALargerLambdaShrinksTheMap) {
  std::vector<Eigen::VectorXd> features;
  std::vector<Eigen::Vector3d> offsets;
  for (int i = 0; i < 50; ++i) {
    Eigen::VectorXd x(2);
    x << 0.1 * i, 1.0;
    features.push_back(x);
    offsets.push_back(Eigen::Vector3d(0.2 * i, 0, 1));
  }
  const std::vector<int> categories(50, 0);
  const double small = FitOriginRegressor(features, offsets, categories, 1, 1e-6).weights[0].norm();
  const double large = FitOriginRegressor(features, offsets, categories, 1, 10.0).weights[0].norm();
  EXPECT_LT(large, 0.5 * small);
}

TEST(FitOriginRegressor, BadInputIsAClearError) {
  const std::vector<Eigen::VectorXd> x{Eigen::VectorXd::Ones(3), Eigen::VectorXd::Ones(3)};
  const std::vector<Eigen::Vector3d> y{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  EXPECT_THROW(FitOriginRegressor({}, {}, {}, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(FitOriginRegressor(x, {y[0]}, {0, 0}, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(FitOriginRegressor(x, y, {0, 0}, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(FitOriginRegressor(x, y, {0, 3}, 2, 1.0), std::invalid_argument);
  std::vector<Eigen::VectorXd> bad = x;
  bad[1][0] = std::nan("");
  EXPECT_THROW(FitOriginRegressor(bad, y, {0, 0}, 1, 1.0), std::invalid_argument);
  bad[1] = Eigen::VectorXd::Ones(4);
  EXPECT_THROW(FitOriginRegressor(bad, y, {0, 0}, 1, 1.0), std::invalid_argument);
  const TrfeOriginRegressor r = FitOriginRegressor(x, y, {0, 0}, 1, 1.0);
  EXPECT_THROW(r.Predict(1, x[0], {}), std::invalid_argument);                      // category
  EXPECT_THROW(r.Predict(0, Eigen::VectorXd::Ones(5), {}), std::invalid_argument);  // width
}

// The reference is the area-uniform centroid; the quantile features are measured from it.
TEST(MakeOriginGeometry, QuantilesAboutTheAreaUniformCentroid) {
  // 1001 points evenly along X in [0, 2] (one voxel each), and 3000 more piled at x = 2.
  CloudMatrix6f cloud = CloudMatrix6f::Zero(4001, 6);
  for (int i = 0; i <= 1000; ++i) cloud(i, 0) = static_cast<float>(0.002 * i);
  for (int i = 1001; i < 4001; ++i) cloud(i, 0) = 2.0f;
  const OriginGeometry g = MakeOriginGeometry(cloud);
  EXPECT_LT((g.reference - AreaUniformCentroid(cloud, kOriginVoxel)).norm(), 1e-12);
  // The pile counts once: the 41 voxels (40 along the line, one at x = 2) average 1.024.
  EXPECT_NEAR(g.reference.x(), 1.024, 0.002);
  ASSERT_EQ(g.quantiles.size(), kOriginQuantileFeatures);
  // Along X: the 1% quantile is near 0.08 (of all 4001 rows), the median at 2 (the pile).
  EXPECT_NEAR(g.quantiles[0], 0.08 - g.reference.x(), 0.01);
  EXPECT_NEAR(g.quantiles[2], 2.0 - g.reference.x(), 1e-6);
  for (int k = 5; k < 15; ++k) EXPECT_NEAR(g.quantiles[k], 0.0, 1e-6);  // Y and Z are flat
  const Eigen::VectorXd x = OriginFeatures(Eigen::Vector2d(3, 4), g);
  ASSERT_EQ(x.size(), 2 + kOriginQuantileFeatures + 1);
  EXPECT_EQ(x[0], 3);
  EXPECT_EQ(x[x.size() - 1], 1.0);
  EXPECT_THROW(MakeOriginGeometry(CloudMatrix6f(0, 6)), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::trfe
