// SDF distance factor (paper eq. 7): a sample on the camera ray of an observed pixel, inside the
// truncation band around the observed surface, carries its signed distance to that surface.
//
//   x_obj = T_cam_obj^-1 * p_cam_sample          (the sample, camera frame, metres)
//   u     = x_obj / h - base                     (the factor's cell, factors/field_cell.h)
//   r     = sum_c w_c(u) s_c - label             (1 residual, metres)
//
// The pixel's ray meets the surface at range d (distance from the camera centre, metres); the
// sample is at range z on the same ray, and its label is the signed distance along the ray,
//
//   label = clamp(d - z, -truncation, truncation)          (RayLabel; the caller clamps)
//
// positive in front of the surface (towards the camera, outside the object), like the field.
// Along the ray is the true distance for a plane seen frontally and an over-estimate of it
// otherwise (the usual TSDF approximation). Frames, corners, keys, noise model and the cell's
// choice are those of SdfSurfaceFactor (sdf_surface_factor.h): this is that factor with the
// label subtracted, over the same Ceres cost (factors/sdf_cell_cost.h). Noise: 1-D, e.g.
// NoiseModel::Isotropic(1, sigma).Robust(RobustKernel::Huber(width)).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "ncslam/core/factor.h"
#include "ncslam/core/key.h"
#include "ncslam/core/se3.h"
#include "ncslam/factors/field_cell.h"
#include "ncslam/factors/sdf_cell_cost.h"
#include "ncslam/factors/sdf_surface_factor.h"  // SdfCornerKeys

namespace ncslam {

class SdfDistanceFactor : public Factor {
 public:
  // Throws std::invalid_argument for a non-finite p_cam_sample or label, a voxel size that is not
  // positive and finite, or a noise model that is not 1-D.
  SdfDistanceFactor(Key pose, const std::array<Key, factors::kCellCorners>& sdf_corners,
                    const Eigen::Vector3i& cell_base, double voxel_size,
                    const Eigen::Vector3d& p_cam_sample, double label, NoiseModel noise);

  // The unwhitened residual r above (noise().Whiten(r) is what the solver sees).
  static double Residual(const SE3& T_cam_obj,
                         const std::array<double, factors::kCellCorners>& corner_values,
                         const Eigen::Vector3i& cell_base, double voxel_size,
                         const Eigen::Vector3d& p_cam_sample, double label);
  // clamp(surface_range - sample_range, -truncation, truncation), the label above. Throws
  // std::invalid_argument for non-finite ranges or a truncation that is not positive and finite.
  static double RayLabel(double surface_range, double sample_range, double truncation);

  std::string TypeName() const override { return "SdfDistance"; }
  int ResidualSize() const override { return 1; }

  const Eigen::Vector3d& p_cam_sample() const { return residual_.p_cam; }
  double label() const { return residual_.label; }
  const Eigen::Vector3i& cell_base() const { return residual_.cell_base; }
  double voxel_size() const { return residual_.voxel_size; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  factors::SdfCellResidual residual_;
};

}  // namespace ncslam
