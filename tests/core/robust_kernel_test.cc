#include "ncslam/core/robust_kernel.h"

#include <gtest/gtest.h>

namespace ncslam {
namespace {

TEST(RobustKernel, HuberIsQuadraticInsideAndLinearOutside) {
  const RobustKernel huber = RobustKernel::Huber(0.1);
  EXPECT_DOUBLE_EQ(huber.Evaluate(0.05 * 0.05), 0.05 * 0.05);
  // Outside: 2 d |r| - d^2.
  EXPECT_NEAR(huber.Evaluate(1.0), 2 * 0.1 * 1.0 - 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(RobustKernel::None().Evaluate(4.0), 4.0);
  EXPECT_EQ(RobustKernel::None().Create(), nullptr);
  EXPECT_LT(RobustKernel::Cauchy(0.1).Evaluate(100.0), 1.0);
}

TEST(RobustKernel, RejectsNonPositiveWidth) {
  EXPECT_THROW(RobustKernel::Huber(0.0).Create(), std::invalid_argument);
  EXPECT_THROW(RobustKernel::Cauchy(-1.0).Create(), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
