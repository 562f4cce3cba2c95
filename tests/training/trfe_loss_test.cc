#include "ncslam/training/trfe_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(),
                      kZ = Eigen::Vector3d::UnitZ();

torch::Tensor ToTensor(const std::vector<Eigen::Matrix3d>& R) {
  auto t = torch::empty({static_cast<int64_t>(R.size()), 3, 3}, torch::kDouble);
  for (size_t b = 0; b < R.size(); ++b) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) t[b][i][j] = R[b](i, j);
    }
  }
  return t;
}

TrfeTargets Targets(const std::vector<Eigen::Matrix3d>& R_true, int category) {
  auto R = ToTensor(R_true);
  return {torch::full({static_cast<int64_t>(R_true.size())}, category, torch::kLong),
          R.select(2, 0),
          R.select(2, 1),
          {}};
}

// Loss per sample of the predictions R_true[b] * R_offset[b].
std::vector<double> Loss(const std::vector<Eigen::Matrix3d>& R_true,
                         const std::vector<Eigen::Matrix3d>& R_offset, int category,
                         bool expanded = true) {
  std::vector<Eigen::Matrix3d> R_pred;
  for (size_t b = 0; b < R_true.size(); ++b) R_pred.push_back(R_true[b] * R_offset[b]);
  auto loss = RegressionLoss(ToTensor(R_pred), Targets(R_true, category), expanded);
  return std::vector<double>(loss.data_ptr<double>(), loss.data_ptr<double>() + loss.numel());
}

std::vector<Eigen::Matrix3d> RandomRotations(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Matrix3d> out;
  for (int i = 0; i < count; ++i) out.push_back(test::RandomRotation(rng));
  return out;
}

// The four sign choices of (X, Y) as rotations: I, Rx(pi), Ry(pi), Rz(pi).
std::vector<Eigen::Matrix3d> Flips() {
  return {Eigen::Matrix3d::Identity(), test::AngleAxis(M_PI, kX), test::AngleAxis(M_PI, kY),
          test::AngleAxis(M_PI, kZ)};
}

// The loss epsilon keeps angles at exactly (anti)parallel vectors at ~1e-6 instead of 0.
constexpr double kZero = 1e-5;

TEST(RegressionLoss, IsZeroAtTheTruthForEveryCategoryAndMode) {
  const auto R = RandomRotations(8, 1);
  const std::vector<Eigen::Matrix3d> none(8, Eigen::Matrix3d::Identity());
  for (int category : {kNoSymmetry, kTwoFold, kAxial, kSquare}) {
    for (bool expanded : {true, false}) {
      for (double l : Loss(R, none, category, expanded)) EXPECT_NEAR(l, 0.0, kZero);
    }
  }
}

TEST(RegressionLoss, TwofoldAcceptsEveryFlipOfXAndYButNosymDoesNot) {
  const auto R = RandomRotations(4, 2);
  const std::vector<double> nosym_cost = {0.0, M_PI, M_PI, 2 * M_PI};  // per flip of Flips()
  const auto flips = Flips();
  for (size_t f = 0; f < flips.size(); ++f) {
    const std::vector<Eigen::Matrix3d> offset(4, flips[f]);
    for (double l : Loss(R, offset, kTwoFold)) EXPECT_NEAR(l, 0.0, kZero) << "flip " << f;
    for (double l : Loss(R, offset, kNoSymmetry)) EXPECT_NEAR(l, nosym_cost[f], kZero) << f;
  }
}

// The square category accepts its eight answers (quarter turns about X, with or without a half
// turn about Z) and charges a quarter turn about Y (X put on Z) its full angle.
TEST(RegressionLoss, SquareAcceptsTheEightSquarePrismAnswers) {
  const auto R = RandomRotations(4, 5);
  for (int flip = 0; flip < 2; ++flip) {
    for (int k = 0; k < 4; ++k) {
      Eigen::Matrix3d S = test::AngleAxis(M_PI / 2 * k, kX);
      if (flip) S = test::AngleAxis(M_PI, kZ) * S;
      const std::vector<Eigen::Matrix3d> offset(4, S);
      for (double l : Loss(R, offset, kSquare)) EXPECT_NEAR(l, 0.0, kZero) << flip << " " << k;
    }
  }
  const std::vector<Eigen::Matrix3d> off_axis(4, test::AngleAxis(M_PI / 2, kY));
  for (double l : Loss(R, off_axis, kSquare)) EXPECT_GT(l, 1.5);
  // Not accepted by the nosym category.
  const std::vector<Eigen::Matrix3d> quarter(4, test::AngleAxis(M_PI / 2, kX));
  for (double l : Loss(R, quarter, kNoSymmetry)) EXPECT_GT(l, 1.5);
}

