#include "ncslam/frontends/trfe/trfe_net.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncslam/frontends/trfe/point_grouping.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

using Shape = std::vector<int64_t>;

Eigen::Matrix3d ToEigen(const torch::Tensor& R) {
  auto r = R.to(torch::kDouble).contiguous();
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(i, j) = r[i][j].item<double>();
  }
  return out;
}

Eigen::Vector3d ToVector(const torch::Tensor& v) {
  auto d = v.to(torch::kDouble).contiguous();
  return Eigen::Vector3d(d[0].item<double>(), d[1].item<double>(), d[2].item<double>());
}

struct ShapeCase {
  bool two_stage;
  RotationOutput output;
  bool direction_head;
  int64_t experts;
  int64_t width;
};

class TrfeNetShapes : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(TrfeNetShapes, OutputsLogitsPerCategoryAndOneRawRowPerExpert) {
  torch::manual_seed(1);
  TrfeNetOptions options = test::SmallNetOptions();
  options.two_stage = GetParam().two_stage;
  options.rotation_output = GetParam().output;
  options.direction_head = GetParam().direction_head;
  TrfeNet net(options);
  EXPECT_EQ(net->NumExperts(), GetParam().experts);
  EXPECT_EQ(net->ExpertWidth(), GetParam().width);
  auto cloud = torch::randn({2, 100, 6});
  TrfeNetOutput out = net->forward(cloud);
  EXPECT_EQ(out.logits.sizes(), (Shape{2, 3}));
  EXPECT_EQ(out.raw.sizes(), (Shape{2, GetParam().experts, GetParam().width}));
  EXPECT_TRUE(torch::isfinite(out.raw).all().item<bool>());
  EXPECT_EQ(net->Encode(cloud).sizes(), (Shape{2, 2 * options.fused_dim}));
  EXPECT_EQ(net->FeatureWidth(), 2 * options.fused_dim);

  auto R = ExpertRotations(*net, out.raw, torch::tensor({2L, 0L}));
  ASSERT_EQ(R.sizes(), (Shape{2, 3, 3}));
  for (int64_t b = 0; b < 2; ++b) test::ExpectProperRotation(ToEigen(R[b]));

