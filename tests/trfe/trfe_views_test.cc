#include "ncslam/frontends/trfe/trfe_views.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ncslam/frontends/trfe/trfe_categories.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

double Sigmoid(double v) { return 1.0 / (1.0 + std::exp(-v)); }

// R with X and/or Y negated (Z = X x Y follows).
Eigen::Matrix3d Reversed(const Eigen::Matrix3d& R, bool x, bool y) {
  Eigen::Matrix3d out = R;
  if (x) out.col(0) = -out.col(0);
  if (y) out.col(1) = -out.col(1);
  out.col(2) = out.col(0).cross(out.col(1));
  return out;
}

TEST(CombineViews, OneViewGivesThatViewBack) {
  std::mt19937 rng(1);
  for (int category = 0; category < kNumCategories; ++category) {
    TrfeView v;
    v.R_cloud_trf = test::RandomRotation(rng);
    v.direction_strength = Eigen::Vector2d(0.8, 2.5);
    const TrfeCombinedView c = CombineViews({v}, category);
    EXPECT_TRUE(c.R_cloud_trf.isApprox(v.R_cloud_trf, 1e-9)) << category;
    EXPECT_NEAR(c.direction_probability[0], Sigmoid(0.8), 1e-12);
    EXPECT_NEAR(c.direction_probability[1], Sigmoid(2.5), 1e-12);
  }
}

// Four noisy views of one frame, one of them with X reversed: the lines are averaged, so the
// answer is closer to the truth than the views' typical error, and the reversed view is
// outvoted when it is the less sure one but wins when its logit outweighs the others together.
TEST(CombineViews, AveragesTheLinesAndLetsTheViewsVoteOnTheDirections) {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Matrix3d R_true = test::RandomRotation(rng);
  std::vector<TrfeView> views(4);
  double view_error = 0.0;
  for (int v = 0; v < 4; ++v) {
    const Eigen::Vector3d w(noise(rng), noise(rng), noise(rng));
    views[v].R_cloud_trf = R_true * test::AngleAxis(w.norm(), w);
    view_error += CategoryRotationError(views[v].R_cloud_trf, R_true, kNoSymmetry) / 4;
    views[v].direction_strength = Eigen::Vector2d(1.0, 1.0);
  }
  views[3].R_cloud_trf = Reversed(views[3].R_cloud_trf, true, false);
  TrfeCombinedView c = CombineViews(views, kNoSymmetry);
  test::ExpectProperRotation(c.R_cloud_trf);
  EXPECT_LT(CategoryRotationError(c.R_cloud_trf, R_true, kNoSymmetry), view_error);
  EXPECT_NEAR(c.direction_probability[0], Sigmoid((3.0 - 1.0) / 4), 1e-12);
  EXPECT_NEAR(c.direction_probability[1], Sigmoid(4.0 / 4), 1e-12);

  views[3].direction_strength[0] = 3.5;  // more than the other three together
  c = CombineViews(views, kNoSymmetry);
  EXPECT_LT(c.R_cloud_trf.col(0).dot(R_true.col(0)), -0.99);
  EXPECT_GT(c.R_cloud_trf.col(1).dot(R_true.col(1)), 0.99);
  EXPECT_NEAR(c.direction_probability[0], Sigmoid(0.5 / 4), 1e-12);
}