TEST(RegressionLoss, WithoutTheExpandedSolutionSpaceATwofoldFlipCostsTwoPi) {
  const auto R = RandomRotations(4, 3);
  const std::vector<Eigen::Matrix3d> flip_both(4, test::AngleAxis(M_PI, kZ));
  for (double l : Loss(R, flip_both, kTwoFold, /*expanded=*/false)) {
    EXPECT_NEAR(l, 2 * M_PI, kZero);
  }
  const std::vector<Eigen::Matrix3d> twist(4, test::AngleAxis(0.7, kX));
  for (double l : Loss(R, twist, kAxial, /*expanded=*/false)) EXPECT_NEAR(l, 0.7, kZero);
}

TEST(RegressionLoss, TwofoldIsTheMinimumOverTheFourAcceptedAnswers) {
  const auto R = RandomRotations(20, 4), offset = RandomRotations(20, 5);
  const std::vector<double> twofold = Loss(R, offset, kTwoFold);
  for (size_t b = 0; b < R.size(); ++b) {
    double best = 1e9;
    for (const Eigen::Matrix3d& S : Flips()) {
      // nosym loss of the prediction against the answer R * S
      const Eigen::Matrix3d R_answer = R[b] * S, R_pred = R[b] * offset[b];
      best = std::min(best, test::Angle(R_pred.col(0), R_answer.col(0)) +
                                test::Angle(R_pred.col(1), R_answer.col(1)));
    }
    EXPECT_NEAR(twofold[b], best, kZero) << b;
  }
}

TEST(RegressionLoss, AxialAcceptsAnyTwistAboutXButNotATiltOfX) {
  const auto R = RandomRotations(6, 6);
  std::vector<Eigen::Matrix3d> twist;
  for (double angle : {0.3, 1.0, 2.0, M_PI, -0.5, -2.5})
    twist.push_back(test::AngleAxis(angle, kX));
  for (double l : Loss(R, twist, kAxial)) EXPECT_NEAR(l, 0.0, kZero);
  for (double l : Loss(R, twist, kNoSymmetry)) EXPECT_GT(l, 0.25);

  // A tilt about Y moves X by phi and keeps Y^ _|_ X: loss phi. A tilt about Z moves X by
  // phi and Y^ by phi towards -X: loss phi + sin(phi) (eq. 15).
  const double phi = 0.4;
  const std::vector<Eigen::Matrix3d> tilt_y(6, test::AngleAxis(phi, kY));
  for (double l : Loss(R, tilt_y, kAxial)) EXPECT_NEAR(l, phi, kZero);
  const std::vector<Eigen::Matrix3d> tilt_z(6, test::AngleAxis(phi, kZ));
  for (double l : Loss(R, tilt_z, kAxial)) EXPECT_NEAR(l, phi + std::sin(phi), kZero);
  // X reversed is not an axial answer.
  const std::vector<Eigen::Matrix3d> reverse(6, test::AngleAxis(M_PI, kY));
  for (double l : Loss(R, reverse, kAxial)) EXPECT_NEAR(l, M_PI, kZero);
}

TEST(RegressionLoss, MixedBatchesScoreEachSampleByItsOwnCategory) {
  const auto R = RandomRotations(3, 7);
  std::vector<Eigen::Matrix3d> R_pred;
  for (const auto& r : R) R_pred.push_back(r * test::AngleAxis(M_PI, kZ));
  auto R_true = ToTensor(R);
  TrfeTargets targets{torch::tensor({0L, 1L, 2L}), R_true.select(2, 0), R_true.select(2, 1), {}};
  auto loss = RegressionLoss(ToTensor(R_pred), targets, true);
  EXPECT_NEAR(loss[0].item<double>(), 2 * M_PI, kZero);  // nosym: both axes reversed
  EXPECT_NEAR(loss[1].item<double>(), 0.0, kZero);       // twofold: accepted
  EXPECT_NEAR(loss[2].item<double>(), M_PI, kZero);      // axial: X reversed, Y^ _|_ X
}