  // Gradients reach the first layer through the grouping gathers and the attention.
  (out.logits.sum() + out.raw.sum()).backward();
  for (const auto& p : net->parameters()) {
    ASSERT_TRUE(p.grad().defined());
    ASSERT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
  }
  EXPECT_GT(net->named_parameters()["embedding.0.weight"].grad().abs().sum().item<double>(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Ablations, TrfeNetShapes,
    ::testing::Values(ShapeCase{true, RotationOutput::kAxes, true, 3, 8},
                      ShapeCase{false, RotationOutput::kAxes, true, 1, 8},
                      ShapeCase{true, RotationOutput::kAxes, false, 3, 6},
                      ShapeCase{false, RotationOutput::kAxes, false, 1, 6},
                      ShapeCase{true, RotationOutput::kQuaternion, false, 3, 4},
                      ShapeCase{false, RotationOutput::kQuaternion, false, 1, 4}),
    // Readable, stable test names (gtest would print the struct's bytes, padding included).
    [](const ::testing::TestParamInfo<ShapeCase>& info) {
      const ShapeCase& c = info.param;
      return std::string(c.two_stage ? "Experts" : "Shared") +
             (c.output == RotationOutput::kAxes ? "Axes" : "Quaternion") +
             (c.direction_head ? "WithDirectionHead" : "");
    });

TEST(TrfeNet, KeypointsAreWeightedMeansOfTheCentresAndLearnable) {
  torch::manual_seed(2);
  TrfeNetOptions options = test::SmallNetOptions();
  options.keypoints = 4;
  TrfeNet net(options);
  EXPECT_EQ(net->FeatureWidth(), 2 * options.fused_dim + 12);
  // A cloud stretched along x: every keypoint is a convex combination of centres minus their
  // mean, so |x| stays within the cloud's extent and y, z within theirs.
  auto cloud = torch::rand({2, 100, 6}) - 0.5;
  cloud.select(2, 0).mul_(8.0);
  auto feature = net->Encode(cloud);
  ASSERT_EQ(feature.sizes(), (Shape{2, 2 * options.fused_dim + 12}));
  auto keypoints = feature.slice(1, 2 * options.fused_dim).view({2, 4, 3});
  EXPECT_LE(keypoints.select(2, 0).abs().max().item<double>(), 8.0);
  EXPECT_LE(keypoints.slice(2, 1).abs().max().item<double>(), 1.0);
  // The maps depend on the points: another cloud gives other keypoints.
  auto other = net->Encode(torch::rand({2, 100, 6}) - 0.5).slice(1, 2 * options.fused_dim);
  EXPECT_GT((other - keypoints.flatten(1)).abs().max().item<double>(), 1e-3);
  TrfeNetOutput out = net->forward(cloud);
  (out.logits.sum() + out.raw.sum()).backward();
  EXPECT_GT(net->named_parameters()["keypoints.weight"].grad().abs().sum().item<double>(), 0);
  options.keypoints = -1;
  EXPECT_THROW(TrfeNet{options}, std::invalid_argument);
}

TEST(TrfeNet, APartHeadGivesPartLogitsPerCentreAndTheCentresInputRows) {
  torch::manual_seed(3);
  TrfeNetOptions options = test::SmallNetOptions();
  TrfeNet plain(options);
  auto cloud = torch::randn({2, 100, 6});
  TrfeNetOutput without = plain->forward(cloud);
  EXPECT_FALSE(without.part_logits.defined());
  EXPECT_FALSE(without.centre_index.defined());

  options.part_classes = 5;
  TrfeNet net(options);
  TrfeNetOutput out = net->forward(cloud);
  ASSERT_EQ(out.part_logits.sizes(), (Shape{2, 5, options.group2_centres}));
  ASSERT_EQ(out.centre_index.sizes(), (Shape{2, options.group2_centres}));
  EXPECT_TRUE(torch::isfinite(out.part_logits).all().item<bool>());
  // The centres are the farthest-point samples of the first layer's farthest-point samples:
  // distinct rows of the input, the second FPS's picks among the first's.
  auto xyz = cloud.slice(2, 0, 3).contiguous();
  auto rows1 = FarthestPointSample(xyz, options.group1_centres);
  auto rows2 = FarthestPointSample(GatherPoints(xyz, rows1), options.group2_centres);
  EXPECT_TRUE(torch::equal(out.centre_index, rows1.gather(1, rows2)));
  for (int64_t b = 0; b < 2; ++b) {
    EXPECT_EQ(std::get<0>(torch::_unique(out.centre_index[b])).numel(), options.group2_centres);
  }
  // The head is learnable, and the pose outputs do not depend on it.
  out.part_logits.sum().backward();
  EXPECT_GT(net->named_parameters()["parts.weight"].grad().abs().sum().item<double>(), 0);
  EXPECT_EQ(net->FeatureWidth(), plain->FeatureWidth());
  options.part_classes = -1;
  EXPECT_THROW(TrfeNet{options}, std::invalid_argument);
}

TEST(TrfeNet, PartPoolingAppendsWhereEachPartIsAndItsShare) {
  torch::manual_seed(4);
  TrfeNetOptions options = test::SmallNetOptions();
  options.part_classes = 3;
  options.part_pooling = true;
  TrfeNet net(options);
  net->eval();
  EXPECT_EQ(net->FeatureWidth(), 2 * options.fused_dim + 12);
  // A cloud stretched along x: each part's place is a convex combination of the centres minus
  // their mean, so |x| stays within the cloud's extent and y, z within theirs.
  auto cloud = torch::rand({2, 100, 6}) - 0.5;
  cloud.select(2, 0).mul_(8.0);
  TrfeNetOutput out = net->forward(cloud);
  const auto pooled = out.feature.slice(1, 2 * options.fused_dim);
  ASSERT_EQ(pooled.sizes(), (Shape{2, 12}));
  const auto where = pooled.slice(1, 0, 9).view({2, 3, 3});
  EXPECT_LE(where.select(2, 0).abs().max().item<double>(), 8.0);
  EXPECT_LE(where.slice(2, 1).abs().max().item<double>(), 1.0);
  // The shares are the head's mean probabilities: they sum to 1 over the parts, and the places
  // are the probability-weighted means computed here by hand.
  const auto share = pooled.slice(1, 9);
  EXPECT_LT((share.sum(1) - 1).abs().max().item<double>(), 1e-5);
  const auto p = torch::softmax(out.part_logits, 1);
  EXPECT_LT((share - p.mean(-1)).abs().max().item<double>(), 1e-6);
  const auto xyz = GatherPoints(cloud.slice(2, 0, 3).contiguous(), out.centre_index);
  const auto centred = xyz - xyz.mean(1, /*keepdim=*/true);
  const auto expected = torch::bmm(p, centred) / (p.sum(-1, /*keepdim=*/true) + 1e-6);
  EXPECT_LT((where - expected).abs().max().item<double>(), 1e-5);
  // The pose losses reach the part head through the pooling.
  net->train();
  net->forward(cloud).raw.sum().backward();
  EXPECT_GT(net->named_parameters()["parts.weight"].grad().abs().sum().item<double>(), 0);
  options.part_classes = 0;  // pooling needs the head
  EXPECT_THROW(TrfeNet{options}, std::invalid_argument);
}

TEST(TrfeNet, ADirectionHeadNeedsTheAxesOutput) {
  TrfeNetOptions o = test::SmallNetOptions();
  o.z_direction = true;
  EXPECT_EQ(
      TrfeNet { o } -> ExpertWidth(), 9);
  o.direction_head = false;
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);  // a Z direction needs the head
  o.direction_head = true;
  o.z_direction = false;
  o.rotation_output = RotationOutput::kQuaternion;
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);
  o.direction_head = false;
  EXPECT_NO_THROW(TrfeNet{o});
}

