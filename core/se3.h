// SE(3) and SO(3) on Eigen, in the vocabulary of Sophus/manif: Exp, Log, Hat, Vee, Inverse,
// Adjoint, and right-multiplied increments Plus(T, d) = T * Exp(d), Minus(T_a, T_b) =
// Log(T_b^-1 * T_a).
//
// Tangent vectors of SE(3) are ordered [rho; phi]: rho (3, translational part, metres) first,
// phi (3, rotation vector, radians) second. Jacobians are named J_out_in.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ncslam {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The skew-symmetric matrix of w, so that Hat(w) * v = w x v.
Eigen::Matrix3d Hat(const Eigen::Vector3d& w);
Eigen::Vector3d Vee(const Eigen::Matrix3d& W);

// SO(3) exponential and logarithm (rotation vector <-> unit quaternion). Log returns a vector
// of norm in [0, pi].
Eigen::Quaterniond SO3Exp(const Eigen::Vector3d& phi);
Eigen::Vector3d SO3Log(const Eigen::Quaterniond& q);

// Right and left Jacobians of SO(3) and their inverses:
// Exp(phi + d) ~= Exp(phi) * Exp(Jr(phi) d) ~= Exp(Jl(phi) d) * Exp(phi).
Eigen::Matrix3d SO3RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3RightJacobianInverse(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3LeftJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3LeftJacobianInverse(const Eigen::Vector3d& phi);

// Geodesic distance between two rotations, in radians, in [0, pi]; q and -q are the same
// rotation. Numerically stable near 0 (uses atan2, not acos).
double RotationGeodesicDistance(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b);

// A rigid transform T_a_b: p_a = T_a_b * p_b. The rotation is kept as a unit quaternion.
class SE3 {
 public:
  SE3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
  // q is normalised; it must not be zero.
  SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);
  SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

  static SE3 Identity() { return SE3(); }
  static SE3 Exp(const Vector6d& xi);
  // From a 4x4 homogeneous matrix. Throws std::invalid_argument when the matrix is not a rigid
  // transform within `tolerance` (non-finite entries, last row not [0 0 0 1], rotation block not
  // orthonormal with determinant +1). The rotation is re-orthonormalised.
  static SE3 FromMatrix(const Eigen::Matrix4d& T, double tolerance = 1e-4);
  // From a quaternion stored (x, y, z, w), the storage order used everywhere in ncslam.
  static SE3 FromXyzw(const Eigen::Vector4d& q_xyzw, const Eigen::Vector3d& t);

  Vector6d Log() const;
  SE3 Inverse() const;
  SE3 operator*(const SE3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

  // Right-multiplied increment: this * Exp(delta); and its inverse, Log(other^-1 * this).
  SE3 Plus(const Vector6d& delta) const { return *this * Exp(delta); }
  Vector6d Minus(const SE3& other) const { return (other.Inverse() * *this).Log(); }

  // Adjoint: T * Exp(d) = Exp(Adjoint() * d) * T.
  Matrix6d Adjoint() const;
  // J_p_T: derivative of (T * Exp(d)) * p with respect to d at d = 0: [R, -R Hat(p)].
  Eigen::Matrix<double, 3, 6> ActJacobian(const Eigen::Vector3d& p) const;

  Eigen::Matrix4d Matrix() const;
  Eigen::Matrix3d RotationMatrix() const { return q_.toRotationMatrix(); }
  Eigen::Vector4d Xyzw() const { return q_.coeffs(); }  // Eigen stores (x, y, z, w)
  const Eigen::Quaterniond& rotation() const { return q_; }
  const Eigen::Vector3d& translation() const { return t_; }

 private:
  Eigen::Quaterniond q_;
  Eigen::Vector3d t_;
};

}  // namespace ncslam
