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

// With every head's last layer reduced to its bias, the outputs are known: the category, the
// lines, the direction logits, and so the rotation and the direction confidence.
TEST(PredictBatch, ReportsTheChosenDirectionsProbabilityForTheAxesTheCategoryDefines) {
  torch::manual_seed(6);
  TrfeNet net(test::SmallNetOptions());
  auto params = net->named_parameters();
  const double logit_x = -1.5, logit_y = 0.7;
  {
    torch::NoGradGuard no_grad;
    for (int e = 0; e < 3; ++e) {
      params["experts." + std::to_string(e) + ".4.weight"].zero_();
      // X along -e_z (canonical +e_z, then reversed by logit_x < 0), Y along +e_x.
      params["experts." + std::to_string(e) + ".4.bias"].copy_(
          torch::tensor({0.0, 0.0, -2.0, 3.0, 0.0, 0.0, logit_x, logit_y}));
    }
    params["classifier.4.weight"].zero_();
  }
  const auto clouds = Clouds(1, 120, 7);
  const Eigen::Matrix3d R_cloud_input = PrincipalAxes(clouds[0]);
  auto sigmoid = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  const double expected[3] = {sigmoid(1.5) * sigmoid(0.7), 1.0, sigmoid(1.5)};
  for (int category = 0; category < 3; ++category) {
    {
      torch::NoGradGuard no_grad;
      auto bias = torch::full({3}, -5.0);
      bias[category] = 5.0;
      params["classifier.4.bias"].copy_(bias);
    }
    const TrfePrediction p = PredictBatch(*net, clouds).front();
    ASSERT_EQ(p.category, category);
    EXPECT_NEAR(p.direction_confidence, expected[category], 1e-6) << category;
    const Eigen::Matrix3d R_input = R_cloud_input.transpose() * p.R_cloud_trf;
    EXPECT_TRUE(R_input.col(0).isApprox(-Eigen::Vector3d::UnitZ(), 1e-5)) << R_input;
    EXPECT_TRUE(R_input.col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-5)) << R_input;
  }
}

}  // namespace
}  // namespace ncslam::trfe
