// The rotation manifold used for every pose in ncslam: a unit quaternion stored (x, y, z, w),
// with right-multiplied increments in the Lie algebra (docs/ARCHITECTURE.md section 5):
//
//   Plus(q, d)  = q * Exp(d)         d: rotation vector in the body frame, radians
//   Minus(y, x) = Log(x^-1 * y)     (sign of the quaternion kept: angles up to 2 pi)
//
// ceres::EigenQuaternionManifold stores the same (x, y, z, w) but left-multiplies, with a
// half-angle tangent; hand-written here so that increments, analytic Jacobians and covariances
// all live in the body frame like the SE(3) helpers of core/se3.h.
#pragma once

#include <ceres/manifold.h>

namespace ncslam {

class RightQuaternionManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  // d Plus(x, d) / d d at d = 0, 4x3 row-major.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  // d Minus(y, x) / d y at y = x, 3x4 row-major.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace ncslam
