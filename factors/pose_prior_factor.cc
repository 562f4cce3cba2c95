#include "ncslam/factors/pose_prior_factor.h"

#include <ceres/autodiff_cost_function.h>

#include <stdexcept>

#include "ncslam/factors/pose_ops.h"

namespace ncslam {
namespace {

template <typename T>
Eigen::Matrix<T, 6, 1> PriorResidual(const Eigen::Quaternion<T>& q, const factors::Vec3<T>& t,
                                     const Eigen::Quaterniond& q_prior,
                                     const Eigen::Vector3d& t_prior, const Matrix6d& S) {
  const Eigen::Quaternion<T> q_prior_inv = q_prior.conjugate().cast<T>();
  Eigen::Quaternion<T> dq = q_prior_inv * q;
  if (dq.w() < T(0)) dq.coeffs() = -dq.coeffs();  // q and -q are the same rotation
  const factors::Vec3<T> dt = q_prior_inv * (t - t_prior.cast<T>());
  Eigen::Matrix<T, 6, 1> e;
  e << dt, T(2) * dq.vec();
  return S.cast<T>() * e;
}

struct PosePriorCost {
  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = PriorResidual<T>(factors::QuatMap<T>(q), factors::Vec3Map<T>(t), q_prior, t_prior,
                         sqrt_information);
    return true;
  }
  Eigen::Quaterniond q_prior;
  Eigen::Vector3d t_prior;
  Matrix6d sqrt_information;
};

Matrix6d DiagonalSqrtInformation(double sigma_translation, double sigma_rotation) {
  if (!(sigma_translation > 0.0) || !(sigma_rotation > 0.0)) {
    throw std::invalid_argument("PosePriorFactor: sigmas must be positive");
  }
  Vector6d d;
  d << Eigen::Vector3d::Constant(1.0 / sigma_translation),
      Eigen::Vector3d::Constant(1.0 / sigma_rotation);
  return d.asDiagonal();
}

}  // namespace

PosePriorFactor::PosePriorFactor(Key pose, const SE3& T_prior, double sigma_translation,
                                 double sigma_rotation, RobustKernel kernel)
    : PosePriorFactor(pose, T_prior, DiagonalSqrtInformation(sigma_translation, sigma_rotation),
                      kernel) {}

PosePriorFactor::PosePriorFactor(Key pose, const SE3& T_prior, const Matrix6d& sqrt_information,
                                 RobustKernel kernel)
    : Factor({pose}, kernel), T_prior_(T_prior), sqrt_information_(sqrt_information) {
  if (!sqrt_information_.allFinite()) {
    throw std::invalid_argument("PosePriorFactor: sqrt information has non-finite entries");
  }
}

Vector6d PosePriorFactor::Residual(const SE3& T, const SE3& T_prior,
                                   const Matrix6d& sqrt_information) {
  return PriorResidual<double>(T.rotation(), T.translation(), T_prior.rotation(),
                               T_prior.translation(), sqrt_information);
}

std::unique_ptr<ceres::CostFunction> PosePriorFactor::CreateCost() const {
  return std::make_unique<ceres::AutoDiffCostFunction<PosePriorCost, 6, 4, 3>>(
      new PosePriorCost{T_prior_.rotation(), T_prior_.translation(), sqrt_information_});
}

}  // namespace ncslam
