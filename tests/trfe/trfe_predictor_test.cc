#include "ncslam/frontends/trfe/trfe_predictor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>
#include <utility>

#include "ncslam/frontends/trfe/area_uniform_points.h"
#include "ncslam/frontends/trfe/trfe_categories.h"
#include "ncslam/frontends/trfe/trfe_weights.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

const Eigen::Vector3d kSigma(3.0, 1.0, 0.3);

// A cloud in metres away from the origin, with normals of random lengths.
CloudMatrix6f RawCloud(int rows, unsigned seed) {
  std::mt19937 rng(seed);
  CloudMatrix6f cloud = test::SkewedCloud(rows, kSigma, test::RandomRotation(rng), rng);
  cloud.leftCols<3>().rowwise() += Eigen::RowVector3f(10.0f, -4.0f, 2.0f);
  std::uniform_real_distribution<float> length(0.5f, 2.0f);
  for (int i = 0; i < rows; ++i) cloud.block<1, 3>(i, 3) *= length(rng);
  return cloud;
}

// Each normalised row is (p - centroid) / scale of some input row, with the unit normal.
std::vector<int> SourceRows(const CloudMatrix6f& input, const CloudMatrix6f& out,
                            const Eigen::Vector3d& centroid, double scale) {
  std::vector<int> source;
  for (int r = 0; r < out.rows(); ++r) {
    int found = -1;
    for (int i = 0; i < input.rows() && found < 0; ++i) {
      const Eigen::Vector3d p =
          (input.block<1, 3>(i, 0).transpose().cast<double>() - centroid) / scale;
      if ((out.block<1, 3>(r, 0).transpose().cast<double>() - p).norm() < 1e-6) found = i;
    }
    EXPECT_GE(found, 0) << "row " << r << " is no input row";
    if (found < 0) continue;
    const Eigen::Vector3f n = input.block<1, 3>(found, 3).transpose().normalized();
    const Eigen::Vector3f n_out = out.block<1, 3>(r, 3).transpose();
    EXPECT_TRUE(n_out.isApprox(n, 1e-6)) << "row " << r;
    source.push_back(found);
  }
  return source;
}

TEST(NormaliseCloud, CentresAndScalesToUnitRadiusKeepingTheSizeExactly) {
  const CloudMatrix6f cloud = RawCloud(300, 1);
  Eigen::Vector3d centroid;
  double scale = 0.0;
  const CloudMatrix6f out = NormaliseCloud(cloud, 300, 5, &centroid, &scale);
  ASSERT_EQ(out.rows(), 300);
  EXPECT_TRUE(
      centroid.isApprox(cloud.leftCols<3>().cast<double>().colwise().mean().transpose(), 1e-9));
  const Eigen::MatrixXd p = out.leftCols<3>().cast<double>();
  EXPECT_LT(p.colwise().mean().norm(), 1e-6);
  EXPECT_NEAR(p.rowwise().norm().maxCoeff(), 1.0, 1e-6);
  EXPECT_LT((out.rightCols<3>().rowwise().norm().array() - 1.0f).abs().maxCoeff(), 1e-6);
  // Same size: every row once (in the original order).
  std::vector<int> source = SourceRows(cloud, out, centroid, scale);
  std::vector<int> all(300);
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(source, all);
}

TEST(NormaliseCloud, SubsamplesDistinctRowsWithTheFullCloudsCentroidAndScale) {
  const CloudMatrix6f cloud = RawCloud(400, 2);
  Eigen::Vector3d centroid;
  double scale = 0.0;
  const CloudMatrix6f out = NormaliseCloud(cloud, 150, 7, &centroid, &scale);
  ASSERT_EQ(out.rows(), 150);
  const Eigen::MatrixXd p = cloud.leftCols<3>().cast<double>();
  EXPECT_NEAR(scale, (p.rowwise() - centroid.transpose()).rowwise().norm().maxCoeff(), 1e-9);
  EXPECT_LE(out.leftCols<3>().rowwise().norm().maxCoeff(), 1.0f + 1e-6f);
  const std::vector<int> source = SourceRows(cloud, out, centroid, scale);
  EXPECT_EQ(std::set<int>(source.begin(), source.end()).size(), 150u);  // no repetition
  // Seeded: the same seed gives the same rows, another seed others.
  EXPECT_EQ(NormaliseCloud(cloud, 150, 7), out);
  EXPECT_NE(NormaliseCloud(cloud, 150, 8), out);
}

