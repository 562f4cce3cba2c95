#include "ncslam/factors/normal_angle_factor.h"

#include <ceres/autodiff_cost_function.h>

#include <cmath>
#include <stdexcept>

#include "ncslam/factors/pose_ops.h"

namespace ncslam {
namespace {

// (lambda / pi) * theta * (a - b) / |a - b|; see the header.
template <typename T>
factors::Vec3<T> AngleResidual(const factors::Vec3<T>& a, const factors::Vec3<T>& b,
                               double lambda) {
  using std::atan2;
  using std::sqrt;
  const factors::Vec3<T> chord = a - b;
  const T d2 = chord.squaredNorm();
  T theta_over_d;
  if (d2 < T(kNormalAngleSmallChordSquared)) {
    theta_over_d = T(1) + d2 / T(24);  // theta = 2 asin(d / 2) = d + d^3 / 24 + ...
  } else {
    const T d = sqrt(d2);
    // |a + b| vanishes for antiparallel normals, where the angle has a cone-shaped kink; the
    // floor keeps its square root differentiable there.
    const T s2 = (a + b).squaredNorm();
    const T s = sqrt(s2 < T(kNormalAngleSmallChordSquared) ? T(kNormalAngleSmallChordSquared) : s2);
    theta_over_d = T(2) * atan2(d, s) / d;
  }
  return (T(lambda / M_PI) * theta_over_d) * chord;
}

struct NormalAngleCost {
  template <typename T>
  bool operator()(const T* q_i, const T* /*t_i*/, const T* q_j, const T* /*t_j*/,
                  T* residual) const {
    using factors::QuatMap;
    const factors::Vec3<T> a =
        factors::TransferDirection<T>(QuatMap<T>(q_i), QuatMap<T>(q_j), n_i.cast<T>());
    Eigen::Map<factors::Vec3<T>> r(residual);
    r = AngleResidual<T>(a, n_j.cast<T>(), lambda);
    return true;
  }
  Eigen::Vector3d n_i;
  Eigen::Vector3d n_j;
  double lambda;
};

Eigen::Vector3d Normalized(const Eigen::Vector3d& n, const char* name) {
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument(std::string("NormalAngleFactor: ") + name +
                                " must be a finite non-zero vector");
  }
  return n / norm;
}

}  // namespace

NormalAngleFactor::NormalAngleFactor(Key pose_i, Key pose_j, const Eigen::Vector3d& p_i,
                                     const Eigen::Vector3d& n_i, const Eigen::Vector3d& p_j,
                                     const Eigen::Vector3d& n_j, NoiseModel noise)
    : Factor({pose_i, pose_j}, RequireDim(std::move(noise), 3, "NormalAngleFactor")),
      n_i_(Normalized(n_i, "n_i")),
      n_j_(Normalized(n_j, "n_j")),
      lambda_((0.5 * (p_i + p_j)).norm()) {}

Eigen::Vector3d NormalAngleFactor::Residual(const SE3& T_i, const SE3& T_j,
                                            const Eigen::Vector3d& p_i, const Eigen::Vector3d& n_i,
                                            const Eigen::Vector3d& p_j,
                                            const Eigen::Vector3d& n_j) {
  const Eigen::Vector3d a = T_j.rotation() * (T_i.rotation().conjugate() * n_i.normalized());
  return AngleResidual<double>(a, n_j.normalized(), (0.5 * (p_i + p_j)).norm());
}

std::unique_ptr<ceres::CostFunction> NormalAngleFactor::CreateResidualCost() const {
  return std::make_unique<ceres::AutoDiffCostFunction<NormalAngleCost, 3, 4, 3, 4, 3>>(
      new NormalAngleCost{n_i_, n_j_, lambda_});
}

}  // namespace ncslam
