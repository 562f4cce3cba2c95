#include "ncslam/core/right_quaternion_manifold.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "ncslam/core/se3.h"

namespace ncslam {
namespace {

Eigen::Quaterniond Load(const double* xyzw) {
  return Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
}

}  // namespace

bool RightQuaternionManifold::Plus(const double* x, const double* delta,
                                   double* x_plus_delta) const {
  const Eigen::Quaterniond q =
      (Load(x) * SO3Exp(Eigen::Vector3d(delta[0], delta[1], delta[2]))).normalized();
  Eigen::Map<Eigen::Vector4d> out(x_plus_delta);
  out = q.coeffs();
  return true;
}

bool RightQuaternionManifold::PlusJacobian(const double* x, double* jacobian) const {
  // q * [d / 2, 1] to first order: vec += (w I + Hat(v)) d / 2, w += -v . d / 2.
  const Eigen::Vector3d v(x[0], x[1], x[2]);
  const double w = x[3];
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian);
  J.topRows<3>() = 0.5 * (w * Eigen::Matrix3d::Identity() + Hat(v));
  J.row(3) = -0.5 * v.transpose();
  return true;
}

bool RightQuaternionManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  // Unlike SO3Log, the sign of the quaternion is kept (angles up to 2 pi), so that
  // Plus(x, Minus(y, x)) reproduces y itself and not -y, as Ceres' manifold contract requires.
  const Eigen::Quaterniond d = (Load(x).conjugate() * Load(y)).normalized();
  const double s = d.vec().norm();
  Eigen::Map<Eigen::Vector3d> out(y_minus_x);
  if (s < 1e-12) {
    out = (2.0 / d.w()) * d.vec();
  } else {
    out = (2.0 * std::atan2(s, d.w()) / s) * d.vec();
  }
  return true;
}

bool RightQuaternionManifold::MinusJacobian(const double* x, double* jacobian) const {
  // 2 vec(x^-1 * y) to first order in y around x.
  const Eigen::Vector3d v(x[0], x[1], x[2]);
  const double w = x[3];
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian);
  J.leftCols<3>() = 2.0 * (w * Eigen::Matrix3d::Identity() - Hat(v));
  J.col(3) = -2.0 * v;
  return true;
}

}  // namespace ncslam
