#include "frontends/trfe/trfe_inference.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

std::vector<CloudMatrix6f> Clouds(int count, int rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<CloudMatrix6f> clouds;
  for (int i = 0; i < count; ++i) {
    clouds.push_back(
        test::SkewedCloud(rows, Eigen::Vector3d(3.0, 1.0, 0.3), test::RandomRotation(rng), rng));
  }
  return clouds;
}

TEST(StackInput, StacksTheCloudsInTheirPrincipalAxesOrAsTheyAre) {
  const auto clouds = Clouds(3, 100, 1);
  for (bool pca : {false, true}) {
    std::vector<Eigen::Matrix3d> R_cloud_input;
    auto input = StackInput(clouds, pca, &R_cloud_input);
    ASSERT_EQ(input.sizes(), (std::vector<int64_t>{3, 100, 6}));
    ASSERT_EQ(R_cloud_input.size(), 3u);
    for (int b = 0; b < 3; ++b) {
      const Eigen::Matrix3d R = pca ? PrincipalAxes(clouds[b]) : Eigen::Matrix3d::Identity();
      EXPECT_TRUE(R_cloud_input[b].isApprox(R, 1e-12));
      const CloudMatrix6f expected = RotateCloud(clouds[b], R);
      auto row = input[b].contiguous();
      EXPECT_EQ(Eigen::Map<const CloudMatrix6f>(row.data_ptr<float>(), 100, 6), expected);
    }
  }
}

TEST(StackInput, RejectsAnEmptyBatchAndCloudsOfDifferentSizes) {
  std::vector<Eigen::Matrix3d> R;
  EXPECT_THROW(StackInput({}, true, &R), std::invalid_argument);
  auto clouds = Clouds(2, 80, 2);
  clouds.push_back(Clouds(1, 81, 3).front());
  EXPECT_THROW(StackInput(clouds, false, &R), std::invalid_argument);
}

TEST(ToMatrices, CopiesEachMatrixRowMajor) {
  auto t = torch::arange(18, torch::kFloat).reshape({2, 3, 3});
  const auto R = ToMatrices(t);
  ASSERT_EQ(R.size(), 2u);
  EXPECT_EQ(R[1](0, 2), 11.0);
  EXPECT_EQ(R[0](2, 1), 7.0);
}

// In eval mode batch norm uses its running statistics: a cloud's prediction does not depend on
// the rest of its batch.
TEST(PredictBatch, APredictionDoesNotDependOnTheRestOfTheBatch) {
  torch::manual_seed(4);
  TrfeNet net(test::SmallNetOptions());
  net->train();  // PredictBatch switches to eval mode itself
  const auto clouds = Clouds(3, 120, 5);
  const auto batch = PredictBatch(*net, clouds);
  EXPECT_FALSE(net->is_training());
  ASSERT_EQ(batch.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    const TrfePrediction single = PredictBatch(*net, {clouds[b]}).front();
    EXPECT_EQ(single.category, batch[b].category);
    EXPECT_TRUE(single.R_cloud_trf.isApprox(batch[b].R_cloud_trf, 1e-5));
    EXPECT_NEAR(single.confidence, batch[b].confidence, 1e-5);
    test::ExpectProperRotation(single.R_cloud_trf);
  }
  EXPECT_FALSE(batch[0].R_cloud_trf.isApprox(batch[1].R_cloud_trf, 1e-3));
}

}  // namespace
}  // namespace ncslam::trfe
