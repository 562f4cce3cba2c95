// Pose prior: softly anchors a pose to a measured value (to fix the gauge without freezing the
// variable, or to carry a constant-velocity guess).
//
//   dT = T_prior^-1 * T = (dq, dt)
//   r  = S * [ dt ; 2 * vec(dq) ]          (6 residuals; dq taken with w >= 0)
//
// 2 * vec(dq) equals the rotation vector of dq to second order. S is the square-root
// information (upper-triangular, 6x6), by default diag(1/sigma_t x3, 1/sigma_r x3) with sigma_t
// in metres and sigma_r in radians. Key: one PoseVariable.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

class PosePriorFactor : public Factor {
 public:
  PosePriorFactor(Key pose, const SE3& T_prior, double sigma_translation, double sigma_rotation,
                  RobustKernel kernel = RobustKernel::None());
  PosePriorFactor(Key pose, const SE3& T_prior, const Matrix6d& sqrt_information,
                  RobustKernel kernel = RobustKernel::None());

  static Vector6d Residual(const SE3& T, const SE3& T_prior, const Matrix6d& sqrt_information);

  std::string TypeName() const override { return "PosePrior"; }
  int ResidualSize() const override { return 6; }
  std::unique_ptr<ceres::CostFunction> CreateCost() const override;

  const SE3& prior() const { return T_prior_; }

 private:
  SE3 T_prior_;
  Matrix6d sqrt_information_;
};

}  // namespace ncslam