TEST(TrfeNet, ExpertRotationsPicksEachSamplesExpert) {
  TrfeNetOptions options = test::SmallNetOptions();
  options.direction_head = false;
  TrfeNet net(options);
  // Expert e of sample b outputs X = e_e, Y = e_{(e+1)%3}.
  auto raw = torch::zeros({2, 3, 6});
  for (int64_t b = 0; b < 2; ++b) {
    for (int64_t e = 0; e < 3; ++e) {
      raw[b][e][e] = 1.0;
      raw[b][e][3 + (e + 1) % 3] = 1.0;
    }
  }
  auto R = ExpertRotations(*net, raw, torch::tensor({1L, 2L}));
  EXPECT_TRUE(ToEigen(R[0]).col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-6));
  EXPECT_TRUE(ToEigen(R[0]).col(1).isApprox(Eigen::Vector3d::UnitZ(), 1e-6));
  EXPECT_TRUE(ToEigen(R[1]).col(0).isApprox(Eigen::Vector3d::UnitZ(), 1e-6));
  EXPECT_TRUE(ToEigen(R[1]).col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-6));
}

TEST(CanonicalAxisSigns, MakesEachAxissLargestComponentPositiveAndKeepsItsLine) {
  torch::manual_seed(4);
  auto R = GramSchmidt(torch::randn({200, 6}, torch::kDouble));
  auto C = CanonicalAxisSigns(R);
  for (int64_t b = 0; b < 200; ++b) {
    const Eigen::Matrix3d r = ToEigen(R[b]), c = ToEigen(C[b]);
    test::ExpectProperRotation(c, 1e-9);
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Index largest;
      c.col(axis).cwiseAbs().maxCoeff(&largest);
      EXPECT_GT(c(largest, axis), 0.0) << b;
      EXPECT_NEAR(std::abs(c.col(axis).dot(r.col(axis))), 1.0, 1e-12) << b;  // same line
    }
  }
  // Already canonical axes are left alone; applying it twice changes nothing.
  EXPECT_TRUE(torch::allclose(CanonicalAxisSigns(C), C));
}

TEST(ApplyDirections, NegatesTheAxesWhoseLogitIsNegative) {
  auto I = torch::eye(3, torch::kDouble).unsqueeze(0).repeat({4, 1, 1});
  auto logits =
      torch::tensor({2.0, 0.5, -1.0, 3.0, 0.1, -0.2, -4.0, -4.0}, torch::kDouble).reshape({4, 2});
  auto R = ApplyDirections(I, logits);
  const double sx[4] = {1, -1, 1, -1}, sy[4] = {1, 1, -1, -1};
  for (int64_t b = 0; b < 4; ++b) {
    const Eigen::Matrix3d r = ToEigen(R[b]);
    test::ExpectProperRotation(r, 1e-12);
    EXPECT_TRUE(r.col(0).isApprox(sx[b] * Eigen::Vector3d::UnitX())) << b;
    EXPECT_TRUE(r.col(1).isApprox(sy[b] * Eigen::Vector3d::UnitY())) << b;
  }
}

