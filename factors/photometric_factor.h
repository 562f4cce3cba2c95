// Photometric factor (paper eq. 8, the colour of an observed surface point; explicit-grid
// version): an observed pixel of keyframe k, colour I (RGB, linear in [0, 1]) and back-projected
// point p_cam (camera frame, metres, from the depth), against the appearance stored at the
// vertices of the reconstruction's grid (factors/field_cell.h).
//
//   x_obj = T_cam_obj^-1 * p_cam                      the point in the object frame (the SRF)
//   u     = x_obj / h - base                          local coordinates in the cell
//   v     = R_cam_obj^T * p_cam / |p_cam|             viewing direction (camera to point), obj
//   A     = sum_c w_c(u) A_c = (a, b)                 appearance, 6-vector: albedo a (RGB) and
//                                                     b, first-order spherical harmonics
//   C     = g * (a + (b . v) [1, 1, 1]) + o           predicted colour; (g, o) the keyframe's
//                                                     exposure (gain, bias)
//   r     = C - I                                     3 residuals, colour units
//
// The degree-1 SH basis of a direction is proportional to its components, so the view term is
// b . v, shared by the three channels (a white specular/shading lobe); its constant is absorbed
// in b. The pose enters through x (which weights the cell's corners get) and v, so the factor
// refines poses from the image's colour as well as the field's appearance and the exposure.
// Like every field factor the cell is fixed at construction; a point that a pose change moves
// out of it is extrapolated linearly (field_cell.h).
//
// Noise model: 3-D on r, e.g. NoiseModel::Isotropic(3, sigma_colour).Robust(Huber(...)).
// Keys: the pose (PoseVariable, T_cam_obj of the keyframe), its exposure (VectorVariable of 2,
// MakeKey(kExposureKey, frame)), then the 8 corners' appearance (VectorVariables of
// kAppearanceSize, VoxelKey(kColourKey, base + CellCornerOffset(c)), ColourCornerKeys) in
// field_cell.h corner order.
//
// Ceres cost: analytic Jacobians (chain rule through the trilinear weights and the quaternion
// rotation), the residual itself from the templated PhotometricResidual below, which
// CreateAutoDiffResidualCost also differentiates with AutoDiff as the reference (tests). Evaluate
// with all Jacobians, measured (1e5 calls, -O3, one core): 0.2-0.4 us analytic (+0.1-0.2 us
// whitened by a non-unit noise model), 14-17 us AutoDiff (57-dimensional jets), hence the analytic
// cost.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"
#include "ncslam/factors/field_cell.h"
#include "ncslam/factors/pose_factor.h"

namespace ncslam {

// The 8 VoxelKey(kColourKey, base + CellCornerOffset(c)), in corner order.
std::array<Key, factors::kCellCorners> ColourCornerKeys(const Eigen::Vector3i& cell_base);

// The residual r above over raw blocks (quaternion x, y, z, w; translation; exposure g, o; the
// 8 corners' appearance), for double and Ceres jets.
struct PhotometricResidual {
  template <class T>
  bool operator()(const T* q_cam_obj, const T* t_cam_obj, const T* exposure,
                  const T* const* corners, T* residual) const {
    using Vector3 = Eigen::Matrix<T, 3, 1>;
    using Vector6 = Eigen::Matrix<T, 6, 1>;
    const PoseT<T> T_cam_obj = PoseT<T>::FromBlocks(q_cam_obj, t_cam_obj);
    const Eigen::Quaternion<T> q_obj_cam = T_cam_obj.rotation().conjugate();
    const Vector3 x_obj = q_obj_cam * (p_cam.cast<T>() - T_cam_obj.translation());
    const Vector3 v_obj = q_obj_cam * Vector3(ray_cam.cast<T>());
    const std::array<T, factors::kCellCorners> w =
        factors::TrilinearWeights(factors::CellCoordinates(x_obj, voxel_size, cell_base));
    Vector6 A = Vector6::Zero();
    for (int c = 0; c < factors::kCellCorners; ++c) {
      A += w[c] * Eigen::Map<const Vector6>(corners[c]);
    }
    const T view_term = A.template tail<3>().dot(v_obj);
    for (int ch = 0; ch < 3; ++ch) {
      residual[ch] = exposure[0] * (A[ch] + view_term) + exposure[1] - T(observed_rgb[ch]);
    }
    return true;
  }
  // The same with Ceres' AutoDiff signature: 11 blocks, then the residual.
  template <class T>
  bool operator()(const T* q, const T* t, const T* exposure, const T* c0, const T* c1, const T* c2,
                  const T* c3, const T* c4, const T* c5, const T* c6, const T* c7,
                  T* residual) const {
    const T* const corners[factors::kCellCorners] = {c0, c1, c2, c3, c4, c5, c6, c7};
    return (*this)(q, t, exposure, corners, residual);
  }

  Eigen::Vector3d p_cam;
  Eigen::Vector3d ray_cam;  // p_cam / |p_cam|
  Eigen::Vector3d observed_rgb;
  Eigen::Vector3i cell_base;
  double voxel_size = 0.0;
};

class PhotometricFactor : public Factor {
 public:
  static constexpr int kAppearanceSize = 6;  // albedo RGB, then 3 SH coefficients
  static constexpr int kExposureSize = 2;    // gain, bias
  using Appearance = Eigen::Matrix<double, kAppearanceSize, 1>;

  // Throws std::invalid_argument for a voxel size that is not positive and finite, a non-finite
  // or zero p_cam, a non-finite colour, or a noise model that is not 3-D.
  PhotometricFactor(Key pose, Key exposure,
                    const std::array<Key, factors::kCellCorners>& colour_corners,
                    const Eigen::Vector3i& cell_base, double voxel_size,
                    const Eigen::Vector3d& p_cam, const Eigen::Vector3d& observed_rgb,
                    NoiseModel noise);

  // The unwhitened residual r above at plain values (exposure = (g, o)); validates like the
  // constructor.
  static Eigen::Vector3d Residual(const SE3& T_cam_obj, const Eigen::Vector2d& exposure,
                                  const std::array<Appearance, factors::kCellCorners>& corners,
                                  const Eigen::Vector3i& cell_base, double voxel_size,
                                  const Eigen::Vector3d& p_cam,
                                  const Eigen::Vector3d& observed_rgb);

  std::string TypeName() const override { return "Photometric"; }
  int ResidualSize() const override { return 3; }

  // The unwhitened residual differentiated by AutoDiff: the reference for the analytic cost
  // (tests, benchmarks).
  std::unique_ptr<ceres::CostFunction> CreateAutoDiffResidualCost() const;

  const PhotometricResidual& residual() const { return residual_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  PhotometricResidual residual_;
};

}  // namespace ncslam
