#include "ncslam/frontends/dense_association.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>

namespace ncslam {

std::vector<PointMatch> AssociateProjective(const std::vector<Eigen::Vector3d>& p_ref,
                                            const std::vector<Eigen::Vector3d>& n_ref,
                                            const SE3& T_cur_ref, const PreprocessedFrame& current,
                                            const Eigen::Matrix3d& K, const DenseGates& gates,
                                            const DenseConfig& config) {
  if (p_ref.size() != n_ref.size()) {
    throw std::invalid_argument("AssociateProjective: keyframe points and normals differ in size");
  }
  if (!(gates.distance > 0.0) || !(gates.plane > 0.0) || config.search_radius < 0) {
    throw std::invalid_argument(
        "AssociateProjective: gates must be positive and search_radius >= 0");
  }
  std::vector<PointMatch> out;
  if (current.num_points == 0 || p_ref.empty()) return out;
  if (current.points.type() != CV_32FC3 || current.normals.type() != CV_32FC3 ||
      current.points.size() != current.normals.size()) {
    throw std::invalid_argument("AssociateProjective: the frame needs CV_32FC3 points and normals");
  }
  const int rows = current.points.rows, cols = current.points.cols, r = config.search_radius;
  const double min_cos = std::cos(config.max_normal_angle_deg * M_PI / 180.0);
  const Eigen::Matrix3d R = T_cur_ref.rotation().toRotationMatrix();
  const Eigen::Vector3d t = T_cur_ref.translation();
  for (size_t k = 0; k < p_ref.size(); ++k) {
    const Eigen::Vector3d q = R * p_ref[k] + t;
    if (!(q.z() > 0.0)) continue;
    const double u = K(0, 0) * q.x() / q.z() + K(0, 1) * q.y() / q.z() + K(0, 2);
    const double v = K(1, 1) * q.y() / q.z() + K(1, 2);
    if (!(u > -0.5 - r && v > -0.5 - r && u < cols - 0.5 + r && v < rows - 0.5 + r)) continue;
    const int u0 = static_cast<int>(std::lround(u)), v0 = static_cast<int>(std::lround(v));
    double best = gates.distance * gates.distance;
    Eigen::Vector3d p_best, n_best;
    bool found = false;
    for (int y = std::max(0, v0 - r); y <= std::min(rows - 1, v0 + r); ++y) {
      for (int x = std::max(0, u0 - r); x <= std::min(cols - 1, u0 + r); ++x) {
        const cv::Vec3f& n = current.normals.at<cv::Vec3f>(y, x);
        if (!HasNormal(n)) continue;
        const cv::Vec3f& p = current.points.at<cv::Vec3f>(y, x);
        if (!(p[2] > 0.0f)) continue;
        const Eigen::Vector3d pc(p[0], p[1], p[2]);
        const double d2 = (pc - q).squaredNorm();
        if (d2 < best) {
          best = d2;
          p_best = pc;
          n_best = Eigen::Vector3d(n[0], n[1], n[2]);
          found = true;
        }
      }
    }
    if (!found) continue;
    if (std::abs(n_best.dot(q - p_best)) > gates.plane) continue;
    if ((R * n_ref[k]).dot(n_best) < min_cos * n_best.norm() * n_ref[k].norm()) continue;
    out.push_back({p_ref[k], n_ref[k], p_best, n_best});
  }
  return out;
}

}  // namespace ncslam
