#include "ncslam/frontends/trf_origin.h"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "ncslam/frontends/trfe/trfe_categories.h"

namespace ncslam {
namespace {

TEST(CentredAxes, FollowTheCategorysSymmetries) {
  using Axes = std::array<bool, 3>;
  EXPECT_EQ(CentredAxes(trfe::kNoSymmetry), (Axes{false, false, false}));
  EXPECT_EQ(CentredAxes(trfe::kTwoFold), (Axes{true, true, true}));
  EXPECT_EQ(CentredAxes(trfe::kSquare), (Axes{true, true, true}));
  EXPECT_EQ(CentredAxes(trfe::kAxial), (Axes{false, true, true}));
}

// The three faces of a box that face +X, +Y and +Z of its body frame (a view from one corner),
// with a few stray points, placed at T_srf_trf = (R, t).
trfe::CloudMatrix6f OneSidedBox(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  const Eigen::Vector3d half(1.5, 0.8, 0.4);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> body;
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < 6000; ++i) {
      Eigen::Vector3d q(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
      q[axis] = half[axis];
      body.push_back(q);
    }
  }
  for (int i = 0; i < 8; ++i) body.emplace_back(6.0 + i, -5.0, 7.0);  // stray returns
  trfe::CloudMatrix6f cloud = trfe::CloudMatrix6f::Zero(body.size(), 6);
  for (size_t i = 0; i < body.size(); ++i) {
    cloud.block<1, 3>(i, 0) = (R * body[i] + t).transpose().cast<float>();
  }
  return cloud;
}

TEST(SymmetricOrigin, ASymmetricBoxSeenFromOneCornerGetsItsCentre) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(2.0, -1.0, 5.0);
  const std::vector<Eigen::Vector3d> points = AreaUniformPoints(OneSidedBox(R, t), 0.05);
  // The centroid of what was seen lies towards the seen corner ...
  const Eigen::Vector3d centroid = SymmetricOrigin(points, R, {false, false, false});
  EXPECT_LT((centroid - AreaUniformCentroid(OneSidedBox(R, t), 0.05)).norm(), 1e-9);
  EXPECT_GT((centroid - t).norm(), 0.3);
  // ... the middle of the extents along the symmetric axes at the centre (within a voxel),
  // although eight stray returns lie metres away.
  EXPECT_LT((SymmetricOrigin(points, R, CentredAxes(trfe::kSquare)) - t).norm(), 0.05);
  // Axial: the centroid's X, the extent's Y and Z.
  const Eigen::Vector3d axial =
      R.transpose() * (SymmetricOrigin(points, R, CentredAxes(trfe::kAxial)) - t);
  const Eigen::Vector3d centroid_body = R.transpose() * (centroid - t);
  EXPECT_NEAR(axial.x(), centroid_body.x(), 1e-9);
  EXPECT_LT(axial.tail<2>().norm(), 0.05);
  EXPECT_GT(centroid_body.tail<2>().norm(), 0.1);
  EXPECT_THROW(SymmetricOrigin({}, R, {true, true, true}), std::invalid_argument);
}

// With an uncentred origin given (the learned one), the axes not centred take its coordinates
// and the centred ones the extent's middle, whatever it says along them.
TEST(SymmetricOrigin, TheGivenOriginHoldsAlongTheAxesNotCentred) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(-0.4, Eigen::Vector3d(0.3, 1, -1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(-1.0, 0.5, 3.0);
  const std::vector<Eigen::Vector3d> points = AreaUniformPoints(OneSidedBox(R, t), 0.05);
  const Eigen::Vector3d given = t + R * Eigen::Vector3d(0.2, -0.7, 0.9);
  EXPECT_LT((SymmetricOrigin(points, R, {false, false, false}, given) - given).norm(), 1e-12);
  const Eigen::Vector3d axial_body =
      R.transpose() * (SymmetricOrigin(points, R, CentredAxes(trfe::kAxial), given) - t);
  EXPECT_NEAR(axial_body.x(), 0.2, 1e-9);
  EXPECT_LT(axial_body.tail<2>().norm(), 0.05);
  EXPECT_LT((SymmetricOrigin(points, R, CentredAxes(trfe::kSquare), given) - t).norm(), 0.05);
}

}  // namespace
}  // namespace ncslam