// With Z's logit the ways of X and Y are chosen together: a weak cue is overruled by two
// strong ones through Z = X x Y, and three agreeing logits give their own signs.
TEST(ApplyDirections, WithAZLogitChoosesTheLikeliestConsistentPair) {
  auto I = torch::eye(3, torch::kDouble).unsqueeze(0).repeat({5, 1, 1});
  auto logits = torch::tensor({3.0, -0.2, 3.0,    // Y weakly reversed, X and Z sure: Y kept
                               3.0, 3.0, -0.1,    // Z weakly reversed: X, Y win, Z stays
                               -3.0, 2.0, 2.5,    // X reversed, Z sure: Y reversed against its cue
                               -3.0, 0.1, 2.5,    // the same with a weak cue
                               -2.0, -2.0, 4.0},  // all three agree: X, Y reversed, Z kept
                              torch::kDouble)
                    .reshape({5, 3});
  auto R = ApplyDirections(I, logits);
  // Case 2: (-,+), Z reversed, scores ls(3) + ls(2) + ls(-2.5) = -2.75; (-,-), Z kept,
  // ls(3) + ls(-2) + ls(2.5) = -2.25.
  const double sx[5] = {1, 1, -1, -1, -1}, sy[5] = {1, 1, -1, -1, -1};
  for (int64_t b = 0; b < 5; ++b) {
    const Eigen::Matrix3d r = ToEigen(R[b]);
    test::ExpectProperRotation(r, 1e-12);
    EXPECT_TRUE(r.col(0).isApprox(sx[b] * Eigen::Vector3d::UnitX())) << b << "\n" << r;
    EXPECT_TRUE(r.col(1).isApprox(sy[b] * Eigen::Vector3d::UnitY())) << b << "\n" << r;
  }
  // Z's logit is relative to the canonical sign of R's Z line: for a frame whose Z = X x Y is
  // -e_z (canonical +e_z), a positive Z logit asks for Z = +e_z.
  auto F = torch::tensor({0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0}, torch::kDouble)
               .reshape({1, 3, 3});  // X = e_y, Y = e_x, Z = -e_z
  EXPECT_TRUE(torch::allclose(CanonicalAxisZ(F), torch::tensor({{0.0, 0.0, 1.0}}).to(F.dtype())));
  auto G = ApplyDirections(F, torch::tensor({{4.0, 0.1, 4.0}}, torch::kDouble));
  EXPECT_TRUE(ToEigen(G[0]).col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(ToEigen(G[0]).col(1).isApprox(-Eigen::Vector3d::UnitX()));  // Y reversed
  EXPECT_TRUE(ToEigen(G[0]).col(2).isApprox(Eigen::Vector3d::UnitZ()));
}

// The joint posterior's marginals, checked against the four pair probabilities written out:
// with two logits they are the logits; with three, Z's cue moves X's and Y's odds, and an axis
// ApplyDirections turns against its own logit has odds that agree with the turn.
TEST(DirectionLogOdds, AreTheMarginalsOfTheJointPosteriorOverTheSignPairs) {
  auto I = torch::eye(3, torch::kDouble).unsqueeze(0).repeat({3, 1, 1});
  auto two = torch::tensor({{2.0, -0.5}, {0.1, 3.0}, {-4.0, 0.0}}, torch::kDouble);
  EXPECT_TRUE(torch::allclose(DirectionLogOdds(I, two), two));

  auto three = torch::tensor({{3.0, -0.2, 3.0}, {-3.0, 2.0, 2.5}, {0.0, 0.0, 0.0}}, torch::kDouble);
  auto odds = DirectionLogOdds(I, three);
  auto R = ApplyDirections(I, three);
  auto ls = [](double v) { return -std::log1p(std::exp(-v)); };  // log sigmoid
  const double sx[4] = {1, -1, 1, -1}, sy[4] = {1, 1, -1, -1};
  for (int64_t b = 0; b < 3; ++b) {
    double p[4], total = 0;
    for (int k = 0; k < 4; ++k) {
      const double lx = three[b][0].item<double>(), ly = three[b][1].item<double>();
      const double lz = three[b][2].item<double>();  // R = I: canonical Z already
      p[k] = std::exp(ls(sx[k] * lx) + ls(sy[k] * ly) + ls(sx[k] * sy[k] * lz));
      total += p[k];
    }
    const double px = (p[0] + p[2]) / total, py = (p[0] + p[1]) / total;
    EXPECT_NEAR(odds[b][0].item<double>(), std::log(px / (1 - px)), 1e-9) << b;
    EXPECT_NEAR(odds[b][1].item<double>(), std::log(py / (1 - py)), 1e-9) << b;
  }
  // Row 0: Y's logit says -0.2 but X and Z outvote it: ApplyDirections keeps Y, and so do its
  // odds (positive), which the Z cue made larger than the logit's own 0.2.
  EXPECT_GT(R[0][1][1].item<double>(), 0.0);
  EXPECT_GT(odds[0][1].item<double>(), 0.2);
  // Row 1: Y is reversed against its +2 logit, and its odds are negative too.
  EXPECT_LT(R[1][1][1].item<double>(), 0.0);
  EXPECT_LT(odds[1][1].item<double>(), 0.0);
  // Row 2: no cue at all, even odds.
  EXPECT_NEAR(odds[2][0].item<double>(), 0.0, 1e-12);
  EXPECT_NEAR(odds[2][1].item<double>(), 0.0, 1e-12);
}

TEST(TrfeNet, ExpertRotationsApplyTheDirectionHeadsDecisionsToTheCanonicalAxes) {
  TrfeNet net(test::SmallNetOptions());  // direction head on by default
  ASSERT_TRUE(net->options().direction_head);
  // One shared layout for every expert: X along -e_x (canonical: +e_x), Y along e_y.
  auto raw = torch::zeros({3, 3, 8});
  const float logit_x[3] = {1, -1, 1}, logit_y[3] = {1, 1, -1};
  for (int64_t b = 0; b < 3; ++b) {
    for (int64_t e = 0; e < 3; ++e) {
      raw[b][e][0] = -1.0;
      raw[b][e][4] = 1.0;
      raw[b][e][6] = logit_x[b];
      raw[b][e][7] = logit_y[b];
    }
  }
  auto R = ExpertRotations(*net, raw, torch::tensor({0L, 1L, 2L}));
  for (int64_t b = 0; b < 3; ++b) {
    const Eigen::Matrix3d r = ToEigen(R[b]);
    test::ExpectProperRotation(r);
    EXPECT_TRUE(r.col(0).isApprox(logit_x[b] * Eigen::Vector3d::UnitX(), 1e-6)) << b;
    EXPECT_TRUE(r.col(1).isApprox(logit_y[b] * Eigen::Vector3d::UnitY(), 1e-6)) << b;
  }
}

TEST(GramSchmidt, GivesProperRotationsKeepingXsDirectionAndYsHalfPlane) {
  torch::manual_seed(2);
  auto raw = torch::randn({50, 6}, torch::kDouble) * 3.0;
  auto R = GramSchmidt(raw);
  ASSERT_EQ(R.sizes(), (Shape{50, 3, 3}));
  for (int64_t b = 0; b < 50; ++b) {
    const Eigen::Matrix3d Rb = ToEigen(R[b]);
    test::ExpectProperRotation(Rb, 1e-12);
    const Eigen::Vector3d x = ToVector(raw[b].slice(0, 0, 3)), y = ToVector(raw[b].slice(0, 3, 6));
    EXPECT_TRUE(Rb.col(0).isApprox(x.normalized(), 1e-12));
    // Y^ is y made orthogonal to X: in the plane of x and y, on y's side of X.
    EXPECT_NEAR(Rb.col(1).dot(x.cross(y)), 0.0, 1e-12);
    EXPECT_GT(Rb.col(1).dot(y), 0.0);
  }
  // Already orthonormal axes come back unchanged.
  auto axes = torch::tensor({0.0, 0.0, 1.0, 1.0, 0.0, 0.0}, torch::kDouble).reshape({1, 6});
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  EXPECT_TRUE(ToEigen(GramSchmidt(axes)[0]).isApprox(expected, 1e-15));
}

TEST(QuaternionToMatrix, EqualsEigenForUnnormalisedQuaternions) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 2.0);
  for (int i = 0; i < 20; ++i) {
    const double x = n(rng), y = n(rng), z = n(rng), w = n(rng);
    auto raw = torch::tensor({x, y, z, w}, torch::kDouble).reshape({1, 4});
    const Eigen::Matrix3d expected = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
    EXPECT_TRUE(ToEigen(QuaternionToMatrix(raw)[0]).isApprox(expected, 1e-12)) << i;
  }
}