TEST(VectorAngle, MatchesTheArccosAngle) {
  torch::manual_seed(8);
  auto a = torch::randn({100, 3}, torch::kDouble), b = torch::randn({100, 3}, torch::kDouble);
  auto expected = torch::acos((a * b).sum(1) / (a.norm(2, 1) * b.norm(2, 1)));
  EXPECT_LT((VectorAngle(a, b) - expected).abs().max().item<double>(), 1e-9);
  // Float input too, as the network gives it.
  auto af = a.to(torch::kFloat), bf = b.to(torch::kFloat);
  EXPECT_LT((VectorAngle(af, bf).to(torch::kDouble) - expected).abs().max().item<double>(), 1e-5);
  auto x = torch::tensor({1.0, 0.0, 0.0}, torch::kDouble).reshape({1, 3});
  auto y = torch::tensor({0.0, 2.0, 0.0}, torch::kDouble).reshape({1, 3});
  EXPECT_NEAR(VectorAngle(x, y).item<double>(), M_PI / 2, 1e-12);
}

TEST(VectorAngle, HasFiniteGradientsAtExactlyParallelAndAntiparallelVectors) {
  for (double sign : {1.0, -1.0}) {
    for (auto dtype : {torch::kFloat, torch::kDouble}) {
      auto a = torch::tensor({0.3, -0.4, 1.2}, dtype).reshape({1, 3}).requires_grad_(true);
      auto b = (sign * a.detach() * 2.0).requires_grad_(true);
      auto angle = VectorAngle(a, b);
      EXPECT_NEAR(angle.item<double>(), sign > 0 ? 0.0 : M_PI, 1e-5);
      angle.sum().backward();
      EXPECT_TRUE(torch::isfinite(a.grad()).all().item<bool>()) << a.grad();
      EXPECT_TRUE(torch::isfinite(b.grad()).all().item<bool>()) << b.grad();
    }
  }
}

TEST(ComputeTrfeLoss, UsesTheTrueCategorysExpertAndAddsWeightedCrossEntropy) {
  TrfeNetOptions net_options = test::SmallNetOptions();
  net_options.direction_head = false;
  TrfeNet net(net_options);
  const auto R = RandomRotations(3, 9);
  TrfeNetOutput output;
  output.logits =
      torch::tensor({2.0f, -1.0f, 0.5f, 0.0f, 0.0f, 0.0f, -3.0f, 1.0f, 4.0f}).reshape({3, 3});
  // Every expert outputs the reversed axes except the true category's, which is exact.
  output.raw = torch::empty({3, 3, 6});
  for (int64_t b = 0; b < 3; ++b) {
    for (int64_t e = 0; e < 3; ++e) {
      const double sign = e == b ? 1.0 : -1.0;
      for (int i = 0; i < 3; ++i) {
        output.raw[b][e][i] = sign * R[b](i, 0);
        output.raw[b][e][3 + i] = sign * R[b](i, 1);
      }
    }
  }
  auto R_true = ToTensor(R).to(torch::kFloat);
  TrfeTargets targets{torch::tensor({0L, 1L, 2L}), R_true.select(2, 0), R_true.select(2, 1), {}};
  TrfeLossOptions options;
  options.classification_weight = 0.25;
  TrfeLoss loss = ComputeTrfeLoss(*net, output, targets, options);
  EXPECT_LT(loss.per_sample.abs().max().item<double>(), 1e-3);
  EXPECT_NEAR(loss.regression.item<double>(), loss.per_sample.mean().item<double>(), 1e-7);
  // Cross entropy by hand: mean over samples of -log softmax(logits)[truth].
  const double logits[3][3] = {{2, -1, 0.5}, {0, 0, 0}, {-3, 1, 4}};
  double ce = 0.0;
  for (int b = 0; b < 3; ++b) {
    double sum = 0.0;
    for (int c = 0; c < 3; ++c) sum += std::exp(logits[b][c]);
    ce += -std::log(std::exp(logits[b][b]) / sum) / 3.0;
  }
  EXPECT_NEAR(loss.classification.item<double>(), ce, 1e-5);
  EXPECT_NEAR(loss.total.item<double>(), loss.regression.item<double>() + 0.25 * ce, 1e-5);
  EXPECT_EQ(loss.direction.item<double>(), 0.0);

  // Labelled nosym, every sample is scored with expert 0, whose axes are reversed for samples
  // 1 and 2: 2 pi each.
  targets.category = torch::zeros({3}, torch::kLong);
  loss = ComputeTrfeLoss(*net, output, targets, options);
  EXPECT_NEAR(loss.per_sample[0].item<double>(), 0.0, 1e-3);
  EXPECT_NEAR(loss.per_sample[1].item<double>(), 2 * M_PI, 1e-3);
  EXPECT_NEAR(loss.per_sample[2].item<double>(), 2 * M_PI, 1e-3);
}

