#include "ncslam/frontends/rigid_fit.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <numeric>

namespace ncslam {

std::optional<SE3> FitRigidTransform(const std::vector<PointMatch>& matches,
                                     const std::vector<int>& indices, double min_spread) {
  const int n = static_cast<int>(indices.size());
  if (n < 3) return std::nullopt;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int k = 0; k < n; ++k) {
    src.col(k) = matches[indices[k]].p_i;
    dst.col(k) = matches[indices[k]].p_j;
  }
  // Degeneracy: the second singular value of the centred source points is their spread across
  // the best-fit line (times sqrt(n)).
  const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
  const Eigen::Vector3d singular = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  if (!(singular(1) > min_spread * std::sqrt(static_cast<double>(n)))) return std::nullopt;
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, /*with_scaling=*/false);
  if (!T.allFinite()) return std::nullopt;
  return SE3(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), Eigen::Vector3d(T.topRightCorner<3, 1>()));
}

std::optional<SE3> FitRigidTransform(const std::vector<PointMatch>& matches, double min_spread) {
  std::vector<int> all(matches.size());
  std::iota(all.begin(), all.end(), 0);
  return FitRigidTransform(matches, all, min_spread);
}

}  // namespace ncslam