TEST(TrfeNetOptions, EncodeDecodeRoundTripsEveryField) {
  TrfeNetOptions o;
  o.num_categories = 5;
  o.embed_dim = 7;
  o.group1_dim = 11;
  o.group2_dim = 12;
  o.group1_centres = 130;
  o.group2_centres = 65;
  o.neighbours = 9;
  o.attention_layers = 3;
  o.fused_dim = 33;
  o.head_hidden = 21;
  o.dropout = 0.125;
  o.two_stage = false;
  o.rotation_output = RotationOutput::kQuaternion;
  o.pca_input_frame = false;
  o.direction_head = false;
  o.flip_views = true;
  o.keypoints = 5;
  o.z_direction = true;
  o.direction_head = true;  // z_direction needs it
  o.face_aligned_frame = true;
  o.part_classes = 6;
  o.part_pooling = true;
  const TrfeNetOptions d = DecodeOptions(EncodeOptions(o));
  EXPECT_EQ(d.num_categories, 5);
  EXPECT_EQ(d.embed_dim, 7);
  EXPECT_EQ(d.group1_dim, 11);
  EXPECT_EQ(d.group2_dim, 12);
  EXPECT_EQ(d.group1_centres, 130);
  EXPECT_EQ(d.group2_centres, 65);
  EXPECT_EQ(d.neighbours, 9);
  EXPECT_EQ(d.attention_layers, 3);
  EXPECT_EQ(d.fused_dim, 33);
  EXPECT_EQ(d.head_hidden, 21);
  EXPECT_DOUBLE_EQ(d.dropout, 0.125);
  EXPECT_FALSE(d.two_stage);
  EXPECT_EQ(d.rotation_output, RotationOutput::kQuaternion);
  EXPECT_FALSE(d.pca_input_frame);
  EXPECT_TRUE(d.direction_head);
  EXPECT_TRUE(d.z_direction);
  EXPECT_TRUE(d.flip_views);
  EXPECT_EQ(d.keypoints, 5);
  EXPECT_TRUE(d.face_aligned_frame);
  EXPECT_EQ(d.part_classes, 6);
  EXPECT_EQ(DescribeOptions(d), DescribeOptions(o));
  EXPECT_TRUE(d.part_pooling);
  EXPECT_NE(DescribeOptions(d).find("part head (6 parts, pooled)"), std::string::npos);

  const TrfeNetOptions defaults = DecodeOptions(EncodeOptions(TrfeNetOptions()));
  EXPECT_TRUE(defaults.two_stage);
  EXPECT_EQ(defaults.rotation_output, RotationOutput::kAxes);
  EXPECT_TRUE(defaults.pca_input_frame);
  EXPECT_TRUE(defaults.direction_head);
  EXPECT_FALSE(defaults.flip_views);
  EXPECT_EQ(defaults.keypoints, TrfeNetOptions().keypoints);
  EXPECT_EQ(defaults.z_direction, TrfeNetOptions().z_direction);
  EXPECT_FALSE(defaults.face_aligned_frame);
  EXPECT_EQ(defaults.part_classes, 0);
  EXPECT_FALSE(defaults.part_pooling);
}

