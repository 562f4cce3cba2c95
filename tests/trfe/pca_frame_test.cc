#include "ncslam/frontends/trfe/pca_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "tests/trfe/trfe_test_util.h"

namespace ncslam::trfe {
namespace {

// Spreads 3 : 1 : 0.3 along local x, y, z: well separated eigenvalues, so 4000 points recover
// the axes to a fraction of a degree.
const Eigen::Vector3d kSigma(3.0, 1.0, 0.3);
constexpr double kAxisTolerance = 0.03;  // radians

double ThirdMoment(const CloudMatrix6f& cloud, const Eigen::Vector3d& axis) {
  const Eigen::MatrixXd p = cloud.leftCols<3>().cast<double>();
  const Eigen::MatrixXd centred = p.rowwise() - p.colwise().mean();
  return (centred * axis).array().cube().sum();
}

TEST(PrincipalAxes, RecoversTheAxesOfARotatedAnisotropicCloud) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    const CloudMatrix6f cloud = test::SkewedCloud(4000, kSigma, R, rng);
    const Eigen::Matrix3d axes = PrincipalAxes(cloud);
    test::ExpectProperRotation(axes, 1e-9);
    // Largest spread first, each of the first two towards its positive skewness, which the
    // cloud has along R's x and y: the axes are R itself.
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(test::Angle(axes.col(i), R.col(i)), kAxisTolerance) << "axis " << i;
    }
    EXPECT_GT(ThirdMoment(cloud, axes.col(0)), 0.0);
    EXPECT_GT(ThirdMoment(cloud, axes.col(1)), 0.0);
  }
}

TEST(PrincipalAxes, TheSignFollowsTheSkewness) {
  std::mt19937 rng(2);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  // The same cloud turned half a turn about its own z: the skewness along R's x and y is now
  // negative, so both axes flip and z (their cross product) stays.
  const Eigen::Matrix3d R_flipped = R * test::AngleAxis(M_PI, Eigen::Vector3d::UnitZ());
  const CloudMatrix6f cloud = test::SkewedCloud(4000, kSigma, R_flipped, rng);
  const Eigen::Matrix3d axes = PrincipalAxes(cloud);
  EXPECT_LT(test::Angle(axes.col(0), -R.col(0)), kAxisTolerance);
  EXPECT_LT(test::Angle(axes.col(1), -R.col(1)), kAxisTolerance);
  EXPECT_LT(test::Angle(axes.col(2), R.col(2)), kAxisTolerance);
  // Mirroring the points through the centroid reverses the first two axes exactly.
  CloudMatrix6f mirrored = cloud;
  mirrored.leftCols<3>() *= -1.0f;
  const Eigen::Matrix3d mirrored_axes = PrincipalAxes(mirrored);
  EXPECT_TRUE(mirrored_axes.col(0).isApprox(-axes.col(0), 1e-6));
  EXPECT_TRUE(mirrored_axes.col(1).isApprox(-axes.col(1), 1e-6));
  EXPECT_TRUE(mirrored_axes.col(2).isApprox(axes.col(2), 1e-6));
}

TEST(PrincipalAxes, IsEquivariantAndIgnoresTranslation) {
  std::mt19937 rng(3);
  const CloudMatrix6f cloud = test::SkewedCloud(2000, kSigma, test::RandomRotation(rng), rng);
  const Eigen::Matrix3d axes = PrincipalAxes(cloud);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    // RotateCloud(cloud, R^T) maps p to R p.
    CloudMatrix6f moved = RotateCloud(cloud, R.transpose());
    moved.leftCols<3>().rowwise() += Eigen::RowVector3f(5.0f, -2.0f, 1.0f);
    EXPECT_TRUE(PrincipalAxes(moved).isApprox(R * axes, 1e-4)) << trial;
  }
  // In its own principal frame a cloud's axes are the identity (the network's input frame).
  EXPECT_TRUE(PrincipalAxes(RotateCloud(cloud, axes)).isIdentity(1e-4));
}

TEST(PrincipalAxes, RejectsTooFewPointsAndNonFiniteValues) {
  CloudMatrix6f two = CloudMatrix6f::Random(2, 6);
  EXPECT_THROW(PrincipalAxes(two), std::invalid_argument);
  CloudMatrix6f cloud = CloudMatrix6f::Random(10, 6);
  EXPECT_NO_THROW(PrincipalAxes(cloud));
  cloud(4, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(PrincipalAxes(cloud), std::invalid_argument);
  cloud(4, 1) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(PrincipalAxes(cloud), std::invalid_argument);
}

// Points on the surface of a box with edges `edges` along its local axes, with the faces'
// normals, turned by R: the face normals are R's columns.
CloudMatrix6f BoxSurface(int n, const Eigen::Vector3d& edges, const Eigen::Matrix3d& R,
                         std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::uniform_int_distribution<int> face(0, 5);
  CloudMatrix6f cloud(n, 6);
  for (int i = 0; i < n; ++i) {
    const int f = face(rng), axis = f / 2;
    Eigen::Vector3d p(u(rng), u(rng), u(rng)), normal = Eigen::Vector3d::Zero();
    p[axis] = f % 2 == 0 ? 0.5 : -0.5;
    normal[axis] = p[axis] * 2.0;
    cloud.row(i) << (R * p.cwiseProduct(edges)).transpose().cast<float>(),
        (R * normal).transpose().cast<float>();
  }
  return cloud;
}

// The largest |cosine| between v and any column of R.
double BestAlignment(const Eigen::Vector3d& v, const Eigen::Matrix3d& R) {
  return (R.transpose() * v).cwiseAbs().maxCoeff();
}

TEST(FaceAlignedAxes, LinesUpWithTheFacesWherePrincipalAxesAreArbitrary) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = test::RandomRotation(rng);
    // A square section: the spread is the same along any line of the section's plane.
    const CloudMatrix6f cloud = BoxSurface(3000, Eigen::Vector3d(3.0, 1.0, 1.0), R, rng);
    const Eigen::Matrix3d pca = PrincipalAxes(cloud), axes = FaceAlignedAxes(cloud);
    test::ExpectProperRotation(axes, 1e-9);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(BestAlignment(axes.col(i), R), 1.0 - 1e-9) << trial << " axis " << i;
      EXPECT_GT(axes.col(i).dot(pca.col(i)), 0.0) << trial << " axis " << i;  // PCA's signs
    }
    EXPECT_GT(std::abs(axes.col(0).dot(R.col(0))), 1.0 - 1e-9);  // the long axis stays first
  }
}

