#include "ncslam/factors/sdf_distance_factor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ncslam {
namespace {

constexpr const char* kTypeName = "SdfDistanceFactor";

factors::SdfCellResidual Validated(const Eigen::Vector3i& cell_base, double voxel_size,
                                   const Eigen::Vector3d& p_cam_sample, double label) {
  return factors::MakeSdfCellResidual(p_cam_sample, cell_base, voxel_size, label, kTypeName);
}

}  // namespace

SdfDistanceFactor::SdfDistanceFactor(Key pose,
                                     const std::array<Key, factors::kCellCorners>& sdf_corners,
                                     const Eigen::Vector3i& cell_base, double voxel_size,
                                     const Eigen::Vector3d& p_cam_sample, double label,
                                     NoiseModel noise)
    : Factor(factors::SdfCellKeys(pose, sdf_corners), RequireDim(std::move(noise), 1, kTypeName)),
      residual_(Validated(cell_base, voxel_size, p_cam_sample, label)) {}

double SdfDistanceFactor::Residual(const SE3& T_cam_obj,
                                   const std::array<double, factors::kCellCorners>& corner_values,
                                   const Eigen::Vector3i& cell_base, double voxel_size,
                                   const Eigen::Vector3d& p_cam_sample, double label) {
  return factors::SdfCellResidualValue(Validated(cell_base, voxel_size, p_cam_sample, label),
                                       T_cam_obj.rotation(), T_cam_obj.translation(),
                                       corner_values);
}

double SdfDistanceFactor::RayLabel(double surface_range, double sample_range, double truncation) {
  if (!std::isfinite(surface_range) || !std::isfinite(sample_range)) {
    throw std::invalid_argument(std::string(kTypeName) + ": ray ranges must be finite");
  }
  if (!(truncation > 0.0) || !std::isfinite(truncation)) {
    throw std::invalid_argument(std::string(kTypeName) + ": truncation " +
                                std::to_string(truncation) + " must be positive and finite");
  }
  return std::clamp(surface_range - sample_range, -truncation, truncation);
}

std::unique_ptr<ceres::CostFunction> SdfDistanceFactor::CreateResidualCost() const {
  return factors::MakeSdfCellCost(residual_);
}

}  // namespace ncslam
