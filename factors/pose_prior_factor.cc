#include "ncslam/factors/pose_prior_factor.h"

#include <ceres/autodiff_cost_function.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "ncslam/factors/pose_ops.h"

namespace ncslam {
namespace {

template <typename T>
Eigen::Matrix<T, 6, 1> PriorResidual(const Eigen::Quaternion<T>& q, const factors::Vec3<T>& t,
                                     const Eigen::Quaterniond& q_prior,
                                     const Eigen::Vector3d& t_prior) {
  const Eigen::Quaternion<T> q_prior_inv = q_prior.conjugate().cast<T>();
  Eigen::Quaternion<T> dq = q_prior_inv * q;
  if (dq.w() < T(0)) dq.coeffs() = -dq.coeffs();  // q and -q are the same rotation
  const factors::Vec3<T> dt = q_prior_inv * (t - t_prior.cast<T>());
  Eigen::Matrix<T, 6, 1> e;
  e << dt, T(2) * dq.vec();
  return e;
}

struct PosePriorCost {
  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = PriorResidual<T>(factors::QuatMap<T>(q), factors::Vec3Map<T>(t), q_prior, t_prior);
    return true;
  }
  Eigen::Quaterniond q_prior;
  Eigen::Vector3d t_prior;
};

}  // namespace

NoiseModel PosePriorFactor::SigmaNoise(double sigma_translation, double sigma_rotation) {
  if (!(sigma_translation > 0.0) || !std::isfinite(sigma_translation) || !(sigma_rotation > 0.0) ||
      !std::isfinite(sigma_rotation)) {
    throw std::invalid_argument("PosePriorFactor: sigma_translation " +
                                std::to_string(sigma_translation) + " and sigma_rotation " +
                                std::to_string(sigma_rotation) + " must be positive and finite");
  }
  Vector6d sigmas;
  sigmas << Eigen::Vector3d::Constant(sigma_translation), Eigen::Vector3d::Constant(sigma_rotation);
  return NoiseModel::Diagonal(sigmas);
}

PosePriorFactor::PosePriorFactor(Key pose, const SE3& T_prior, NoiseModel noise)
    : Factor({pose}, RequireDim(std::move(noise), 6, "PosePriorFactor")), T_prior_(T_prior) {}

PosePriorFactor::PosePriorFactor(Key pose, const SE3& T_prior, double sigma_translation,
                                 double sigma_rotation)
    : PosePriorFactor(pose, T_prior, SigmaNoise(sigma_translation, sigma_rotation)) {}

Vector6d PosePriorFactor::Residual(const SE3& T, const SE3& T_prior) {
  return PriorResidual<double>(T.rotation(), T.translation(), T_prior.rotation(),
                               T_prior.translation());
}

std::unique_ptr<ceres::CostFunction> PosePriorFactor::CreateResidualCost() const {
  return std::make_unique<ceres::AutoDiffCostFunction<PosePriorCost, 6, 4, 3>>(
      new PosePriorCost{T_prior_.rotation(), T_prior_.translation()});
}

}  // namespace ncslam