// The direction head's form: the regression scores lines only, the logits the directions.
TEST(ComputeTrfeLoss, WithTheDirectionHeadScoresLinesAndTheDirectionsApart) {
  TrfeNet net(test::SmallNetOptions());
  ASSERT_TRUE(net->options().direction_head);
  const auto R = RandomRotations(3, 13);
  auto R_true = ToTensor(R).to(torch::kFloat);
  // Every expert outputs the exact axes, negated for sample 1; logits +8 / +8 everywhere.
  TrfeNetOutput output;
  output.logits = torch::zeros({3, 3});
  output.raw = torch::empty({3, 3, 8});
  for (int64_t b = 0; b < 3; ++b) {
    for (int64_t e = 0; e < 3; ++e) {
      const double sign = b == 1 ? -1.0 : 1.0;
      for (int i = 0; i < 3; ++i) {
        output.raw[b][e][i] = sign * R[b](i, 0);
        output.raw[b][e][3 + i] = sign * R[b](i, 1);
      }
      output.raw[b][e][6] = 8.0;
      output.raw[b][e][7] = 8.0;
    }
  }
  // The right decisions: the logit says "canonical sign" where the true axis has it.
  auto labels = [&](int64_t b, int axis) {
    Eigen::Index largest;
    R[b].col(axis).cwiseAbs().maxCoeff(&largest);
    return R[b](largest, axis) > 0;
  };
  TrfeTargets targets{
      torch::zeros({3}, torch::kLong), R_true.select(2, 0), R_true.select(2, 1), {}};
  TrfeLossOptions options;
  options.direction_weight = 0.5;
  TrfeLoss loss = ComputeTrfeLoss(*net, output, targets, options);
  // The negated sample 1 has the right lines: no regression loss, whatever the signs.
  EXPECT_LT(loss.per_sample.abs().max().item<double>(), 1e-3);
  // BCE by hand: log(1 + e^-8) for a right label, log(1 + e^8) for a wrong one, nosym: X and Y.
  const double right = std::log1p(std::exp(-8.0)), wrong = std::log1p(std::exp(8.0));
  double expected = 0.0;
  for (int64_t b = 0; b < 3; ++b) {
    for (int axis = 0; axis < 2; ++axis) expected += (labels(b, axis) ? right : wrong) / 3.0;
  }
  EXPECT_NEAR(loss.direction.item<double>(), expected, 1e-4);
  EXPECT_NEAR(loss.total.item<double>(),
              loss.regression.item<double>() + 0.5 * expected +
                  options.classification_weight * loss.classification.item<double>(),
              1e-4);

  // Per category: twofold has no direction term, axial only X's.
  auto per_sample = DirectionLoss(ExpertAxes(*net, output.raw.select(1, 0)),
                                  output.raw.select(1, 0).slice(1, 6, 8),
                                  {torch::tensor({1L, 2L, 0L}), targets.x_axis, targets.y_axis, {}},
                                  /*expanded_solution_space=*/true);
  EXPECT_NEAR(per_sample[0].item<double>(), 0.0, 1e-9);
  EXPECT_NEAR(per_sample[1].item<double>(), labels(1, 0) ? right : wrong, 1e-4);
  EXPECT_NEAR(per_sample[2].item<double>(),
              (labels(2, 0) ? right : wrong) + (labels(2, 1) ? right : wrong), 1e-4);
  // Without the expanded space every category decides both directions.
  per_sample = DirectionLoss(ExpertAxes(*net, output.raw.select(1, 0)),
                             output.raw.select(1, 0).slice(1, 6, 8),
                             {torch::tensor({1L, 2L, 0L}), targets.x_axis, targets.y_axis, {}},
                             /*expanded_solution_space=*/false);
  EXPECT_NEAR(per_sample[0].item<double>(),
              (labels(0, 0) ? right : wrong) + (labels(0, 1) ? right : wrong), 1e-4);

  // The gradient reaches the logits (towards the right label) and not the labels' axes.
  auto raw = output.raw.clone().requires_grad_(true);
  TrfeNetOutput with_grad = output;
  with_grad.raw = raw;
  ComputeTrfeLoss(*net, with_grad, targets, options).direction.backward();
  for (int64_t b = 0; b < 3; ++b) {
    const double g = raw.grad()[b][0][6].item<double>();
    EXPECT_TRUE(labels(b, 0) ? g < 0 : g > 0) << b << " " << g;
    EXPECT_EQ(raw.grad()[b][0].slice(0, 0, 6).abs().sum().item<double>(), 0.0);
  }
}