TEST(NormaliseCloud, RepeatsRowsUpToTheSizeKeepingEveryRow) {
  const CloudMatrix6f cloud = RawCloud(40, 3);
  Eigen::Vector3d centroid;
  double scale = 0.0;
  const CloudMatrix6f out = NormaliseCloud(cloud, 100, 9, &centroid, &scale);
  ASSERT_EQ(out.rows(), 100);
  const std::vector<int> source = SourceRows(cloud, out, centroid, scale);
  EXPECT_EQ(std::set<int>(source.begin(), source.end()).size(), 40u);  // all of them
  EXPECT_NEAR(out.leftCols<3>().cast<double>().rowwise().norm().maxCoeff(), 1.0, 1e-6);
}

TEST(NormaliseCloud, RejectsTooFewPointsNonFiniteValuesAndZeroExtent) {
  EXPECT_THROW(NormaliseCloud(RawCloud(15, 4), 64, 0), std::invalid_argument);
  EXPECT_NO_THROW(NormaliseCloud(RawCloud(16, 4), 64, 0));
  CloudMatrix6f nan = RawCloud(50, 5);
  nan(7, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(NormaliseCloud(nan, 64, 0), std::invalid_argument);
  CloudMatrix6f normal_nan = RawCloud(50, 5);
  normal_nan(7, 4) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(NormaliseCloud(normal_nan, 64, 0), std::invalid_argument);
  CloudMatrix6f point = RawCloud(50, 6);
  point.leftCols<3>().rowwise() = Eigen::RowVector3f(1.0f, 2.0f, 3.0f);
  EXPECT_THROW(NormaliseCloud(point, 64, 0), std::invalid_argument);
}

// Weights of a freshly built small network, with or without the principal-axes input frame.
std::filesystem::path SaveFreshNet(const std::filesystem::path& dir, bool pca_input_frame) {
  torch::manual_seed(21);
  TrfeNetOptions options = test::SmallNetOptions();
  options.pca_input_frame = pca_input_frame;
  TrfeNet net(options);
  const auto path = dir / "net.pt";
  SaveTrfeWeights(net, path);
  return path;
}

class Predictor : public ::testing::TestWithParam<bool> {
 protected:
  std::filesystem::path SaveFreshNet() { return trfe::SaveFreshNet(temp_.path(), GetParam()); }
  test::ScopedTempDir temp_;
};

void ExpectValidPrediction(const TrfePrediction& p) {
  test::ExpectProperRotation(p.R_cloud_trf);
  ASSERT_EQ(p.probabilities.size(), 3u);
  EXPECT_NEAR(std::accumulate(p.probabilities.begin(), p.probabilities.end(), 0.0), 1.0, 1e-6);
  const auto most_likely = std::max_element(p.probabilities.begin(), p.probabilities.end());
  EXPECT_EQ(p.category, most_likely - p.probabilities.begin());
  EXPECT_EQ(p.confidence, p.probabilities[p.category]);
  EXPECT_EQ(p.category_name, CategoryName(p.category));
  EXPECT_GT(p.milliseconds, 0.0);
}

TEST_P(Predictor, ReturnsARotationAndTheClassifiersProbabilities) {
  const auto path = SaveFreshNet();
  const TrfePredictor predictor(path);
  EXPECT_NE(predictor.Describe().find(path.string()), std::string::npos);
  const CloudMatrix6f cloud = RawCloud(3000, 7);
  const TrfePrediction p = predictor.Predict(cloud);
  ExpectValidPrediction(p);
  // Deterministic: the same cloud gives the same answer (eval mode, seeded resampling).
  const TrfePrediction again = predictor.Predict(cloud);
  EXPECT_EQ(again.R_cloud_trf, p.R_cloud_trf);
  EXPECT_EQ(again.probabilities, p.probabilities);
  // Fewer points than the network's 2048 are repeated up to it.
  ExpectValidPrediction(predictor.Predict(RawCloud(500, 8)));
  // A moved-from predictor hands its network over.
  TrfePredictor first(path);
  TrfePredictor moved(std::move(first));
  EXPECT_EQ(moved.Predict(cloud).R_cloud_trf, p.R_cloud_trf);
}

TEST_P(Predictor, ARotatedCloudGivesAProperRotation) {
  const TrfePredictor predictor(SaveFreshNet());
  const CloudMatrix6f cloud = RawCloud(2500, 9);
  std::mt19937 rng(10);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  const CloudMatrix6f rotated = RotateCloud(cloud, R.transpose());  // p -> R p
  ExpectValidPrediction(predictor.Predict(rotated));
  ExpectValidPrediction(predictor.Predict(RotateCloud(cloud, PrincipalAxes(cloud))));
}

// In the principal-axes input frame the network sees the same input whatever the cloud's
// orientation, so even an untrained network's answer turns with the cloud.
TEST(TrfePredictor, WithThePrincipalAxesFrameThePredictionTurnsWithTheCloud) {
  test::ScopedTempDir temp;
  const TrfePredictor predictor(SaveFreshNet(temp.path(), /*pca_input_frame=*/true));
  const CloudMatrix6f cloud = RawCloud(2500, 11);
  const TrfePrediction p = predictor.Predict(cloud);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    const TrfePrediction q = predictor.Predict(RotateCloud(cloud, R.transpose()));
    EXPECT_EQ(q.category, p.category);
    EXPECT_NEAR(q.confidence, p.confidence, 1e-4);
    EXPECT_TRUE(q.R_cloud_trf.isApprox(R * p.R_cloud_trf, 1e-3)) << q.R_cloud_trf << "\nvs\n"
                                                                 << R * p.R_cloud_trf;
  }
}

