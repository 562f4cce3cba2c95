// Templated pose operations on raw parameter blocks (quaternion x, y, z, w and translation),
// shared by the factors' Ceres cost functors so that AutoDiff can differentiate them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ncslam::factors {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using QuatMap = Eigen::Map<const Eigen::Quaternion<T>>;
template <typename T>
using Vec3Map = Eigen::Map<const Vec3<T>>;

// T_j * T_i^-1 * p_i: a point seen in frame i, expressed in frame j (both poses T_cam_obj).
template <typename T>
Vec3<T> TransferPoint(const Eigen::Quaternion<T>& q_i, const Vec3<T>& t_i,
                      const Eigen::Quaternion<T>& q_j, const Vec3<T>& t_j, const Vec3<T>& p_i) {
  const Vec3<T> p_obj = q_i.conjugate() * (p_i - t_i);
  return q_j * p_obj + t_j;
}

// R_j * R_i^-1 * n_i: a direction seen in frame i, expressed in frame j.
template <typename T>
Vec3<T> TransferDirection(const Eigen::Quaternion<T>& q_i, const Eigen::Quaternion<T>& q_j,
                          const Vec3<T>& n_i) {
  return q_j * (q_i.conjugate() * n_i);
}

}  // namespace ncslam::factors
