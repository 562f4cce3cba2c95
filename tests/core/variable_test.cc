#include "core/variable.h"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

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

TEST(PoseVariable, RotationManifoldInvariantsHold) {
  PoseVariable v(SE3(SO3Exp(Eigen::Vector3d(0.3, -0.2, 0.5)), Eigen::Vector3d::Zero()));
  auto manifold = v.CreateManifold(PoseVariable::kRotationBlock);
  ASSERT_NE(manifold, nullptr);
  const Eigen::Vector4d x = Eigen::Map<const Eigen::Vector4d>(v.BlockData(0));
  const Eigen::Vector3d delta(0.01, -0.02, 0.03);
  const Eigen::Vector4d y = SO3Exp(Eigen::Vector3d(-0.4, 0.1, 0.2)).coeffs();
  using namespace ceres;  // the macro names ceres::Vector and the matchers unqualified
  const ceres::Manifold& m = *manifold;
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(m, x, delta, y, 1e-9);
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
