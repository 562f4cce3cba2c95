// Normal-angle factor (Han et al., eq. 3).
//
//   a = R_j * R_i^-1 * n_i,  b = n_j,  theta = angle(a, b) in [0, pi]
//   lambda = || (p_i + p_j) / 2 ||                           (metres, fixed at construction)
//   r = (lambda / pi) * theta * (a - b) / ||a - b||          (3 residuals, metres)
//
// so ||r|| = lambda * theta / pi, the paper's scalar loss. The residual is a vector along the
// chord a - b because theta / ||a - b|| = theta / (2 sin(theta / 2)) is smooth on [0, pi] (from 1
// to pi / 2): r is differentiable at theta = 0, where the scalar angle has a kink and its
// gradient would be NaN, and its Jacobian stays bounded up to antiparallel normals (unlike the
// rotation-axis form theta * (a x b) / ||a x b||, whose Jacobian grows like 1 / sin(theta) and
// lets wrong matches dominate a robust solve). Near theta = 0 the ratio is replaced by its
// Taylor series 1 + d^2 / 24 (d = ||a - b||), computed without a square root. The scaling by
// lambda, the points' range, gives this term the same order of magnitude as the point-to-point
// distance. Noise model: 3-D, on r in metres (a unit model by default; under
// NoiseModel::Unit(3).Robust(RobustKernel::Huber(d)) the kernel width d is in metres, as for the
// point-to-point term). Keys: pose_i, pose_j; translations do not enter (zero Jacobian).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

// |a + b|^2 is floored at this (antiparallel normals) before its square root, and below it
// |a - b|^2 takes the Taylor branch; MatchSetFactor's analytic form uses the same floor.
inline constexpr double kNormalAngleSmallChordSquared = 1e-12;

class NormalAngleFactor : public Factor {
 public:
  // n_i, n_j are normalised here; they must be non-zero. Throws std::invalid_argument for a zero
  // or non-finite normal or a noise model that is not 3-D.
  NormalAngleFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& n_i,
                    const Eigen::Vector3d& p_j, const Eigen::Vector3d& n_j,
                    NoiseModel noise = NoiseModel::Unit(3));

  static Eigen::Vector3d Residual(const SE3& T_i, const SE3& T_j, const Eigen::Vector3d& p_i,
                                  const Eigen::Vector3d& n_i, const Eigen::Vector3d& p_j,
                                  const Eigen::Vector3d& n_j);

  std::string TypeName() const override { return "NormalAngle"; }
  int ResidualSize() const override { return 3; }

  double lambda() const { return lambda_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  Eigen::Vector3d n_i_;
  Eigen::Vector3d n_j_;
  double lambda_;
};

}  // namespace ncslam
