#include "ncslam/frontends/trfe/trfe_inference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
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

// Makes the heads ignore their input: expert e outputs outputs[e] (its last layer's bias), the
// classifier the bias ForceCategory sets.
void FixHeads(TrfeNet& net, const std::vector<std::vector<float>>& outputs) {
  torch::NoGradGuard no_grad;
  auto params = net->named_parameters();
  for (size_t e = 0; e < outputs.size(); ++e) {
    params["experts." + std::to_string(e) + ".4.weight"].zero_();
    params["experts." + std::to_string(e) + ".4.bias"].copy_(torch::tensor(outputs[e]));
  }
  params["classifier.4.weight"].zero_();
}

// The classifier of a FixHeads network then chooses `category`.
void ForceCategory(TrfeNet& net, int category) {
  torch::NoGradGuard no_grad;
  auto bias = torch::full({3}, -5.0);
  bias[category] = 5.0;
  net->named_parameters()["classifier.4.bias"].copy_(bias);
}

TEST(StackInput, StacksTheCloudsInTheirInputFrameOrAsTheyAre) {
  const auto clouds = Clouds(3, 100, 1);
  for (InputFrame frame :
       {InputFrame::kRaw, InputFrame::kPrincipalAxes, InputFrame::kFaceAligned}) {
    std::vector<Eigen::Matrix3d> R_cloud_input;
    auto input = StackInput(clouds, frame, &R_cloud_input);
    ASSERT_EQ(input.sizes(), (std::vector<int64_t>{3, 100, 6}));
    ASSERT_EQ(R_cloud_input.size(), 3u);
    for (int b = 0; b < 3; ++b) {
      const Eigen::Matrix3d R = frame == InputFrame::kRaw             ? Eigen::Matrix3d::Identity()
                                : frame == InputFrame::kPrincipalAxes ? PrincipalAxes(clouds[b])
                                                                      : FaceAlignedAxes(clouds[b]);
      EXPECT_TRUE(R_cloud_input[b].isApprox(R, 1e-12));
      const CloudMatrix6f expected = RotateCloud(clouds[b], R);
      auto row = input[b].contiguous();
      EXPECT_EQ(Eigen::Map<const CloudMatrix6f>(row.data_ptr<float>(), 100, 6), expected);
    }
  }
}

TEST(StackInput, RejectsAnEmptyBatchAndCloudsOfDifferentSizes) {
  std::vector<Eigen::Matrix3d> R;
  EXPECT_THROW(StackInput({}, InputFrame::kPrincipalAxes, &R), std::invalid_argument);
  auto clouds = Clouds(2, 80, 2);
  clouds.push_back(Clouds(1, 81, 3).front());
  EXPECT_THROW(StackInput(clouds, InputFrame::kRaw, &R), std::invalid_argument);
}

