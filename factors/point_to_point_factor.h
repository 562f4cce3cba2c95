// Point-to-point factor (Han et al., eq. 2).
//
//   r = T_j * T_i^-1 * p_i - p_j                              (3 residuals, metres)
//
// T_i = T_cami_obj and T_j = T_camj_obj are the target's poses in frames i and j; p_i (camera
// i) and p_j (camera j) are one matched 3D point pair. Noise model: 3-D, on r in metres (camera
// j); the usual one is NoiseModel::Unit(3).Robust(RobustKernel::Huber(huber_width)), under which
// matches farther apart than huber_width metres count linearly (outliers). Keys: pose_i, pose_j
// (PoseVariable), so the cost's blocks are q_i, t_i, q_j, t_j.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

class PointToPointFactor : public Factor {
 public:
  // Throws std::invalid_argument for a noise model that is not 3-D.
  PointToPointFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_j,
                     NoiseModel noise);
  // Unit(3).Robust(Huber(huber_width)): a Huber width in metres.
  PointToPointFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_j,
                     double huber_width)
      : PointToPointFactor(pose_i, pose_j, p_i, p_j,
                           NoiseModel::Unit(3).Robust(RobustKernel::Huber(huber_width))) {}

  // The residual without Ceres, for tests and diagnostics.
  static Eigen::Vector3d Residual(const SE3& T_i, const SE3& T_j, const Eigen::Vector3d& p_i,
                                  const Eigen::Vector3d& p_j);

  std::string TypeName() const override { return "PointToPoint"; }
  int ResidualSize() const override { return 3; }

  const Eigen::Vector3d& p_i() const { return p_i_; }
  const Eigen::Vector3d& p_j() const { return p_j_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  Eigen::Vector3d p_i_;
  Eigen::Vector3d p_j_;
};

}  // namespace ncslam