// A record as weights of an older version wrote it: version, then its first 13 + version fields.
torch::Tensor RecordOfVersion(const TrfeNetOptions& o, int version) {
  auto record = EncodeOptions(o).slice(0, 0, 14 + version).clone();
  record[0] = version;
  return record;
}

TEST(TrfeNetOptions, AVersion1RecordDecodesWithoutTheDirectionHead) {
  // Weights written before the direction head: version 1, 15 fields.
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(TrfeNetOptions(), 1));
  EXPECT_FALSE(d.direction_head);
  EXPECT_TRUE(d.two_stage);
  EXPECT_EQ(d.group1_centres, TrfeNetOptions().group1_centres);
}

TEST(TrfeNetOptions, AVersion2RecordDecodesWithoutFlipViews) {
  // Weights written before the flip views: version 2, 16 fields.
  TrfeNetOptions o;
  o.flip_views = true;
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(o, 2));
  EXPECT_TRUE(d.direction_head);
  EXPECT_FALSE(d.flip_views);
}

TEST(TrfeNetOptions, AVersion3RecordDecodesWithoutKeypoints) {
  // Weights written before keypoint pooling: version 3, 17 fields.
  TrfeNetOptions o;
  o.flip_views = true;
  o.keypoints = 8;
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(o, 3));
  EXPECT_TRUE(d.flip_views);
  EXPECT_EQ(d.keypoints, 0);
}

