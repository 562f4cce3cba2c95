#include "ncslam/factors/point_to_plane_factor.h"

#include <ceres/autodiff_cost_function.h>

#include <stdexcept>

#include "ncslam/factors/pose_ops.h"

namespace ncslam {
namespace {

struct PointToPlaneCost {
  template <typename T>
  bool operator()(const T* q_i, const T* t_i, const T* q_j, const T* t_j, T* residual) const {
    using factors::QuatMap;
    using factors::Vec3;
    using factors::Vec3Map;
    const Vec3<T> p_j_pred = factors::TransferPoint<T>(
        QuatMap<T>(q_i), Vec3Map<T>(t_i), QuatMap<T>(q_j), Vec3Map<T>(t_j), p_i.cast<T>());
    residual[0] = n_j.cast<T>().dot(p_j_pred - p_j.cast<T>());
    return true;
  }
  Eigen::Vector3d p_i;
  Eigen::Vector3d p_j;
  Eigen::Vector3d n_j;
};

}  // namespace

PointToPlaneFactor::PointToPlaneFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i,
                                       const Eigen::Vector3d& p_j, const Eigen::Vector3d& n_j,
                                       NoiseModel noise)
    : Factor({pose_i, pose_j}, RequireDim(std::move(noise), 1, "PointToPlaneFactor")),
      p_i_(p_i),
      p_j_(p_j),
      n_j_(n_j) {
  if (!p_i.allFinite() || !p_j.allFinite() || !n_j.allFinite()) {
    throw std::invalid_argument("PointToPlaneFactor: non-finite point or normal");
  }
  if (n_j.norm() < 1e-9) throw std::invalid_argument("PointToPlaneFactor: zero normal");
  n_j_.normalize();
}

double PointToPlaneFactor::Residual(const SE3& T_i, const SE3& T_j, const Eigen::Vector3d& p_i,
                                    const Eigen::Vector3d& p_j, const Eigen::Vector3d& n_j) {
  return n_j.dot(T_j * (T_i.Inverse() * p_i) - p_j);
}

std::unique_ptr<ceres::CostFunction> PointToPlaneFactor::CreateResidualCost() const {
  return std::make_unique<ceres::AutoDiffCostFunction<PointToPlaneCost, 1, 4, 3, 4, 3>>(
      new PointToPlaneCost{p_i_, p_j_, n_j_});
}

}  // namespace ncslam