// Where the category leaves a direction open (two-fold X and Y, axial Y), the votes do not
// decide it: the combined axis points the way of the first view's (the heuristic's own frame).
TEST(CombineViews, OpenDirectionsFollowTheFirstView) {
  std::mt19937 rng(3);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  std::vector<TrfeView> views(4);
  for (int v = 0; v < 4; ++v) views[v].R_cloud_trf = Reversed(R, v > 0, v > 0);
  const TrfeCombinedView twofold = CombineViews(views, kTwoFold);
  EXPECT_TRUE(twofold.R_cloud_trf.isApprox(R, 1e-9)) << twofold.R_cloud_trf;
  const TrfeCombinedView nosym = CombineViews(views, kNoSymmetry);
  EXPECT_TRUE(nosym.R_cloud_trf.isApprox(Reversed(R, true, true), 1e-9));
  const TrfeCombinedView axial = CombineViews(views, kAxial);
  EXPECT_TRUE(axial.R_cloud_trf.col(0).isApprox(-R.col(0), 1e-9));  // voted
  EXPECT_TRUE(axial.R_cloud_trf.col(1).isApprox(R.col(1), 1e-9));   // first view's
}

// With open answers (the nosym expert's), what the category leaves open is voted by them; what
// it defines is not touched.
TEST(CombineViews, OpenChoicesComeFromTheOpenAnswers) {
  std::mt19937 rng(5);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  std::vector<TrfeView> views(3);
  for (TrfeView& v : views) {
    v.R_cloud_trf = R;
    v.R_open = Reversed(R, false, false);
  }
  views[0].R_open = Reversed(R, true, true);
  views[0].open_strength = Eigen::Vector2d(3.0, 1.5);  // X: 3 against 2; Y: 1.5 against 2
  const TrfeCombinedView twofold = CombineViews(views, kTwoFold);
  EXPECT_TRUE(twofold.R_cloud_trf.isApprox(Reversed(R, true, false), 1e-9)) << twofold.R_cloud_trf;
  // nosym defines both ways: the open answers do not count.
  EXPECT_TRUE(CombineViews(views, kNoSymmetry).R_cloud_trf.isApprox(R, 1e-9));
  // axial leaves Y's line open too: it comes from the open answers (turned about X), X does not.
  const Eigen::Matrix3d turned = R * test::AngleAxis(0.7, Eigen::Vector3d::UnitX());
  for (TrfeView& v : views) v.R_open = turned, v.open_strength.setOnes();
  views[0].R_open = Reversed(turned, true, false);  // X reversed: ignored, X is defined
  const TrfeCombinedView axial = CombineViews(views, kAxial);
  EXPECT_TRUE(axial.R_cloud_trf.isApprox(turned, 1e-9)) << axial.R_cloud_trf;
  // One view without an open answer: the first view's way, as before.
  views[1].R_open.reset();
  EXPECT_TRUE(CombineViews(views, kAxial).R_cloud_trf.isApprox(R, 1e-9));
  // Open Y answers along X: still a proper frame, Y orthogonal to X.
  Eigen::Matrix3d along = R;
  along.col(1) = R.col(0);
  for (TrfeView& v : views) v.R_open = along;
  const TrfeCombinedView degenerate = CombineViews(views, kAxial);
  test::ExpectProperRotation(degenerate.R_cloud_trf);
  EXPECT_TRUE(degenerate.R_cloud_trf.col(0).isApprox(R.col(0), 1e-9));
}

// Views that disagree on Y's line by 90 degrees about X still give a proper frame with Y
// orthogonal to the combined X.
TEST(CombineViews, KeepsYOrthogonalToTheCombinedX) {
  std::mt19937 rng(4);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  std::vector<TrfeView> views(3);
  views[0].R_cloud_trf = R;
  views[1].R_cloud_trf = R * test::AngleAxis(0.3, Eigen::Vector3d::UnitZ());
  views[2].R_cloud_trf = R * test::AngleAxis(M_PI / 2, Eigen::Vector3d::UnitX());
  const TrfeCombinedView c = CombineViews(views, kNoSymmetry);
  test::ExpectProperRotation(c.R_cloud_trf);
  EXPECT_NEAR(c.R_cloud_trf.col(0).dot(c.R_cloud_trf.col(1)), 0.0, 1e-12);
}

TEST(CombineViews, RejectsNoViews) {
  EXPECT_THROW(CombineViews({}, kNoSymmetry), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::trfe
