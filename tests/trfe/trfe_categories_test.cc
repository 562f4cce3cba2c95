#include "ncslam/frontends/trfe/trfe_categories.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "ncslam/core/se3.h"
#include "ncslam/sim/procedural_spacecraft.h"
#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(),
                      kZ = Eigen::Vector3d::UnitZ();

double Geodesic(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0));
}

TEST(TrfeCategories, NamesAndIndicesMatchTheGenerator) {
  ASSERT_EQ(sim::AllShapeCategories().size(), static_cast<size_t>(kNumCategories));
  for (auto c : sim::AllShapeCategories()) {
    EXPECT_EQ(CategoryName(static_cast<int>(c)), sim::ShapeCategoryName(c));
  }
  EXPECT_EQ(CategoryName(kSquare), "square");
  EXPECT_EQ(CategoryName(kNoSymmetry), "nosym");
  EXPECT_EQ(CategoryName(kTwoFold), "twofold");
  EXPECT_EQ(CategoryName(kAxial), "axial");
  EXPECT_THROW(CategoryName(4), std::out_of_range);
  EXPECT_THROW(CategoryName(-1), std::out_of_range);
  EXPECT_THROW(CategorySymmetries(kNumCategories), std::out_of_range);
  EXPECT_TRUE(IsAxial(kAxial));
  EXPECT_FALSE(IsAxial(kTwoFold));
}

// The square category accepts exactly the generator's eight square-prism rotations.
TEST(CategorySymmetries, OfTheSquareCategoryAreTheGeneratorsSquarePrismRotations) {
  const auto square = CategorySymmetries(kSquare);
  const std::vector<SE3> generator =
      sim::MakeRandomSpacecraft(sim::ShapeCategory::kSquare, 3).symmetries;
  ASSERT_EQ(square.size(), 8u);
  ASSERT_EQ(generator.size(), 8u);
  EXPECT_TRUE(square.front().toRotationMatrix().isIdentity(1e-12));
  for (const SE3& S : generator) {
    double nearest = M_PI;
    for (const auto& q : square) {
      nearest = std::min(nearest, Geodesic(q.toRotationMatrix(), S.rotation().toRotationMatrix()));
    }
    EXPECT_LT(nearest, 1e-9);
  }
  // Each answer scores zero, a quarter turn about Y (X onto Z) does not.
  const Eigen::Matrix3d R = test::AngleAxis(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  for (const auto& q : square) {
    EXPECT_NEAR(CategoryRotationError(R * q.toRotationMatrix(), R, kSquare), 0.0, 1e-9);
  }
  EXPECT_NEAR(CategoryRotationError(R * test::AngleAxis(M_PI / 2, kY), R, kSquare), M_PI / 2, 1e-9);
  EXPECT_NEAR(LineRotationError(R * test::AngleAxis(M_PI / 2, kX), R, kSquare), 0.0, 1e-9);
}

TEST(CategorySymmetries, AreIdentityFirstThenTheHalfTurnsOfTwofold) {
  EXPECT_EQ(CategorySymmetries(kNoSymmetry).size(), 1u);
  EXPECT_EQ(CategorySymmetries(kAxial).size(), 1u);
  const auto twofold = CategorySymmetries(kTwoFold);
  ASSERT_EQ(twofold.size(), 4u);
  EXPECT_TRUE(twofold[0].toRotationMatrix().isIdentity(1e-15));
  for (size_t i = 1; i < 4; ++i) {
    const Eigen::Matrix3d S = twofold[i].toRotationMatrix();
    // A half turn about axis i - 1: diagonal, +1 on that axis, -1 on the two others.
    Eigen::Vector3d diagonal = -Eigen::Vector3d::Ones();
    diagonal[i - 1] = 1.0;
    EXPECT_TRUE(S.isApprox(Eigen::Matrix3d(diagonal.asDiagonal()), 1e-12)) << S;
  }
}

TEST(CategoryRotationError, IsZeroAtEveryAcceptedAnswer) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    EXPECT_NEAR(CategoryRotationError(R, R, kNoSymmetry), 0.0, 1e-7);
    for (const Eigen::Quaterniond& s : CategorySymmetries(kTwoFold)) {
      EXPECT_NEAR(CategoryRotationError(R * s.toRotationMatrix(), R, kTwoFold), 0.0, 1e-7);
    }
    for (double theta : {0.0, 0.4, 2.0, M_PI, -1.3}) {
      EXPECT_NEAR(CategoryRotationError(R * test::AngleAxis(theta, kX), R, kAxial), 0.0, 1e-7);
    }
  }
}

TEST(CategoryRotationError, EqualsTheGeodesicAngleToTheNearestAnswer) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(0.05, 1.4);  // < pi/2: the nearest stays S
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    const double alpha = angle(rng);
    const Eigen::Matrix3d D = test::AngleAxis(alpha, test::RandomRotation(rng).col(0));
    EXPECT_NEAR(CategoryRotationError(R * D, R, kNoSymmetry), alpha, 1e-7);
    for (const Eigen::Quaterniond& s : CategorySymmetries(kTwoFold)) {
      EXPECT_NEAR(CategoryRotationError(R * s.toRotationMatrix() * D, R, kTwoFold), alpha, 1e-7);
    }
    // Away from every answer: the smallest of the four geodesic angles.
    const Eigen::Matrix3d R_pred = test::RandomRotation(rng);
    double best = M_PI;
    for (const Eigen::Quaterniond& s : CategorySymmetries(kTwoFold)) {
      best = std::min(best, Geodesic(R_pred, R * s.toRotationMatrix()));
    }
    EXPECT_NEAR(CategoryRotationError(R_pred, R, kTwoFold), best, 1e-6);
    EXPECT_NEAR(CategoryRotationError(R_pred, R, kNoSymmetry), Geodesic(R_pred, R), 1e-6);
  }
  // A flip is an error of pi for nosym.
  EXPECT_NEAR(
      CategoryRotationError(test::AngleAxis(M_PI, kZ), Eigen::Matrix3d::Identity(), kNoSymmetry),
      M_PI, 1e-9);
}

