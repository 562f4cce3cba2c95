#include "ncslam/sim/local_contrast.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ncslam::sim {

std::vector<float> LocalIntensityStd(const std::vector<std::uint8_t>& rgb, int width, int height,
                                     int window) {
  if (width <= 0 || height <= 0 || rgb.size() != 3 * static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument("LocalIntensityStd: rgb size does not match width x height x 3");
  }
  if (window < 1 || window % 2 == 0) {
    throw std::invalid_argument("LocalIntensityStd: window must be odd and >= 1");
  }
  // Integral images with a zero first row and column: S(v, u) = sum over rows < v, columns < u.
  const int stride = width + 1;
  std::vector<double> sum(static_cast<std::size_t>(stride) * (height + 1), 0.0);
  std::vector<double> sum_sq(sum.size(), 0.0);
  for (int v = 0; v < height; ++v) {
    double row_sum = 0.0, row_sum_sq = 0.0;
    for (int u = 0; u < width; ++u) {
      const std::size_t i = 3 * (static_cast<std::size_t>(v) * width + u);
      const double grey = 0.299 * rgb[i] + 0.587 * rgb[i + 1] + 0.114 * rgb[i + 2];
      row_sum += grey;
      row_sum_sq += grey * grey;
      const std::size_t s = static_cast<std::size_t>(v + 1) * stride + u + 1;
      sum[s] = sum[s - stride] + row_sum;
      sum_sq[s] = sum_sq[s - stride] + row_sum_sq;
    }
  }
  const int half = window / 2;
  std::vector<float> local_std(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v) {
    const int v0 = std::max(0, v - half), v1 = std::min(height, v + half + 1);
    for (int u = 0; u < width; ++u) {
      const int u0 = std::max(0, u - half), u1 = std::min(width, u + half + 1);
      auto box = [&](const std::vector<double>& s) {
        return s[v1 * stride + u1] - s[v0 * stride + u1] - s[v1 * stride + u0] +
               s[v0 * stride + u0];
      };
      const double n = static_cast<double>(v1 - v0) * (u1 - u0);
      const double mean = box(sum) / n;
      const double variance = box(sum_sq) / n - mean * mean;
      local_std[static_cast<std::size_t>(v) * width + u] =
          static_cast<float>(std::sqrt(std::max(0.0, variance)));
    }
  }
  return local_std;
}

}  // namespace ncslam::sim
