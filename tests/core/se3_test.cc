#include "ncslam/core/se3.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/test_util.h"

namespace ncslam {
namespace {

constexpr double kTol = 1e-10;

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    Vector6d xi;
    for (int i = 0; i < 6; ++i) xi[i] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
    EXPECT_TRUE(SE3::Exp(xi).Log().isApprox(xi, 1e-9)) << xi.transpose();
  }
  // Tiny angles take the Taylor branch.
  Vector6d small;
  small << 0.1, -0.2, 0.3, 1e-9, -2e-9, 3e-9;
  EXPECT_TRUE(SE3::Exp(small).Log().isApprox(small, 1e-12));
}

TEST(SE3, ExpMatchesMatrixExponential) {
  // exp of the 4x4 twist matrix, by a long Taylor series, against the closed form.
  Vector6d xi;
  xi << 0.3, -0.1, 0.2, 0.4, -0.7, 0.2;
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = Hat(xi.tail<3>());
  X.topRightCorner<3, 1>() = xi.head<3>();
  Eigen::Matrix4d sum = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int n = 1; n < 30; ++n) {
    term = term * X / n;
    sum += term;
  }
  EXPECT_TRUE(SE3::Exp(xi).Matrix().isApprox(sum, 1e-12));
}

TEST(SE3, CompositionInverseAndAction) {
  std::mt19937 rng(2);
  const SE3 T_a_b = test::RandomPose(rng, 3.0, 5.0);
  const SE3 T_b_c = test::RandomPose(rng, 3.0, 5.0);
  const Eigen::Vector3d p_c(0.3, -1.0, 2.0);
  EXPECT_TRUE(((T_a_b * T_b_c) * p_c).isApprox(T_a_b * (T_b_c * p_c), kTol));
  EXPECT_TRUE((T_a_b * T_b_c).Matrix().isApprox(T_a_b.Matrix() * T_b_c.Matrix(), kTol));
  EXPECT_TRUE((T_a_b * T_a_b.Inverse()).Matrix().isApprox(Eigen::Matrix4d::Identity(), kTol));
  EXPECT_TRUE(T_a_b.Inverse().Matrix().isApprox(T_a_b.Matrix().inverse(), kTol));
}

TEST(SE3, MatrixAndQuaternionConversions) {
  std::mt19937 rng(3);
  const SE3 T = test::RandomPose(rng, 3.0, 5.0);
  const SE3 from_matrix = SE3::FromMatrix(T.Matrix());
  EXPECT_TRUE(from_matrix.Matrix().isApprox(T.Matrix(), kTol));
  const SE3 from_xyzw = SE3::FromXyzw(T.Xyzw(), T.translation());
  EXPECT_TRUE(from_xyzw.Matrix().isApprox(T.Matrix(), kTol));
  // (x, y, z, w) order: a 90 degree turn about z.
  const SE3 Rz =
      SE3::FromXyzw(Eigen::Vector4d(0, 0, std::sqrt(0.5), std::sqrt(0.5)), Eigen::Vector3d::Zero());
  EXPECT_TRUE((Rz * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), kTol));
}

TEST(SE3, FromMatrixRejectsNonRigid) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(0, 0) = 2.0;
  EXPECT_THROW(SE3::FromMatrix(T), std::invalid_argument);
  T = Eigen::Matrix4d::Identity();
  T(3, 0) = 0.5;
  EXPECT_THROW(SE3::FromMatrix(T), std::invalid_argument);
  T = Eigen::Matrix4d::Identity();
  T(0, 0) = -1.0;  // reflection
  EXPECT_THROW(SE3::FromMatrix(T), std::invalid_argument);
  T = Eigen::Matrix4d::Identity();
  T(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SE3::FromMatrix(T), std::invalid_argument);
}

