// One cell of the reconstruction's grid, for the field factors (factors/sdf_*_factor.h,
// photometric_factor.h): trilinear interpolation of values stored at grid vertices.
//
// The grid is axis-aligned in the object frame (the SRF), vertex (i, j, k) at h * (i, j, k)
// metres, h the voxel size. A point x_obj lies in the cell whose base vertex is floor(x / h);
// the cell's 8 corners are base + (dx, dy, dz), dx, dy, dz in {0, 1}, numbered
// dx + 2 dy + 4 dz (so corner 0 is the base and corner 7 the opposite vertex). With local
// coordinates u = x / h - base (in [0, 1]^3 inside the cell) the interpolated value is
//
//   f(x) = sum_c w_c(u) v_c,   w_c = prod_a (d_a ? u_a : 1 - u_a)
//
// A factor fixes its cell when it is built (the field's rounds rebuild their factors, so points
// re-associate with cells); if a pose change moves x out of the cell during a solve, the same
// formula extrapolates linearly, which keeps the residual smooth. Templated so that Ceres'
// AutoDiff can differentiate it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace ncslam::factors {

inline constexpr int kCellCorners = 8;

// The corner's offset (dx, dy, dz) from the base vertex.
inline Eigen::Vector3i CellCornerOffset(int corner) {
  return {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
}

// The base vertex of the cell that holds x (metres, object frame) for voxel size h.
inline Eigen::Vector3i CellOf(const Eigen::Vector3d& x_obj, double voxel_size) {
  return {static_cast<int>(std::floor(x_obj.x() / voxel_size)),
          static_cast<int>(std::floor(x_obj.y() / voxel_size)),
          static_cast<int>(std::floor(x_obj.z() / voxel_size))};
}

// Local coordinates u = x / h - base.
template <class T>
Eigen::Matrix<T, 3, 1> CellCoordinates(const Eigen::Matrix<T, 3, 1>& x_obj, double voxel_size,
                                       const Eigen::Vector3i& base) {
  return x_obj / T(voxel_size) - base.cast<double>().cast<T>();
}

// The 8 trilinear weights at local coordinates u (they sum to 1).
template <class T>
std::array<T, kCellCorners> TrilinearWeights(const Eigen::Matrix<T, 3, 1>& u) {
  std::array<T, kCellCorners> w;
  for (int c = 0; c < kCellCorners; ++c) {
    const T wx = (c & 1) ? u.x() : T(1) - u.x();
    const T wy = ((c >> 1) & 1) ? u.y() : T(1) - u.y();
    const T wz = ((c >> 2) & 1) ? u.z() : T(1) - u.z();
    w[c] = wx * wy * wz;
  }
  return w;
}

// sum_c w_c(u) v_c for scalar corner values v[c][0] (e.g. Ceres' parameter block pointers).
template <class T, class CornerPointers>
T InterpolateScalar(const Eigen::Matrix<T, 3, 1>& u, const CornerPointers& v) {
  const std::array<T, kCellCorners> w = TrilinearWeights(u);
  T value(0);
  for (int c = 0; c < kCellCorners; ++c) value += w[c] * v[c][0];
  return value;
}

}  // namespace ncslam::factors
