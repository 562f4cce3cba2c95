#include "ncslam/core/right_quaternion_manifold.h"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <random>

#include "ncslam/core/se3.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

TEST(RightQuaternionManifold, InvariantsHoldAtRandomPoints) {
  using namespace ceres;  // the macro names ceres::Vector and its matchers unqualified
  std::mt19937 rng(50);
  const RightQuaternionManifold manifold;
  const ceres::Manifold& m = manifold;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d x = test::RandomPose(rng, 3.0, 0.0).Xyzw();
    const Eigen::Vector4d y = test::RandomPose(rng, 3.0, 0.0).Xyzw();
    const Eigen::Vector3d delta = 0.5 * test::RandomUnit(rng);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(m, x, delta, y, 1e-9);
  }
}

TEST(RightQuaternionManifold, PlusIsRightMultiplicationByExp) {
  const Eigen::Quaterniond q = SO3Exp(Eigen::Vector3d(0.3, -0.4, 1.0));
  const Eigen::Vector3d d(0.0, 0.0, 0.5);  // half a radian about the body z axis
  Eigen::Vector4d out;
  RightQuaternionManifold().Plus(q.coeffs().data(), d.data(), out.data());
  const Eigen::Quaterniond expected = q * SO3Exp(d);
  EXPECT_LT(RotationGeodesicDistance(Eigen::Quaterniond(out[3], out[0], out[1], out[2]), expected),
            1e-12);
  // The same as SE3::Plus on the rotation part.
  Vector6d xi;
  xi << 0, 0, 0, d;
  EXPECT_LT(RotationGeodesicDistance(SE3(q, Eigen::Vector3d::Zero()).Plus(xi).rotation(), expected),
            1e-12);
  Eigen::Vector3d back;
  RightQuaternionManifold().Minus(out.data(), q.coeffs().data(), back.data());
  EXPECT_TRUE(back.isApprox(d, 1e-12));
}

}  // namespace
}  // namespace ncslam
