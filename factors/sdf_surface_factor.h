// SDF surface factor (paper eq. 6): an observed surface point lies on the zero level of the
// reconstruction's signed-distance field.
//
//   x_obj = T_cam_obj^-1 * p_cam                 (p_cam: the back-projected pixel, metres)
//   u     = x_obj / h - base                     (the factor's cell, factors/field_cell.h)
//   r     = sum_c w_c(u) s_c                     (1 residual, metres)
//
// T_cam_obj is the keyframe's pose (p_cam = T_cam_obj * p_obj, obj = the tracker's SRF), s_c the
// SDF values at the cell's 8 vertices (positive outside the object, towards the camera; negative
// inside), h the voxel size in metres. The cell is fixed when the factor is built: base =
// CellOf(T_cam_obj_estimate^-1 * p_cam, h) and sdf_corners = SdfCornerKeys(base); if a solve moves
// x_obj out of the cell the residual extrapolates linearly (field_cell.h).
//
// Noise model: 1-D on r, typically NoiseModel::Isotropic(1, sigma) with sigma the depth noise in
// metres and .Robust(RobustKernel::Huber(width)) against bad depth (width in sigmas).
//
// Keys: the PoseVariable of the keyframe (PoseKey(frame)), then the 8 corners' VectorVariables of
// size 1 (VoxelKey(kSdfKey, i, j, k)) in field_cell.h's corner order. Ceres cost: analytic
// Jacobians (factors/sdf_cell_cost.h), shared with SdfDistanceFactor.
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

namespace ncslam {

// VoxelKey(kSdfKey, base + CellCornerOffset(c)) for c = 0..7: the SDF keys of the cell whose
// base vertex is `base`. Throws std::out_of_range for a vertex outside VoxelKey's range.
std::array<Key, factors::kCellCorners> SdfCornerKeys(const Eigen::Vector3i& cell_base);

class SdfSurfaceFactor : public Factor {
 public:
  // Throws std::invalid_argument for a non-finite p_cam, a voxel size that is not positive and
  // finite, or a noise model that is not 1-D.
  SdfSurfaceFactor(Key pose, const std::array<Key, factors::kCellCorners>& sdf_corners,
                   const Eigen::Vector3i& cell_base, double voxel_size,
                   const Eigen::Vector3d& p_cam, NoiseModel noise);

  // The unwhitened residual r above (noise().Whiten(r) is what the solver sees).
  static double Residual(const SE3& T_cam_obj,
                         const std::array<double, factors::kCellCorners>& corner_values,
                         const Eigen::Vector3i& cell_base, double voxel_size,
                         const Eigen::Vector3d& p_cam);

  std::string TypeName() const override { return "SdfSurface"; }
  int ResidualSize() const override { return 1; }

  const Eigen::Vector3d& p_cam() const { return residual_.p_cam; }
  const Eigen::Vector3i& cell_base() const { return residual_.cell_base; }
  double voxel_size() const { return residual_.voxel_size; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  factors::SdfCellResidual residual_;  // label 0
};

}  // namespace ncslam
