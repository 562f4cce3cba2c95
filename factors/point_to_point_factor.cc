#include "ncslam/factors/point_to_point_factor.h"

#include <ceres/autodiff_cost_function.h>

#include "ncslam/factors/pose_ops.h"

namespace ncslam {
namespace {

struct PointToPointCost {
  template <typename T>
  bool operator()(const T* q_i, const T* t_i, const T* q_j, const T* t_j, T* residual) const {
    using factors::QuatMap;
    using factors::Vec3;
    using factors::Vec3Map;
    const Vec3<T> p_j_pred = factors::TransferPoint<T>(
        QuatMap<T>(q_i), Vec3Map<T>(t_i), QuatMap<T>(q_j), Vec3Map<T>(t_j), p_i.cast<T>());
    Eigen::Map<Vec3<T>> r(residual);
    r = p_j_pred - p_j.cast<T>();
    return true;
  }
  Eigen::Vector3d p_i;
  Eigen::Vector3d p_j;
};

}  // namespace

PointToPointFactor::PointToPointFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i,
                                       const Eigen::Vector3d& p_j, NoiseModel noise)
    : Factor({pose_i, pose_j}, RequireDim(std::move(noise), 3, "PointToPointFactor")),
      p_i_(p_i),
      p_j_(p_j) {}

Eigen::Vector3d PointToPointFactor::Residual(const SE3& T_i, const SE3& T_j,
                                             const Eigen::Vector3d& p_i,
                                             const Eigen::Vector3d& p_j) {
  return T_j * (T_i.Inverse() * p_i) - p_j;
}

std::unique_ptr<ceres::CostFunction> PointToPointFactor::CreateResidualCost() const {
  return std::make_unique<ceres::AutoDiffCostFunction<PointToPointCost, 3, 4, 3, 4, 3>>(
      new PointToPointCost{p_i_, p_j_});
}

}  // namespace ncslam