TEST(StackInput, TurnsEachCloudByItsPrincipalAxesFlip) {
  const auto clouds = Clouds(4, 100, 11);
  std::vector<Eigen::Matrix3d> R_cloud_input;
  auto input = StackInput(clouds, InputFrame::kPrincipalAxes, &R_cloud_input, {0, 1, 2, 3});
  for (int b = 0; b < 4; ++b) {
    const Eigen::Matrix3d R = PrincipalAxes(clouds[b]) * PrincipalAxesFlip(b);
    EXPECT_TRUE(R_cloud_input[b].isApprox(R, 1e-12)) << b;
    auto row = input[b].contiguous();
    EXPECT_EQ(Eigen::Map<const CloudMatrix6f>(row.data_ptr<float>(), 100, 6),
              RotateCloud(clouds[b], R));
  }
  EXPECT_THROW(StackInput(clouds, InputFrame::kPrincipalAxes, &R_cloud_input, {0, 1}),
               std::invalid_argument);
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

// A part head's answer per centre: the centres are rows of the cloud as given (before the input
// frame's rotation) and their parts the head's most probable class; none without the head.
TEST(PredictBatch, NamesThePartOfEachCentreWithAPartHead) {
  torch::manual_seed(8);
  TrfeNetOptions options = test::SmallNetOptions();
  options.part_classes = 7;
  TrfeNet net(options);
  {
    // The head reduced to its bias: part 2 on every centre.
    torch::NoGradGuard no_grad;
    auto params = net->named_parameters();
    params["parts.weight"].zero_();
    params["parts.bias"].fill_(-5.0);
    params["parts.bias"][2] = 5.0;
  }
  const auto clouds = Clouds(2, 120, 9);
  const auto batch = PredictBatch(*net, clouds);
  for (int b = 0; b < 2; ++b) {
    ASSERT_EQ(batch[b].centres.size(), 32u);
    ASSERT_EQ(batch[b].centre_part.size(), 32u);
    for (size_t s = 0; s < 32; ++s) {
      EXPECT_EQ(batch[b].centre_part[s], 2);
      const Eigen::RowVector3d c = batch[b].centres[s].transpose();
      const double nearest =
          (clouds[b].leftCols<3>().cast<double>().rowwise() - c).rowwise().norm().minCoeff();
      EXPECT_LT(nearest, 1e-6) << "centre " << s << " of cloud " << b;
    }
  }
  // The centres spread over the cloud: not one point repeated.
  EXPECT_GT((batch[0].centres.front() - batch[0].centres.back()).norm(), 1e-3);
  TrfeNet plain(test::SmallNetOptions());
  const TrfePrediction none = PredictBatch(*plain, {clouds[0]}).front();
  EXPECT_TRUE(none.centres.empty());
  EXPECT_TRUE(none.centre_part.empty());
}

// With every head's last layer reduced to its bias, the outputs are known: the category, the
// lines, the direction logits, and so the rotation and the direction confidence.
TEST(PredictBatch, ReportsTheChosenDirectionsProbabilityForTheAxesTheCategoryDefines) {
  torch::manual_seed(6);
  TrfeNet net(test::SmallNetOptions());
  const float logit_x = -1.5f, logit_y = 0.7f;
  // Every expert: X along -e_z (canonical +e_z, then reversed by logit_x < 0), Y along +e_x.
  const std::vector<float> output = {0, 0, -2, 3, 0, 0, logit_x, logit_y};
  FixHeads(net, {output, output, output});
  const auto clouds = Clouds(1, 120, 7);
  const Eigen::Matrix3d R_cloud_input = PrincipalAxes(clouds[0]);
  auto sigmoid = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  const double expected[3] = {sigmoid(1.5) * sigmoid(0.7), 1.0, sigmoid(1.5)};
  for (int category = 0; category < 3; ++category) {
    ForceCategory(net, category);
    const TrfePrediction p = PredictBatch(*net, clouds).front();
    ASSERT_EQ(p.category, category);
    EXPECT_NEAR(p.direction_confidence, expected[category], 1e-6) << category;
    const Eigen::Matrix3d R_input = R_cloud_input.transpose() * p.R_cloud_trf;
    EXPECT_TRUE(R_input.col(0).isApprox(-Eigen::Vector3d::UnitZ(), 1e-5)) << R_input;
    EXPECT_TRUE(R_input.col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-5)) << R_input;
  }
}

// What the chosen category leaves open comes from the nosym expert: a twofold answer's
// directions, an axial answer's Y (line and way). What it defines stays its own expert's.
TEST(PredictBatch, TakesWhatTheCategoryLeavesOpenFromTheNosymExpert) {
  torch::manual_seed(8);
  TrfeNet net(test::SmallNetOptions());
  // Per expert, in the input frame: X raw, Y raw, logits of X and Y.
  FixHeads(net, {{0, 0, -2, 0, 3, 0, -2, -1},  // nosym: X = -e_z, Y = -e_y
                 {0, 0, -2, 0, 3, 0, 1, 1},    // twofold: the same lines, X = +e_z, Y = +e_y
                 {0, 0, -2, 3, 0, 0, 1, 1}});  // axial: X = +e_z, Y = +e_x
  const auto clouds = Clouds(1, 120, 9);
  const Eigen::Matrix3d R_cloud_input = PrincipalAxes(clouds[0]);
  const Eigen::Vector3d ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d expected_x[3] = {-ez, -ez, ez}, expected_y[3] = {-ey, -ey, -ey};
  for (int category = 0; category < 3; ++category) {
    ForceCategory(net, category);
    const TrfePrediction p = PredictBatch(*net, clouds).front();
    ASSERT_EQ(p.category, category);
    const Eigen::Matrix3d R_input = R_cloud_input.transpose() * p.R_cloud_trf;
    test::ExpectProperRotation(R_input, 1e-5);
    EXPECT_TRUE(R_input.col(0).isApprox(expected_x[category], 1e-5)) << category << "\n" << R_input;
    EXPECT_TRUE(R_input.col(1).isApprox(expected_y[category], 1e-5)) << category << "\n" << R_input;
  }
}

