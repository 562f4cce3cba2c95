#include "ncslam/frontends/depth_outliers.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

int FindRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];  // path halving
    x = parent[x];
  }
  return x;
}

void Union(std::vector<int>& parent, int a, int b) {
  a = FindRoot(parent, a);
  b = FindRoot(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

}  // namespace

DepthOutlierStats RemoveDepthOutliers(cv::Mat& depth, const DepthOutlierConfig& config) {
  if (depth.type() != CV_32FC1) {
    throw std::invalid_argument("RemoveDepthOutliers: depth must be CV_32FC1");
  }
  if (config.min_component_pixels < 0 || config.gap_pixels < 0 ||
      !(config.max_jump_per_pixel > 0.0) || !(config.max_relative_deviation > 0.0)) {
    throw std::invalid_argument(
        "RemoveDepthOutliers: min_component_pixels and gap_pixels must be >= 0, "
        "max_jump_per_pixel and max_relative_deviation > 0");
  }
  DepthOutlierStats stats;
  if (!config.enabled || depth.empty()) return stats;
  const int rows = depth.rows, cols = depth.cols;
  const float jump = static_cast<float>(config.max_jump_per_pixel);
  auto z_at = [&](int v, int u) { return depth.ptr<float>(v)[u]; };

  // 1. Connected surfaces by union-find over forward neighbours (right, below).
  std::vector<int> parent(static_cast<size_t>(rows) * cols);
  std::iota(parent.begin(), parent.end(), 0);
  const int reach = 1 + config.gap_pixels;
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float z = z_at(v, u);
      if (!(z > 0.0f)) continue;
      const int id = v * cols + u;
      for (int d = 1; d <= reach && u + d < cols; ++d) {  // nearest valid to the right
        const float zq = z_at(v, u + d);
        if (!(zq > 0.0f)) continue;
        if (std::abs(zq - z) <= jump * z * d) Union(parent, id, id + d);
        break;
      }
      for (int d = 1; d <= reach && v + d < rows; ++d) {  // nearest valid below
        const float zq = z_at(v + d, u);
        if (!(zq > 0.0f)) continue;
        if (std::abs(zq - z) <= jump * z * d) Union(parent, id, id + d * cols);
        break;
      }
    }
  }
  std::vector<int> size(parent.size(), 0);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      if (z_at(v, u) > 0.0f) ++size[FindRoot(parent, v * cols + u)];
    }
  }
  std::vector<float> kept;
  for (int v = 0; v < rows; ++v) {
    float* row = depth.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      if (!(row[u] > 0.0f)) continue;
      if (size[FindRoot(parent, v * cols + u)] < config.min_component_pixels) {
        row[u] = 0.0f;
        ++stats.removed_small;
      } else {
        kept.push_back(row[u]);
      }
    }
  }
  if (kept.empty()) return stats;

  // 2. Far from the median depth.
  auto middle = kept.begin() + kept.size() / 2;
  std::nth_element(kept.begin(), middle, kept.end());
  stats.median_depth = *middle;
  const float max_deviation = static_cast<float>(config.max_relative_deviation * *middle);
  for (int v = 0; v < rows; ++v) {
    float* row = depth.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      if (row[u] > 0.0f && std::abs(row[u] - *middle) > max_deviation) {
        row[u] = 0.0f;
        ++stats.removed_far;
      }
    }
  }
  return stats;
}

}  // namespace ncslam
