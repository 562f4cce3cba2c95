#include "ncslam/frontends/flying_pixels.h"

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace ncslam {

int RemoveFlyingPixels(cv::Mat& depth, const FlyingPixelConfig& config) {
  if (depth.type() != CV_32FC1) {
    throw std::invalid_argument("RemoveFlyingPixels: depth must be CV_32FC1");
  }
  if (!config.enabled || depth.empty()) return 0;
  if (config.step < 1 || !(config.max_jump_per_pixel > 0.0)) {
    throw std::invalid_argument("RemoveFlyingPixels: step must be >= 1, max_jump_per_pixel > 0");
  }
  const int s = config.step;
  const float jump = static_cast<float>(config.max_jump_per_pixel * s);
  const int rows = depth.rows, cols = depth.cols;
  // The four lines through p: (du, dv) and its opposite.
  const int kLines[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  cv::Mat flying(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < rows; ++v) {
    const float* row = depth.ptr<float>(v);
    uchar* flag = flying.ptr<uchar>(v);
    for (int u = 0; u < cols; ++u) {
      const float z = row[u];
      if (!(z > 0.0f)) continue;
      const float limit = jump * z;
      for (const auto& line : kLines) {
        const int ua = u + s * line[0], va = v + s * line[1];
        const int ub = u - s * line[0], vb = v - s * line[1];
        if (ua < 0 || ua >= cols || ub < 0 || ub >= cols || va < 0 || va >= rows || vb < 0 ||
            vb >= rows) {
          continue;
        }
        const float za = depth.at<float>(va, ua), zb = depth.at<float>(vb, ub);
        if (!(za > 0.0f) || !(zb > 0.0f)) continue;
        if (std::abs(za - z) > limit && std::abs(zb - z) > limit) {
          flag[u] = 1;
          break;
        }
      }
    }
  }
  const int removed = cv::countNonZero(flying);
  depth.setTo(0.0f, flying);
  return removed;
}

}  // namespace ncslam