// With a Z logit (z_direction), nosym samples get a third BCE term, against whether the true Z
// points along the canonical sign of the lines' Z; the other categories do not.
TEST(DirectionLoss, ScoresTheZLogitOnNosymOnly) {
  const auto R = RandomRotations(3, 21);
  auto R_true = ToTensor(R).to(torch::kFloat);
  auto lines = CanonicalAxisSigns(R_true);
  auto logits = torch::full({3, 3}, 5.0f);
  TrfeTargets targets{torch::tensor({0L, 1L, 2L}), R_true.select(2, 0), R_true.select(2, 1), {}};
  auto with_z = DirectionLoss(lines, logits, targets, /*expanded_solution_space=*/true);
  auto without = DirectionLoss(lines, logits.slice(1, 0, 2), targets, true);
  const Eigen::Vector3d z_true = R[0].col(2);
  Eigen::Index largest;
  z_true.cwiseAbs().maxCoeff(&largest);
  const bool along = z_true[largest] > 0;  // the true Z has the canonical sign
  const double bce = along ? std::log1p(std::exp(-5.0)) : std::log1p(std::exp(5.0));
  EXPECT_NEAR((with_z - without)[0].item<double>(), bce, 1e-4);
  EXPECT_NEAR((with_z - without)[1].item<double>(), 0.0, 1e-9);  // twofold
  EXPECT_NEAR((with_z - without)[2].item<double>(), 0.0, 1e-9);  // axial: Z free about X
}

TEST(RegressionLoss, UpToSignIgnoresTheAxesDirectionsButNotTheirLines) {
  const auto R = RandomRotations(3, 17);
  auto R_true = ToTensor(R).to(torch::kFloat);
  TrfeTargets targets{torch::tensor({0L, 1L, 2L}), R_true.select(2, 0), R_true.select(2, 1), {}};
  // X and Y both negated (a rotation by pi about Z): right lines, wrong directions.
  auto flipped = torch::stack({-R_true.select(2, 0), -R_true.select(2, 1), R_true.select(2, 2)}, 2);
  auto up_to_sign = RegressionLoss(flipped, targets, true, /*up_to_sign=*/true);
  EXPECT_LT(up_to_sign.abs().max().item<double>(), 1e-3);
  auto with_sign = RegressionLoss(flipped, targets, true, /*up_to_sign=*/false);
  EXPECT_NEAR(with_sign[0].item<double>(), 2 * M_PI, 1e-3);  // nosym
  EXPECT_NEAR(with_sign[1].item<double>(), 0.0, 1e-3);       // twofold accepts it
  EXPECT_NEAR(with_sign[2].item<double>(), M_PI, 1e-3);      // axial: X reversed
  // A wrong line still costs: X and Z swapped is pi/2 off for X whatever its sign.
  auto swapped = torch::stack({R_true.select(2, 2), R_true.select(2, 1), -R_true.select(2, 0)}, 2);
  auto s = RegressionLoss(swapped, targets, true, /*up_to_sign=*/true);
  EXPECT_NEAR(s[0].item<double>(), M_PI / 2, 1e-3);
  EXPECT_NEAR(s[2].item<double>(), M_PI / 2, 1e-3);
}

