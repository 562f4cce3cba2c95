#include "ncslam/core/se3.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ncslam {
namespace {

// Below this angle the closed forms are replaced by their Taylor series (they divide by theta).
constexpr double kSmallAngle = 1e-6;

}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& W) { return {W(2, 1), W(0, 2), W(1, 0)}; }

Eigen::Quaterniond SO3Exp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  if (theta < kSmallAngle) {
    const Eigen::Vector3d half = 0.5 * phi;
    return Eigen::Quaterniond(1.0, half.x(), half.y(), half.z()).normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(theta, phi / theta));
}

Eigen::Vector3d SO3Log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation, angle in [0, pi]
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < kSmallAngle) {
    // theta = 2 atan(s / w) ~= 2 s / w (1 - s^2 / (3 w^2)).
    return (2.0 / q.w()) * (1.0 - s * s / (3.0 * q.w() * q.w())) * v;
  }
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Eigen::Matrix3d SO3RightJacobian(const Eigen::Vector3d& phi) { return SO3LeftJacobian(-phi); }

Eigen::Matrix3d SO3RightJacobianInverse(const Eigen::Vector3d& phi) {
  return SO3LeftJacobianInverse(-phi);
}

Eigen::Matrix3d SO3LeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d SO3LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  const double coeff =
      1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * W + coeff * W * W;
}

double RotationGeodesicDistance(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const Eigen::Quaterniond q_ab = q_a.normalized().conjugate() * q_b.normalized();
  // 2 atan2(|v|, |w|) is exact to the last bit near 0, where 2 acos(|w|) loses half the digits.
  return 2.0 * std::atan2(q_ab.vec().norm(), std::abs(q_ab.w()));
}

SE3::SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q), t_(t) {
  const double n = q_.norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw std::invalid_argument("SE3: zero or non-finite quaternion");
  q_.coeffs() /= n;
}

SE3::SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : SE3(Eigen::Quaterniond(R), t) {}

SE3 SE3::Exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return SE3(SO3Exp(phi), SO3LeftJacobian(phi) * rho);
}

SE3 SE3::FromMatrix(const Eigen::Matrix4d& T, double tolerance) {
  if (!T.allFinite()) throw std::invalid_argument("transform has non-finite entries");
  const Eigen::RowVector4d last = T.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) {
    throw std::invalid_argument("last row of the transform is not [0 0 0 1]");
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orth_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth_error > tolerance) {
    throw std::invalid_argument(
        "rotation block is not orthonormal (max |R^T R - I| = " + std::to_string(orth_error) + ")");
  }
  if (R.determinant() < 0.0) {
    throw std::invalid_argument("rotation block has determinant -1 (a reflection)");
  }
  return SE3(R, T.topRightCorner<3, 1>());
}

SE3 SE3::FromXyzw(const Eigen::Vector4d& q_xyzw, const Eigen::Vector3d& t) {
  return SE3(Eigen::Quaterniond(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]), t);
}

Vector6d SE3::Log() const {
  const Eigen::Vector3d phi = SO3Log(q_);
  Vector6d xi;
  xi << SO3LeftJacobianInverse(phi) * t_, phi;
  return xi;
}

SE3 SE3::Inverse() const {
  const Eigen::Quaterniond q_inv = q_.conjugate();
  return SE3(q_inv, -(q_inv * t_));
}

SE3 SE3::operator*(const SE3& other) const { return SE3(q_ * other.q_, q_ * other.t_ + t_); }

Matrix6d SE3::Adjoint() const {
  const Eigen::Matrix3d R = RotationMatrix();
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = Hat(t_) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

Eigen::Matrix<double, 3, 6> SE3::ActJacobian(const Eigen::Vector3d& p) const {
  const Eigen::Matrix3d R = RotationMatrix();
  Eigen::Matrix<double, 3, 6> J;
  J << R, -R * Hat(p);
  return J;
}

Eigen::Matrix4d SE3::Matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = RotationMatrix();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

}  // namespace ncslam
