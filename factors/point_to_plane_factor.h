// Point-to-plane factor: the dense geometric term of the pose graph (an ICP residual).
//
//   r = n_j . (T_j * T_i^-1 * p_i - p_j)                      (1 residual, metres)
//
// T_i = T_cami_obj and T_j = T_camj_obj are the target's poses in frames i and j; p_i (camera
// i) is a surface point of frame i and (p_j, n_j) (camera j) the point and unit normal of frame
// j it was associated with (tracker: projective association, frontends/dense_association.h).
// Only the distance along the normal counts, so a point may slide along the surface: the term
// constrains what the geometry constrains and nothing else (a cylinder's roll about its own axis
// is free), which is why it is unbiased where features are not (features on shading, highlights
// and silhouettes stay where the light and the camera are). Noise model: 1-D, on r in metres;
// usually NoiseModel::Unit(1).Robust(RobustKernel::Huber(huber_width)) (the huber_width
// constructor). Keys: pose_i, pose_j (PoseVariable), blocks q_i, t_i, q_j, t_j.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

class PointToPlaneFactor : public Factor {
 public:
  // Throws std::invalid_argument for non-finite values, a zero normal or a noise model that is
  // not 1-D; n_j is normalised.
  PointToPlaneFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_j,
                     const Eigen::Vector3d& n_j, NoiseModel noise);
  // Unit(1).Robust(Huber(huber_width)): a Huber width in metres.
  PointToPlaneFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_j,
                     const Eigen::Vector3d& n_j, double huber_width)
      : PointToPlaneFactor(pose_i, pose_j, p_i, p_j, n_j,
                           NoiseModel::Unit(1).Robust(RobustKernel::Huber(huber_width))) {}

  // The residual without Ceres, for tests and diagnostics (n_j unit).
  static double Residual(const SE3& T_i, const SE3& T_j, const Eigen::Vector3d& p_i,
                         const Eigen::Vector3d& p_j, const Eigen::Vector3d& n_j);

  std::string TypeName() const override { return "PointToPlane"; }
  int ResidualSize() const override { return 1; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  Eigen::Vector3d p_i_;
  Eigen::Vector3d p_j_;
  Eigen::Vector3d n_j_;
};

}  // namespace ncslam