// The part loss by hand: two clouds of 5 rows, 3 centres each, 3 parts; row 4 of cloud 0 and
// rows 0, 1, 3 of cloud 1 unknown (-1).
TEST(PartLoss, IsTheCrossEntropyOfTheKnownCentresAveragedPerPartThenOverTheParts) {
  const torch::Tensor part =
      torch::tensor({0L, 2L, 1L, 1L, -1L, -1L, -1L, 0L, -1L, 2L}).view({2, 5});
  const torch::Tensor centre_index = torch::tensor({3L, 1L, 4L, 2L, 0L, 4L}).view({2, 3});
  torch::manual_seed(4);
  const torch::Tensor logits = torch::randn({2, 3, 3}, torch::requires_grad());
  const torch::Tensor loss = PartLoss(logits, centre_index, part);
  // Known centres: cloud 0 centre 0 (row 3, part 1), centre 1 (row 1, part 2); cloud 1 centre 0
  // (row 2, part 0), centre 2 (row 4, part 2). Centre 2 of cloud 0 (row 4) and centre 1 of
  // cloud 1 (row 0) are unknown. Part 2 has two centres: their mean counts once.
  const auto l = logits.detach().to(torch::kDouble);
  auto ce = [&](int64_t b, int64_t s, int64_t truth) {
    double sum = 0.0;
    for (int64_t c = 0; c < 3; ++c) sum += std::exp(l[b][c][s].item<double>());
    return std::log(sum) - l[b][truth][s].item<double>();
  };
  const double expected = (ce(0, 0, 1) + 0.5 * (ce(0, 1, 2) + ce(1, 2, 2)) + ce(1, 0, 0)) / 3.0;
  EXPECT_NEAR(loss.item<double>(), expected, 1e-5);
  // Unknown centres get no gradient; known ones do.
  loss.backward();
  EXPECT_EQ(logits.grad()[0].select(1, 2).abs().sum().item<double>(), 0.0);
  EXPECT_EQ(logits.grad()[1].select(1, 1).abs().sum().item<double>(), 0.0);
  EXPECT_GT(logits.grad()[1].select(1, 0).abs().sum().item<double>(), 0.0);
  EXPECT_GT(logits.grad()[1].select(1, 2).abs().sum().item<double>(), 0.0);
  // Logits that name every known part with a wide margin cost nearly nothing.
  auto right = torch::full({2, 3, 3}, -20.0);
  right[0][1][0] = 20.0;
  right[0][2][1] = 20.0;
  right[1][0][0] = 20.0;
  right[1][2][2] = 20.0;
  EXPECT_LT(PartLoss(right, centre_index, part).item<double>(), 1e-6);
  // No known part: zero, not NaN.
  const torch::Tensor none = torch::full({2, 5}, -1L, torch::kLong);
  EXPECT_EQ(PartLoss(logits.detach(), centre_index, none).item<double>(), 0.0);
}

TEST(ComputeTrfeLoss, AddsTheWeightedPartLossWhenTheNetHasAPartHead) {
  TrfeNetOptions net_options = test::SmallNetOptions();
  net_options.part_classes = 3;
  torch::manual_seed(5);
  TrfeNet net(net_options);
  auto cloud = torch::randn({2, 100, 6});
  TrfeNetOutput output = net->forward(cloud);
  const auto R = RandomRotations(2, 3);
  auto R_true = ToTensor(R).to(torch::kFloat);
  TrfeTargets targets{torch::tensor({0L, 1L}), R_true.select(2, 0), R_true.select(2, 1), {}};
  TrfeLossOptions options;
  options.part_weight = 0.7;
  // Without part labels the part loss is zero.
  TrfeLoss without = ComputeTrfeLoss(*net, output, targets, options);
  EXPECT_EQ(without.part.item<double>(), 0.0);
  targets.part = torch::randint(0, 3, {2, 100}, torch::kLong);
  TrfeLoss with = ComputeTrfeLoss(*net, output, targets, options);
  const double part =
      PartLoss(output.part_logits, output.centre_index, targets.part).item<double>();
  EXPECT_GT(part, 0.0);
  EXPECT_NEAR(with.part.item<double>(), part, 1e-6);
  EXPECT_NEAR(with.total.item<double>(), without.total.item<double>() + 0.7 * part, 1e-5);
}

}  // namespace
}  // namespace ncslam::trfe