TEST(TrfeNetOptions, AVersion4RecordDecodesWithoutTheZDirection) {
  TrfeNetOptions o;
  o.keypoints = 8;
  o.z_direction = true;
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(o, 4));
  EXPECT_EQ(d.keypoints, 8);
  EXPECT_FALSE(d.z_direction);
}

TEST(TrfeNetOptions, AVersion5RecordDecodesWithoutTheFaceAlignedFrame) {
  TrfeNetOptions o;
  o.z_direction = true;
  o.face_aligned_frame = true;
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(o, 5));
  EXPECT_TRUE(d.z_direction);
  EXPECT_FALSE(d.face_aligned_frame);
}

TEST(TrfeNetOptions, AVersion6RecordDecodesWithoutThePartHead) {
  TrfeNetOptions o;
  o.face_aligned_frame = true;
  o.part_classes = 7;
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(o, 6));
  EXPECT_TRUE(d.face_aligned_frame);
  EXPECT_EQ(d.part_classes, 0);
}

TEST(TrfeNetOptions, AVersion7RecordDecodesWithoutThePartPooling) {
  TrfeNetOptions o;
  o.part_classes = 7;
  o.part_pooling = true;
  const TrfeNetOptions d = DecodeOptions(RecordOfVersion(o, 7));
  EXPECT_EQ(d.part_classes, 7);
  EXPECT_FALSE(d.part_pooling);
}

TEST(TrfeNetOptions, DecodeRejectsAnUnknownRecord) {
  auto record = EncodeOptions(TrfeNetOptions());
  auto wrong_version = record.clone();
  wrong_version[0] = 9;
  EXPECT_THROW(DecodeOptions(wrong_version), std::runtime_error);
  EXPECT_THROW(DecodeOptions(record.slice(0, 0, 21)), std::runtime_error);  // v8 needs 22
  EXPECT_THROW(DecodeOptions(record.reshape({4, 4})), std::runtime_error);
  EXPECT_THROW(DecodeOptions(torch::zeros({0}, torch::kLong)), std::runtime_error);
}

TEST(TrfeNet, RejectsBadInputShapes) {
  TrfeNet net(test::SmallNetOptions());
  EXPECT_THROW(net->forward(torch::randn({2, 100, 3})), std::invalid_argument);
  EXPECT_THROW(net->forward(torch::randn({100, 6})), std::invalid_argument);
  EXPECT_THROW(net->forward(torch::randn({2, 63, 6})), std::invalid_argument);  // < 64 centres
  try {
    net->forward(torch::randn({2, 100, 5}));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 x 100 x 5"), std::string::npos) << e.what();
  }
}

TEST(TrfeNet, RejectsInvalidOptions) {
  TrfeNetOptions o = test::SmallNetOptions();
  o.group2_dim = 18;  // attention needs a multiple of 4
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);
  o = test::SmallNetOptions();
  o.group2_centres = o.group1_centres + 1;
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);
  o = test::SmallNetOptions();
  o.num_categories = 0;
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);
  o = test::SmallNetOptions();
  o.flip_views = true;
  o.pca_input_frame = false;  // the flips are of the principal axes
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);
  o = test::SmallNetOptions();
  o.face_aligned_frame = true;
  o.pca_input_frame = false;  // it turns the principal axes
  EXPECT_THROW(TrfeNet{o}, std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::trfe
