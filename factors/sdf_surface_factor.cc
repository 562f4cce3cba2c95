#include "ncslam/factors/sdf_surface_factor.h"

namespace ncslam {
namespace {

constexpr const char* kTypeName = "SdfSurfaceFactor";

factors::SdfCellResidual Validated(const Eigen::Vector3i& cell_base, double voxel_size,
                                   const Eigen::Vector3d& p_cam) {
  return factors::MakeSdfCellResidual(p_cam, cell_base, voxel_size, 0.0, kTypeName);
}

}  // namespace

std::array<Key, factors::kCellCorners> SdfCornerKeys(const Eigen::Vector3i& cell_base) {
  std::array<Key, factors::kCellCorners> keys;
  for (int c = 0; c < factors::kCellCorners; ++c) {
    const Eigen::Vector3i v = cell_base + factors::CellCornerOffset(c);
    keys[c] = VoxelKey(kSdfKey, v.x(), v.y(), v.z());
  }
  return keys;
}

SdfSurfaceFactor::SdfSurfaceFactor(Key pose,
                                   const std::array<Key, factors::kCellCorners>& sdf_corners,
                                   const Eigen::Vector3i& cell_base, double voxel_size,
                                   const Eigen::Vector3d& p_cam, NoiseModel noise)
    : Factor(factors::SdfCellKeys(pose, sdf_corners), RequireDim(std::move(noise), 1, kTypeName)),
      residual_(Validated(cell_base, voxel_size, p_cam)) {}

double SdfSurfaceFactor::Residual(const SE3& T_cam_obj,
                                  const std::array<double, factors::kCellCorners>& corner_values,
                                  const Eigen::Vector3i& cell_base, double voxel_size,
                                  const Eigen::Vector3d& p_cam) {
  return factors::SdfCellResidualValue(Validated(cell_base, voxel_size, p_cam),
                                       T_cam_obj.rotation(), T_cam_obj.translation(),
                                       corner_values);
}

std::unique_ptr<ceres::CostFunction> SdfSurfaceFactor::CreateResidualCost() const {
  return factors::MakeSdfCellCost(residual_);
}

}  // namespace ncslam
