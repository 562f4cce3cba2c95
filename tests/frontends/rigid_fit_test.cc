#include "ncslam/frontends/rigid_fit.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/test_util.h"

namespace ncslam {
namespace {

TEST(RigidFitTest, RecoversTheTransformExactly) {
  std::mt19937 rng(1);
  const SE3 T_j_i = test::RandomPose(rng, 3.0, 2.0);
  std::vector<PointMatch> matches;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), 4.0 + u(rng));
    matches.push_back({p, Eigen::Vector3d::UnitZ(), T_j_i * p, Eigen::Vector3d::UnitZ()});
  }
  const std::optional<SE3> T = FitRigidTransform(matches);
  ASSERT_TRUE(T.has_value());
  EXPECT_LT((T->Matrix() - T_j_i.Matrix()).norm(), 1e-9);
  // A subset of three.
  const std::optional<SE3> T3 = FitRigidTransform(matches, {2, 5, 7});
  ASSERT_TRUE(T3.has_value());
  EXPECT_LT((T3->Matrix() - T_j_i.Matrix()).norm(), 1e-9);
}

TEST(RigidFitTest, NeverReturnsAReflection) {
  std::mt19937 rng(2);
  std::vector<PointMatch> matches;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    matches.push_back({p, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(-p.x(), p.y(), p.z()),
                       Eigen::Vector3d::UnitZ()});  // mirrored: no rotation fits
  }
  const std::optional<SE3> T = FitRigidTransform(matches);
  ASSERT_TRUE(T.has_value());
  EXPECT_NEAR(T->RotationMatrix().determinant(), 1.0, 1e-9);
}

TEST(RigidFitTest, DegenerateConfigurationsGiveNothing) {
  std::vector<PointMatch> matches;
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d p(0.1 * k, 0.0, 2.0);  // collinear
    matches.push_back({p, Eigen::Vector3d::UnitZ(), p, Eigen::Vector3d::UnitZ()});
  }
  EXPECT_FALSE(FitRigidTransform(matches).has_value());
  EXPECT_FALSE(FitRigidTransform(matches, {0, 1}).has_value());
}

}  // namespace
}  // namespace ncslam