TEST(FaceAlignedAxes, IsThePrincipalFrameWhereTheNormalsAgreeWithItAndEquivariant) {
  std::mt19937 rng(7);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  const CloudMatrix6f cloud = BoxSurface(3000, Eigen::Vector3d(3.0, 2.0, 1.0), R, rng);
  const Eigen::Matrix3d pca = PrincipalAxes(cloud), axes = FaceAlignedAxes(cloud);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(test::Angle(axes.col(i), pca.col(i)), 0.02) << i;  // sampling noise in PCA only
    EXPECT_GT(BestAlignment(axes.col(i), R), 1.0 - 1e-9) << i;
  }
  const Eigen::Matrix3d T = test::RandomRotation(rng);
  EXPECT_TRUE(FaceAlignedAxes(RotateCloud(cloud, T.transpose())).isApprox(T * axes, 1e-4));
  // Without normals there is nothing to align with.
  CloudMatrix6f bare = cloud;
  bare.rightCols<3>().setZero();
  EXPECT_TRUE(FaceAlignedAxes(bare).isApprox(PrincipalAxes(bare), 1e-12));
  bare(0, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(FaceAlignedAxes(bare), std::invalid_argument);
}

TEST(PcaBaselineRotation, PutsYOnTheLargestSpreadAndXOnTheSecond) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R_cloud_trf = test::RandomRotation(rng);
    // The body frame has its largest spread along Y and the second along X: local frame
    // L = (Y, X, -Z) of the body, a proper rotation.
    Eigen::Matrix3d R_trf_L;
    R_trf_L << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    const CloudMatrix6f cloud = test::SkewedCloud(4000, kSigma, R_cloud_trf * R_trf_L, rng);
    const Eigen::Matrix3d R = PcaBaselineRotation(cloud);
    test::ExpectProperRotation(R, 1e-9);
    const Eigen::Matrix3d axes = PrincipalAxes(cloud);
    EXPECT_TRUE(R.col(1).isApprox(axes.col(0), 1e-12));
    EXPECT_TRUE(R.col(0).isApprox(axes.col(1), 1e-12));
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(test::Angle(R.col(i), R_cloud_trf.col(i)), kAxisTolerance) << "axis " << i;
    }
  }
}

// The four flips are the proper rotations among the sign changes of the axes: each keeps every
// axis's line, and with the principal axes A, A * flip is the frame the heuristic would have
// given had its signs gone the other way on two axes.
TEST(PrincipalAxesFlip, GivesTheFourProperSignChangesOfTheAxesIdentityFirst) {
  EXPECT_TRUE(PrincipalAxesFlip(0).isIdentity(0.0));
  std::vector<Eigen::Matrix3d> seen;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d F = PrincipalAxesFlip(k);
    EXPECT_TRUE(F.isDiagonal(0.0)) << k;
    EXPECT_TRUE(F.cwiseAbs().isIdentity(0.0)) << k;
    EXPECT_DOUBLE_EQ(F.determinant(), 1.0) << k;
    const int axis[4] = {-1, 2, 0, 1};  // flip 1 reverses the two largest axes
    if (k > 0) {
      EXPECT_EQ(F(axis[k], axis[k]), 1.0) << "a half turn about axis " << axis[k];
    }
    for (const Eigen::Matrix3d& other : seen) EXPECT_FALSE(F.isApprox(other)) << k;
    seen.push_back(F);
  }
  EXPECT_THROW(PrincipalAxesFlip(-1), std::out_of_range);
  EXPECT_THROW(PrincipalAxesFlip(4), std::out_of_range);
}

TEST(RotateCloud, ExpressesPointsAndNormalsInTheNewFrame) {
  std::mt19937 rng(5);
  const CloudMatrix6f cloud = CloudMatrix6f::Random(20, 6);
  const Eigen::Matrix3d R = test::RandomRotation(rng);
  const CloudMatrix6f rotated = RotateCloud(cloud, R);
  ASSERT_EQ(rotated.rows(), 20);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p = cloud.block<1, 3>(i, 0).transpose().cast<double>();
    const Eigen::Vector3d n = cloud.block<1, 3>(i, 3).transpose().cast<double>();
    const Eigen::Vector3d p_new = rotated.block<1, 3>(i, 0).transpose().cast<double>();
    const Eigen::Vector3d n_new = rotated.block<1, 3>(i, 3).transpose().cast<double>();
    EXPECT_TRUE(p_new.isApprox(R.transpose() * p, 1e-5)) << i;
    EXPECT_TRUE(n_new.isApprox(R.transpose() * n, 1e-5)) << i;
  }
  EXPECT_TRUE(RotateCloud(rotated, R.transpose()).isApprox(cloud, 1e-5));
}

}  // namespace
}  // namespace ncslam::trfe
