// The Ceres cost shared by the SDF factors (sdf_surface_factor.h, eq. 6; sdf_distance_factor.h,
// eq. 7): the field's trilinear signed distance at a camera-frame point carried into the object
// frame (the SRF), minus a label,
//
//   x_obj = T_cam_obj^-1 * p_cam = R^T (p_cam - t)       (T_cam_obj = (R, t), metres)
//   u     = x_obj / h - base                             (field_cell.h: CellCoordinates)
//   r     = sum_c w_c(u) s_c - label                     (1 residual, metres)
//
// over the parameter blocks (q_cam_obj x, y, z, w; t_cam_obj; s_0, ..., s_7), the corners in
// field_cell.h's order (corner c at base + CellCornerOffset(c)). label = 0 for a surface point.
//
// SdfCellResidual is the one source of r: a templated functor evaluated with double (the
// factors' Residual) and with Jets (MakeSdfCellAutoDiffCost, the reference the tests compare
// the analytic Jacobians against). MakeSdfCellCost evaluates the same functor and adds analytic
// Jacobians: r is linear in the corners (J_r_s_c = w_c(u)), and with g = (d r / d u) / h,
//
//   J_r_t = -(R g)^T
//   J_r_q = [ 2 (w g x d + (v.d) g + (g.v) d - 2 (g.d) v)^T ,  -2 g.(v x d) ]     (x, y, z | w)
//
// with d = p_cam - t and q = (v, w): the derivative, in ambient quaternion coordinates, of the
// rotation formula Eigen applies to q (exact also off the unit sphere, so it agrees with AutoDiff
// entry for entry; Ceres' RightQuaternionManifold maps it to the tangent space). Why analytic:
// the field's solves build these by the hundred thousand, and 1e5 evaluations with Jacobians took
// 10-11 ms analytic against 77-85 ms through AutoDiff (Release, the 2-core development machine).
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "ncslam/core/key.h"
#include "ncslam/factors/field_cell.h"
#include "ncslam/factors/pose_ops.h"

namespace ncslam::factors {

struct SdfCellResidual {
  Eigen::Vector3d p_cam = Eigen::Vector3d::Zero();  // metres, camera frame
  Eigen::Vector3i cell_base = Eigen::Vector3i::Zero();
  double voxel_size = 1.0;  // h, metres
  double label = 0.0;       // metres; subtracted from the interpolated SDF

  // u of T_cam_obj^-1 * p_cam in the factor's cell.
  template <class T>
  Vec3<T> CellPoint(const T* q_cam_obj, const T* t_cam_obj) const {
    const Vec3<T> d = p_cam.cast<T>() - Vec3Map<T>(t_cam_obj);
    const Vec3<T> x_obj = QuatMap<T>(q_cam_obj).conjugate() * d;
    return CellCoordinates(x_obj, voxel_size, cell_base);
  }
  // r at local coordinates u; s[c][0] is corner c's SDF value.
  template <class T, class CornerPointers>
  T Value(const Vec3<T>& u, const CornerPointers& s) const {
    return InterpolateScalar(u, s) - T(label);
  }
  // The blocks as Ceres' AutoDiff passes them.
  template <class T>
  bool operator()(const T* q, const T* t, const T* s0, const T* s1, const T* s2, const T* s3,
                  const T* s4, const T* s5, const T* s6, const T* s7, T* residual) const {
    const std::array<const T*, kCellCorners> s = {s0, s1, s2, s3, s4, s5, s6, s7};
    residual[0] = Value(CellPoint(q, t), s);
    return true;
  }
};

// r for a pose and the 8 corner values (what the factors' static Residual returns).
double SdfCellResidualValue(const SdfCellResidual& residual, const Eigen::Quaterniond& q_cam_obj,
                            const Eigen::Vector3d& t_cam_obj,
                            const std::array<double, kCellCorners>& corner_values);

// The analytic cost (SizedCostFunction<1, 4, 3, 1 x 8>), the one the factors hand Ceres.
std::unique_ptr<ceres::CostFunction> MakeSdfCellCost(const SdfCellResidual& residual);
// The same residual through ceres::AutoDiffCostFunction (tests and benchmarks).
std::unique_ptr<ceres::CostFunction> MakeSdfCellAutoDiffCost(const SdfCellResidual& residual);

// The factors' keys: the pose, then the 8 corners.
std::vector<Key> SdfCellKeys(Key pose, const std::array<Key, kCellCorners>& sdf_corners);

// Throws std::invalid_argument "<type_name>: ..." unless p_cam and the label are finite and
// the voxel size is positive and finite.
void ValidateSdfCellResidual(const SdfCellResidual& residual, const std::string& type_name);
// The residual of a point (label 0: on the surface), validated as above.
SdfCellResidual MakeSdfCellResidual(const Eigen::Vector3d& p_cam, const Eigen::Vector3i& cell_base,
                                    double voxel_size, double label, const std::string& type_name);

}  // namespace ncslam::factors
