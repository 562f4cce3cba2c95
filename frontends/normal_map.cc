#include "ncslam/frontends/normal_map.h"

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace ncslam {

cv::Mat BackProjectDepth(const cv::Mat& depth, const Eigen::Matrix3d& K) {
  if (depth.type() != CV_32FC1) {
    throw std::invalid_argument("BackProjectDepth: depth must be CV_32FC1");
  }
  cv::Mat points(depth.size(), CV_32FC3, cv::Scalar::all(0.0));
  const double fx = K(0, 0), fy = K(1, 1), s = K(0, 1), cx = K(0, 2), cy = K(1, 2);
  for (int v = 0; v < depth.rows; ++v) {
    const float* z_row = depth.ptr<float>(v);
    cv::Vec3f* p_row = points.ptr<cv::Vec3f>(v);
    const double y = (v - cy) / fy;
    for (int u = 0; u < depth.cols; ++u) {
      const float z = z_row[u];
      if (!(z > 0.0f)) continue;
      const double x = (u - cx - s * y) / fx;
      p_row[u] = cv::Vec3f(static_cast<float>(x * z), static_cast<float>(y * z), z);
    }
  }
  return points;
}

cv::Mat ComputeNormals(const cv::Mat& depth, const cv::Mat& points, const NormalConfig& config) {
  if (depth.type() != CV_32FC1 || points.type() != CV_32FC3 || depth.size() != points.size()) {
    throw std::invalid_argument(
        "ComputeNormals: depth must be CV_32FC1 and points CV_32FC3 of the same size");
  }
  if (config.step < 1 || !(config.max_jump_per_pixel > 0.0)) {
    throw std::invalid_argument("ComputeNormals: step must be >= 1, max_jump_per_pixel > 0");
  }
  const int rows = depth.rows, cols = depth.cols, s = config.step;
  const float jump = static_cast<float>(config.max_jump_per_pixel);
  cv::Mat normals(depth.size(), CV_32FC3, cv::Scalar::all(0.0));

  // The nearest usable neighbour of (u, v) in direction (du, dv), looking from `step` inwards;
  // null when there is none.
  auto neighbour = [&](int u, int v, int du, int dv, float z) -> const cv::Vec3f* {
    for (int d = s; d >= 1; --d) {
      const int uu = u + d * du, vv = v + d * dv;
      if (uu < 0 || uu >= cols || vv < 0 || vv >= rows) continue;
      const float zq = depth.ptr<float>(vv)[uu];
      if (zq > 0.0f && std::abs(zq - z) <= jump * z * d) return &points.ptr<cv::Vec3f>(vv)[uu];
    }
    return nullptr;
  };

  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const float* z_row = depth.ptr<float>(v);
      const cv::Vec3f* p_row = points.ptr<cv::Vec3f>(v);
      cv::Vec3f* n_row = normals.ptr<cv::Vec3f>(v);
      for (int u = 0; u < cols; ++u) {
        const float z = z_row[u];
        if (!(z > 0.0f)) continue;
        const cv::Vec3f* right = neighbour(u, v, 1, 0, z);
        const cv::Vec3f* left = neighbour(u, v, -1, 0, z);
        const cv::Vec3f* down = neighbour(u, v, 0, 1, z);
        const cv::Vec3f* up = neighbour(u, v, 0, -1, z);
        if ((right == nullptr && left == nullptr) || (down == nullptr && up == nullptr)) continue;
        const cv::Vec3f& p = p_row[u];  // one-sided where a side is missing
        const cv::Vec3f du = (right != nullptr ? *right : p) - (left != nullptr ? *left : p);
        const cv::Vec3f dv = (down != nullptr ? *down : p) - (up != nullptr ? *up : p);
        const cv::Vec3f n = du.cross(dv);
        const float norm = static_cast<float>(cv::norm(n));
        if (!(norm > 0.0f)) continue;
        n_row[u] = (n.dot(p_row[u]) > 0.0f ? -1.0f : 1.0f) / norm * n;
      }
    }
  });
  return normals;
}

}  // namespace ncslam
