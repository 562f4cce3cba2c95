#include "ncslam/frontends/rgbd_frame.h"

#include <cmath>
#include <stdexcept>

namespace ncslam {

int CountValidDepth(const cv::Mat& depth) {
  if (depth.empty()) return 0;
  if (depth.type() != CV_32FC1)
    throw std::invalid_argument("CountValidDepth: depth must be CV_32FC1");
  int count = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) count += (row[u] > 0.0f && std::isfinite(row[u])) ? 1 : 0;
  }
  return count;
}

Eigen::Vector3d BackProject(const Eigen::Matrix3d& K, double u, double v, double z) {
  const double x = (u - K(0, 2) - K(0, 1) * (v - K(1, 2)) / K(1, 1)) / K(0, 0);
  const double y = (v - K(1, 2)) / K(1, 1);
  return Eigen::Vector3d(x * z, y * z, z);
}

}  // namespace ncslam
