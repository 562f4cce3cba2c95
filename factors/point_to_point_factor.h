// Point-to-point factor (Han et al., eq. 2).
//
//   r = T_j * T_i^-1 * p_i - p_j                              (3 residuals, metres)
//
// T_i = T_cami_obj and T_j = T_camj_obj are the target's poses in frames i and j; p_i (camera
// i) and p_j (camera j) are one matched 3D point pair. Under a Huber kernel of width
// `huber_width` metres, matches farther apart than that count linearly (outliers). Keys:
// pose_i, pose_j (PoseVariable), so the cost's blocks are q_i, t_i, q_j, t_j.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

class PointToPointFactor : public Factor {
 public:
  PointToPointFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_j,
                     RobustKernel kernel);
  PointToPointFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_j,
                     double huber_width)
      : PointToPointFactor(pose_i, pose_j, p_i, p_j, RobustKernel::Huber(huber_width)) {}

  // The residual without Ceres, for tests and diagnostics.
  static Eigen::Vector3d Residual(const SE3& T_i, const SE3& T_j, const Eigen::Vector3d& p_i,
                                  const Eigen::Vector3d& p_j);

  std::string TypeName() const override { return "PointToPoint"; }
  int ResidualSize() const override { return 3; }
  std::unique_ptr<ceres::CostFunction> CreateCost() const override;

  const Eigen::Vector3d& p_i() const { return p_i_; }
  const Eigen::Vector3d& p_j() const { return p_j_; }

 private:
  Eigen::Vector3d p_i_;
  Eigen::Vector3d p_j_;
};

}  // namespace ncslam