// The learned origin: none without a regressor; with zero weights the seen surface's
// area-uniform centroid; with a bias, a point that turns and moves with the cloud.
TEST(TrfePredictor, TheLearnedOriginTurnsAndMovesWithTheCloud) {
  test::ScopedTempDir temp;
  const CloudMatrix6f cloud = RawCloud(2500, 13);
  const std::filesystem::path plain = SaveFreshNet(temp.path(), /*pca_input_frame=*/true);
  EXPECT_FALSE(TrfePredictor(plain).Predict(cloud).has_origin);

  TrfeNet net = LoadTrfeWeights(plain);
  TrfeOriginRegressor zero;
  const int rows = static_cast<int>(net->FeatureWidth()) + kOriginQuantileFeatures + 1;
  for (int k = 0; k < net->options().num_categories; ++k) {
    zero.weights.push_back(Eigen::MatrixXd::Zero(rows, 3));
  }
  net->set_origin_regressor(zero);
  SaveTrfeWeights(net, temp.path() / "zero.pt");
  const TrfePrediction p0 = TrfePredictor(temp.path() / "zero.pt").Predict(cloud);
  ASSERT_TRUE(p0.has_origin);
  // (The reference is taken on the network's 2048-row subset in its input frame, whose voxels
  // are not those of the cloud's frame, hence the tolerance.)
  EXPECT_LT((p0.origin - AreaUniformCentroid(cloud, kOriginVoxel * p0.scale)).norm(),
            0.05 * p0.scale);

  TrfeOriginRegressor biased = zero;
  for (Eigen::MatrixXd& W : biased.weights) W.row(rows - 1) << 0.3, -0.2, 0.1;
  net->set_origin_regressor(biased);
  SaveTrfeWeights(net, temp.path() / "biased.pt");
  const TrfePredictor predictor(temp.path() / "biased.pt");
  const TrfePrediction p = predictor.Predict(cloud);
  EXPECT_NEAR((p.origin - p0.origin).norm(), std::sqrt(0.14) * p.scale, 1e-3 * p.scale);
  std::mt19937 rng(14);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  const Eigen::Vector3d t(-3.0, 7.0, 1.5);
  CloudMatrix6f moved = RotateCloud(cloud, R.transpose());
  moved.leftCols<3>().rowwise() += t.transpose().cast<float>();
  const TrfePrediction q = predictor.Predict(moved);
  EXPECT_LT((q.origin - (R * p.origin + t)).norm(), 1e-3 * p.scale);
}

INSTANTIATE_TEST_SUITE_P(InputFrame, Predictor, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Pca" : "Raw"; });

TEST(TrfePredictor, AMissingWeightsFileNamesTheFile) {
  try {
    TrfePredictor predictor("/nonexistent/ncslam/trfe.pt");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ncslam/trfe.pt"), std::string::npos);
  }
}

}  // namespace
}  // namespace ncslam::trfe
