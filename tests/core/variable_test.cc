#include "ncslam/core/variable.h"

#include <gtest/gtest.h>

#include "ncslam/core/right_quaternion_manifold.h"

namespace ncslam {
namespace {

TEST(PoseVariable, StoresXyzwAndTranslation) {
  const SE3 T(SO3Exp(Eigen::Vector3d(0.0, 0.0, M_PI / 2)), Eigen::Vector3d(1, 2, 3));
  PoseVariable v(T);
  ASSERT_EQ(v.NumBlocks(), 2);
  EXPECT_EQ(v.BlockSize(PoseVariable::kRotationBlock), 4);
  EXPECT_EQ(v.BlockSize(PoseVariable::kTranslationBlock), 3);
  EXPECT_NEAR(v.BlockData(0)[2], std::sqrt(0.5), 1e-12);  // z
  EXPECT_NEAR(v.BlockData(0)[3], std::sqrt(0.5), 1e-12);  // w
  EXPECT_EQ(v.BlockData(1)[2], 3.0);
  EXPECT_TRUE(v.value().Matrix().isApprox(T.Matrix()));
  EXPECT_EQ(v.CreateManifold(PoseVariable::kTranslationBlock), nullptr);
}

TEST(PoseVariable, RotationBlockUsesRightMultipliedManifold) {
  PoseVariable v;
  auto manifold = v.CreateManifold(PoseVariable::kRotationBlock);
  ASSERT_NE(manifold, nullptr);
  EXPECT_NE(dynamic_cast<RightQuaternionManifold*>(manifold.get()), nullptr);
  EXPECT_EQ(manifold->TangentSize(), 3);
}

TEST(VectorVariable, LargeBlock) {
  Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(4096, 0.0, 1.0);
  VectorVariable v(values);
  EXPECT_EQ(v.Dimension(), 4096);
  EXPECT_EQ(v.value()[4095], 1.0);
  v.value()[0] = 5.0;
  EXPECT_EQ(v.BlockData(0)[0], 5.0);
  EXPECT_THROW(VectorVariable(Eigen::VectorXd()), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
