#include "ncslam/frontends/trfe/pca_frame.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ncslam::trfe {

Eigen::Matrix3d PrincipalAxes(const CloudMatrix6f& cloud) {
  if (cloud.rows() < 3) {
    throw std::invalid_argument("PrincipalAxes: need at least 3 points, got " +
                                std::to_string(cloud.rows()));
  }
  if (!cloud.allFinite()) throw std::invalid_argument("PrincipalAxes: non-finite point");
  const Eigen::MatrixXd p = cloud.leftCols<3>().cast<double>();
  const Eigen::RowVector3d centroid = p.colwise().mean();
  const Eigen::MatrixXd centred = p.rowwise() - centroid;
  const Eigen::Matrix3d covariance = centred.transpose() * centred / double(p.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes;
  for (int i = 0; i < 2; ++i) {  // eigenvalues ascend: the largest spread is the last column
    Eigen::Vector3d v = solver.eigenvectors().col(2 - i);
    const double third_moment = (centred * v).array().cube().sum();
    axes.col(i) = third_moment < 0 ? -v : v;
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  return axes;
}

Eigen::Matrix3d FaceAlignedAxes(const CloudMatrix6f& cloud, int iterations) {
  const Eigen::Matrix3d pca = PrincipalAxes(cloud);
  const Eigen::MatrixXd normals = cloud.rightCols<3>().cast<double>();
  Eigen::Matrix3d R = pca;
  for (int it = 0; it < iterations; ++it) {
    // Column k of A: the objective's gradient in r_k (up to the factor 4).
    const Eigen::MatrixXd d = normals * R;  // (N, 3): r_k . n_i
    const Eigen::MatrixXd d3 = d.array().cube().matrix();
    const Eigen::Matrix3d A = normals.transpose() * d3;
    if (A.norm() < 1e-12) return pca;  // no normals to align with
    // The rotation maximising trace(R^T A) (orthogonal Procrustes, kept proper).
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d U = svd.matrixU();
    if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) = -U.col(2);
    const Eigen::Matrix3d next = U * svd.matrixV().transpose();
    const double moved = (next - R).norm();
    R = next;
    if (moved < 1e-9) break;
  }
  // Each principal axis, largest first, takes the closest of the aligned axes not yet taken,
  // with its sign; the third completes a right-handed frame.
  Eigen::Matrix3d out;
  bool taken[3] = {false, false, false};
  for (int j = 0; j < 2; ++j) {
    int best = -1;
    for (int k = 0; k < 3; ++k) {
      if (!taken[k] && (best < 0 || std::abs(R.col(k).dot(pca.col(j))) >
                                        std::abs(R.col(best).dot(pca.col(j))))) {
        best = k;
      }
    }
    taken[best] = true;
    out.col(j) = (R.col(best).dot(pca.col(j)) < 0 ? -1.0 : 1.0) * R.col(best);
  }
  out.col(2) = out.col(0).cross(out.col(1));
  return out;
}

Eigen::Matrix3d PrincipalAxesFlip(int k) {
  if (k < 0 || k > 3) {
    throw std::out_of_range("PrincipalAxesFlip: k must be 0..3, got " + std::to_string(k));
  }
  constexpr int kAxis[4] = {-1, 2, 0, 1};  // the axis of each half turn
  Eigen::Vector3d signs = Eigen::Vector3d::Ones();
  if (k > 0) signs = -signs, signs[kAxis[k]] = 1.0;
  return signs.asDiagonal();
}

Eigen::Matrix3d PcaBaselineRotation(const CloudMatrix6f& cloud) {
  const Eigen::Matrix3d axes = PrincipalAxes(cloud);
  Eigen::Matrix3d R;
  R.col(0) = axes.col(1);
  R.col(1) = axes.col(0);
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

CloudMatrix6f RotateCloud(const CloudMatrix6f& cloud, const Eigen::Matrix3d& R_cloud_new) {
  const Eigen::Matrix3f R = R_cloud_new.cast<float>();
  CloudMatrix6f out(cloud.rows(), 6);
  out.leftCols<3>() = cloud.leftCols<3>() * R;  // row p^T R = (R^T p)^T
  out.rightCols<3>() = cloud.rightCols<3>() * R;
  return out;
}

}  // namespace ncslam::trfe