TEST(SO3, GeodesicDistance) {
  const Eigen::Quaterniond q = SO3Exp(Eigen::Vector3d(0.0, 0.0, 0.25));
  EXPECT_NEAR(RotationGeodesicDistance(Eigen::Quaterniond::Identity(), q), 0.25, 1e-14);
  Eigen::Quaterniond minus_q = q;
  minus_q.coeffs() = -q.coeffs();
  EXPECT_NEAR(RotationGeodesicDistance(Eigen::Quaterniond::Identity(), minus_q), 0.25, 1e-14);
  EXPECT_NEAR(RotationGeodesicDistance(q, q), 0.0, 1e-15);
  const Eigen::Quaterniond half_turn = SO3Exp(Eigen::Vector3d(M_PI, 0.0, 0.0));
  EXPECT_NEAR(RotationGeodesicDistance(Eigen::Quaterniond::Identity(), half_turn), M_PI, 1e-12);
  // Near zero the atan2 form keeps full precision.
  const Eigen::Quaterniond tiny = SO3Exp(Eigen::Vector3d(1e-9, 0.0, 0.0));
  EXPECT_NEAR(RotationGeodesicDistance(Eigen::Quaterniond::Identity(), tiny), 1e-9, 1e-18);
}

// Numeric derivative of f at x along each coordinate (central differences).
template <int N, class F>
Eigen::Matrix<double, Eigen::Dynamic, N> NumericJacobian(F f, double h = 1e-6) {
  const auto f0 = f(Eigen::Matrix<double, N, 1>::Zero());
  Eigen::Matrix<double, Eigen::Dynamic, N> J(f0.size(), N);
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
    d[i] = h;
    J.col(i) = (f(d) - f(-d)) / (2 * h);
  }
  return J;
}

TEST(SO3, RightAndLeftJacobiansMatchNumeric) {
  for (const Eigen::Vector3d& phi :
       {Eigen::Vector3d(0.3, -0.5, 0.9), Eigen::Vector3d(1e-8, 0.0, 2e-8),
        Eigen::Vector3d(2.5, 0.4, -0.3)}) {
    // Log(Exp(phi)^-1 Exp(phi + d)) ~= Jr d ; Log(Exp(phi + d) Exp(phi)^-1) ~= Jl d
    const auto Jr = NumericJacobian<3>([&](const Eigen::Vector3d& d) -> Eigen::VectorXd {
      return SO3Log(SO3Exp(phi).conjugate() * SO3Exp(phi + d));
    });
    const auto Jl = NumericJacobian<3>([&](const Eigen::Vector3d& d) -> Eigen::VectorXd {
      return SO3Log(SO3Exp(phi + d) * SO3Exp(phi).conjugate());
    });
    EXPECT_TRUE(SO3RightJacobian(phi).isApprox(Jr, 1e-7)) << phi.transpose();
    EXPECT_TRUE(SO3LeftJacobian(phi).isApprox(Jl, 1e-7)) << phi.transpose();
    EXPECT_TRUE((SO3RightJacobian(phi) * SO3RightJacobianInverse(phi))
                    .isApprox(Eigen::Matrix3d::Identity(), 1e-10));
    EXPECT_TRUE((SO3LeftJacobian(phi) * SO3LeftJacobianInverse(phi))
                    .isApprox(Eigen::Matrix3d::Identity(), 1e-10));
  }
}

TEST(SE3, ActJacobianAndAdjointMatchNumeric) {
  std::mt19937 rng(4);
  const SE3 T = test::RandomPose(rng, 2.0, 3.0);
  const Eigen::Vector3d p(0.4, -0.2, 1.5);
  const auto J =
      NumericJacobian<6>([&](const Vector6d& d) -> Eigen::VectorXd { return T.Plus(d) * p; });
  EXPECT_TRUE(T.ActJacobian(p).isApprox(J, 1e-7));
  // T Exp(d) = Exp(Ad d) T.
  const auto A = NumericJacobian<6>(
      [&](const Vector6d& d) -> Eigen::VectorXd { return (T.Plus(d) * T.Inverse()).Log(); });
  EXPECT_TRUE(T.Adjoint().isApprox(A, 1e-7));
}

TEST(SE3, PlusMinusInverse) {
  std::mt19937 rng(5);
  const SE3 T_a = test::RandomPose(rng, 2.0, 3.0);
  const SE3 T_b = test::RandomPose(rng, 2.0, 3.0);
  const Vector6d d = T_b.Minus(T_a);
  EXPECT_TRUE(T_a.Plus(d).Matrix().isApprox(T_b.Matrix(), 1e-9));
}

}  // namespace
}  // namespace ncslam