TEST(CategoryRotationError, AxialIsTheAngleBetweenTheXAxes) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng), R_pred = test::RandomRotation(rng);
    EXPECT_NEAR(CategoryRotationError(R_pred, R, kAxial), test::Angle(R_pred.col(0), R.col(0)),
                1e-12);
  }
  // A tilt of phi with any twist: phi; X reversed: pi (not an accepted answer).
  const Eigen::Matrix3d R = test::AngleAxis(0.9, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(
      CategoryRotationError(R * test::AngleAxis(1.1, kX) * test::AngleAxis(0.3, kY), R, kAxial),
      0.3, 1e-9);
  EXPECT_NEAR(CategoryRotationError(R * test::AngleAxis(M_PI, kZ), R, kAxial), M_PI, 1e-9);
}

TEST(LineRotationError, IgnoresTheDirectionsOfXAndYButNotTheirLines) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    const Eigen::Matrix3d D = test::AngleAxis(0.2, test::RandomRotation(rng).col(0));
    // Every sign pair of X and Y (a rotation by pi about X, Y or Z) on a small error D.
    for (const Eigen::Quaterniond& s : CategorySymmetries(kTwoFold)) {
      const Eigen::Matrix3d R_pred = R * s.toRotationMatrix() * D;
      for (int category : {kNoSymmetry, kTwoFold}) {
        EXPECT_NEAR(LineRotationError(R_pred, R, category), 0.2, 1e-7) << category;
      }
      // The full error of nosym is the flip's, of twofold the same 0.2.
      EXPECT_NEAR(CategoryRotationError(R_pred, R, kTwoFold), 0.2, 1e-7);
    }
    // Axial: X reversed and tilted by 0.3 is 0.3 off its line (pi - 0.3 off its direction).
    const Eigen::Matrix3d R_pred = R * test::AngleAxis(M_PI, kZ) * test::AngleAxis(0.3, kY);
    EXPECT_NEAR(LineRotationError(R_pred, R, kAxial), 0.3, 1e-9);
    EXPECT_NEAR(CategoryRotationError(R_pred, R, kAxial), M_PI - 0.3, 1e-9);
    // X and Z swapped: a line error of pi/2 whatever the signs.
    const Eigen::Matrix3d swapped = R * test::AngleAxis(M_PI / 2, kY);
    EXPECT_NEAR(LineRotationError(swapped, R, kNoSymmetry), M_PI / 2, 1e-9);
    EXPECT_NEAR(LineRotationError(swapped, R, kAxial), M_PI / 2, 1e-9);
  }
}

TEST(DefinesDirection, NosymBothAxesAxialXTwofoldNeither) {
  EXPECT_TRUE(DefinesDirection(kNoSymmetry, 0));
  EXPECT_TRUE(DefinesDirection(kNoSymmetry, 1));
  EXPECT_TRUE(DefinesDirection(kAxial, 0));
  EXPECT_FALSE(DefinesDirection(kAxial, 1));
  EXPECT_FALSE(DefinesDirection(kTwoFold, 0));
  EXPECT_FALSE(DefinesDirection(kTwoFold, 1));
}

// The axes a prediction reverses, read through the nearest half turn: a half turn about one
// axis reverses the two others, whatever small line error comes with it.
TEST(ReversedAxes, NamesTheTwoAxesAHalfTurnReverses) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    const Eigen::Matrix3d tilt = test::AngleAxis(0.2, Eigen::Vector3d(1, -2, 0.5).normalized());
    EXPECT_EQ(ReversedAxes(R * tilt, R, kNoSymmetry), (std::array<int, 3>{0, 0, 0}));
    const std::array<std::array<int, 3>, 3> expected = {
        std::array<int, 3>{0, 1, 1}, std::array<int, 3>{1, 0, 1}, std::array<int, 3>{1, 1, 0}};
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Matrix3d turned = R * test::AngleAxis(M_PI, Eigen::Vector3d::Unit(axis)) * tilt;
      EXPECT_EQ(ReversedAxes(turned, R, kNoSymmetry), expected[axis]) << axis;
      // Two-fold and square answers hold every half turn: no direction to get wrong.
      EXPECT_EQ(ReversedAxes(turned, R, kTwoFold), (std::array<int, 3>{-1, -1, -1}));
      EXPECT_EQ(ReversedAxes(turned, R, kSquare), (std::array<int, 3>{-1, -1, -1}));
    }
    // Axial: only X, reversed when more than 90 degrees from the true X, whatever Y does.
    const Eigen::Matrix3d spun = R * test::AngleAxis(1.0, kX) * tilt;
    EXPECT_EQ(ReversedAxes(spun, R, kAxial), (std::array<int, 3>{0, -1, -1}));
    EXPECT_EQ(ReversedAxes(R * test::AngleAxis(M_PI, kZ) * tilt, R, kAxial),
              (std::array<int, 3>{1, -1, -1}));
  }
}

}  // namespace
}  // namespace ncslam::trfe
