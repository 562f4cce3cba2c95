// Pose prior: softly anchors a pose to a measured value (to fix the gauge without freezing the
// variable, or to carry a constant-velocity guess).
//
//   dT = T_prior^-1 * T = (dq, dt)
//   r  = [ dt ; 2 * vec(dq) ]              (6 residuals, metres then radians; dq with w >= 0)
//
// in the prior's frame. 2 * vec(dq) equals the rotation vector of dq to second order. Noise
// model: 6-D on r, e.g. NoiseModel::Diagonal(sigma_t x3, sigma_r x3) (the sigma constructor,
// sigma_t in metres and sigma_r in radians) or NoiseModel::SqrtInformation(S) for a full 6x6
// square-root information S; a robust kernel acts on the whitened residual (width in sigmas).
// Key: one PoseVariable.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

class PosePriorFactor : public Factor {
 public:
  // Throws std::invalid_argument for a noise model that is not 6-D.
  PosePriorFactor(Key pose, const SE3& T_prior, NoiseModel noise);
  // Diagonal(sigma_translation x3, sigma_rotation x3); throws std::invalid_argument unless both
  // are positive and finite.
  PosePriorFactor(Key pose, const SE3& T_prior, double sigma_translation, double sigma_rotation);

  // The unwhitened residual r above (noise().Whiten(r) is what the solver sees).
  static Vector6d Residual(const SE3& T, const SE3& T_prior);
  // Diagonal(sigma_translation x3, sigma_rotation x3), the model of the sigma constructor.
  static NoiseModel SigmaNoise(double sigma_translation, double sigma_rotation);

  std::string TypeName() const override { return "PosePrior"; }
  int ResidualSize() const override { return 6; }

  const SE3& prior() const { return T_prior_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  SE3 T_prior_;
};

}  // namespace ncslam