// With flip views a cloud is seen in its principal axes turned by each of the four flips. A
// network whose heads ignore their input answers the same in each view's input frame, so its
// answers in the cloud frame differ by the flips: the same lines, but two views each way for
// every axis. It cannot tell directions, and the combined direction confidence says so (one half
// per axis the category defines), where a single view would report its logits' confidence.
TEST(PredictBatch, FourViewsExposeANetworkThatCannotTellDirections) {
  torch::manual_seed(8);
  TrfeNetOptions options = test::SmallNetOptions();
  options.flip_views = true;
  TrfeNet net(options);
  EXPECT_EQ(DefaultViews(net->options()), 4);
  EXPECT_EQ(DefaultViews(test::SmallNetOptions()), 1);
  auto params = net->named_parameters();
  {
    torch::NoGradGuard no_grad;
    for (int e = 0; e < 3; ++e) {
      params["experts." + std::to_string(e) + ".4.weight"].zero_();
      params["experts." + std::to_string(e) + ".4.bias"].copy_(
          torch::tensor({0.0, 0.0, 2.0, 3.0, 0.0, 0.0, 2.0, 2.0}));
    }
    params["classifier.4.weight"].zero_();
    params["classifier.4.bias"].copy_(torch::tensor({5.0, -5.0, -5.0}));  // nosym
  }
  const auto clouds = Clouds(2, 120, 9);
  const Eigen::Matrix3d A = PrincipalAxes(clouds[0]);
  const TrfePrediction one = PredictBatch(*net, {clouds[0]}, 1).front();
  const double sure = 1.0 / (1.0 + std::exp(-2.0));
  EXPECT_NEAR(one.direction_confidence, sure * sure, 1e-6);
  const auto four = PredictBatch(*net, clouds);  // the default: four views
  ASSERT_EQ(four.size(), 2u);
  EXPECT_EQ(four[0].category, kNoSymmetry);
  EXPECT_NEAR(four[0].direction_confidence, 0.25, 1e-6);
  test::ExpectProperRotation(four[0].R_cloud_trf);
  EXPECT_NEAR(std::abs(four[0].R_cloud_trf.col(0).dot(A.col(2))), 1.0, 1e-5);  // X's line
  EXPECT_NEAR(std::abs(four[0].R_cloud_trf.col(1).dot(A.col(0))), 1.0, 1e-5);  // Y's line
  // Views of one cloud do not mix with another cloud's in a batch.
  const TrfePrediction single = PredictBatch(*net, {clouds[1]}).front();
  EXPECT_TRUE(single.R_cloud_trf.isApprox(four[1].R_cloud_trf, 1e-5));
}

// An ensemble of one is PredictBatch; of two copies of a network, the same answer; of two
// different networks, the classifier's probabilities are the members' mean.
TEST(PredictEnsemble, AveragesTheMembersProbabilitiesAndCombinesTheirRotations) {
  torch::manual_seed(12);
  TrfeNet a(test::SmallNetOptions()), b(test::SmallNetOptions());
  const auto clouds = Clouds(2, 120, 13);
  const auto single = PredictBatch(*a, clouds);
  const auto one = PredictEnsemble({a.get()}, clouds);
  const auto twice = PredictEnsemble({a.get(), a.get()}, clouds);
  const auto other = PredictBatch(*b, clouds);
  const auto both = PredictEnsemble({a.get(), b.get()}, clouds);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(one[i].R_cloud_trf.isApprox(single[i].R_cloud_trf, 1e-9));
    EXPECT_TRUE(twice[i].R_cloud_trf.isApprox(single[i].R_cloud_trf, 1e-6));
    EXPECT_NEAR(twice[i].confidence, single[i].confidence, 1e-9);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(both[i].probabilities[c],
                  0.5 * (single[i].probabilities[c] + other[i].probabilities[c]), 1e-6);
    }
    test::ExpectProperRotation(both[i].R_cloud_trf);
  }
  EXPECT_THROW(PredictEnsemble({}, clouds), std::invalid_argument);
  TrfeNetOptions two_categories = test::SmallNetOptions();
  two_categories.num_categories = 2;
  TrfeNet c(two_categories);
  EXPECT_THROW(PredictEnsemble({a.get(), c.get()}, clouds), std::invalid_argument);
}

TEST(PredictBatch, RejectsViewsTheNetworkCannotHave) {
  TrfeNet net(test::SmallNetOptions());
  const auto clouds = Clouds(1, 120, 10);
  EXPECT_THROW(PredictBatch(*net, clouds, 5), std::invalid_argument);
  EXPECT_THROW(PredictBatch(*net, clouds, -1), std::invalid_argument);
  TrfeNetOptions raw = test::SmallNetOptions();
  raw.pca_input_frame = false;
  TrfeNet raw_net(raw);
  EXPECT_THROW(PredictBatch(*raw_net, clouds, 2), std::invalid_argument);
  EXPECT_NO_THROW(PredictBatch(*raw_net, clouds, 1));
}

}  // namespace
}  // namespace ncslam::trfe
