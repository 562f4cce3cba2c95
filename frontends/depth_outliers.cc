#include "ncslam/frontends/depth_outliers.h"

#include <opencv2/imgproc.hpp>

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
  if (config.min_component_pixels < 0 || config.gap_pixels < 0 || config.touch_pixels < 0 ||
      !(config.max_jump_per_pixel > 0.0) || !(config.max_relative_deviation > 0.0)) {
    throw std::invalid_argument(
        "RemoveDepthOutliers: min_component_pixels, gap_pixels and touch_pixels must be >= 0, "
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
  // Per surface: pixel count and depth interval; label: the surface of each valid pixel.
  struct Surface {
    int pixels = 0;
    float z_min = 0.0f, z_max = 0.0f;
    bool target = false;
  };
  std::vector<int> surface_of(parent.size(), -1);  // root -> index into surfaces
  std::vector<int> label(parent.size(), -1);
  std::vector<Surface> surfaces;
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float z = z_at(v, u);
      if (!(z > 0.0f)) continue;
      int& s = surface_of[FindRoot(parent, v * cols + u)];
      if (s < 0) {
        s = static_cast<int>(surfaces.size());
        surfaces.push_back({0, z, z, false});
      }
      label[v * cols + u] = s;
      Surface& surface = surfaces[s];
      ++surface.pixels;
      surface.z_min = std::min(surface.z_min, z);
      surface.z_max = std::max(surface.z_max, z);
    }
  }
  auto sizeable = [&](const Surface& s) { return s.pixels >= config.min_component_pixels; };
  int largest = -1;
  for (int s = 0; s < static_cast<int>(surfaces.size()); ++s) {
    if (sizeable(surfaces[s]) && (largest < 0 || surfaces[s].pixels > surfaces[largest].pixels)) {
      largest = s;
    }
  }
  for (Surface& s : surfaces) s.target = !config.remove_far_surfaces;
  if (config.remove_far_surfaces && largest >= 0) {
    // 2. Far from the target, decided per surface, never per pixel (see the header).
    std::vector<float> largest_depths;
    largest_depths.reserve(surfaces[largest].pixels);
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        if (label[v * cols + u] == largest) largest_depths.push_back(z_at(v, u));
      }
    }
    auto middle = largest_depths.begin() + largest_depths.size() / 2;
    std::nth_element(largest_depths.begin(), middle, largest_depths.end());
    const float tolerance = static_cast<float>(config.max_relative_deviation * *middle);
    surfaces[largest].target = true;
    float lo = surfaces[largest].z_min, hi = surfaces[largest].z_max;
    cv::Mat target_mask(rows, cols, CV_8UC1);
    const cv::Mat kernel = cv::getStructuringElement(
        cv::MORPH_RECT, cv::Size(2 * config.touch_pixels + 1, 2 * config.touch_pixels + 1));
    for (bool grown = true; grown;) {
      grown = false;
      std::vector<bool> touches(surfaces.size(), false);
      if (config.touch_pixels > 0) {
        for (int v = 0; v < rows; ++v) {
          uchar* m = target_mask.ptr<uchar>(v);
          for (int u = 0; u < cols; ++u) {
            const int s = label[v * cols + u];
            m[u] = s >= 0 && surfaces[s].target ? 255 : 0;
          }
        }
        cv::Mat near_target;
        cv::dilate(target_mask, near_target, kernel);
        for (int v = 0; v < rows; ++v) {
          const uchar* m = near_target.ptr<uchar>(v);
          for (int u = 0; u < cols; ++u) {
            const int s = label[v * cols + u];
            if (m[u] && s >= 0) touches[s] = true;
          }
        }
      }
      for (size_t i = 0; i < surfaces.size(); ++i) {
        Surface& s = surfaces[i];
        if (s.target || !sizeable(s)) continue;
        const bool near_in_depth = s.z_min <= hi + tolerance && s.z_max >= lo - tolerance;
        if (!touches[i] && !near_in_depth) continue;
        s.target = true;
        lo = std::min(lo, s.z_min);
        hi = std::max(hi, s.z_max);
        grown = true;
      }
    }
  }
  std::vector<float> kept;
  for (int v = 0; v < rows; ++v) {
    float* row = depth.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      if (!(row[u] > 0.0f)) continue;
      const Surface& s = surfaces[label[v * cols + u]];
      if (!sizeable(s)) {
        row[u] = 0.0f;
        ++stats.removed_small;
      } else if (!s.target) {
        row[u] = 0.0f;
        ++stats.removed_far;
      } else {
        kept.push_back(row[u]);
      }
    }
  }
  if (kept.empty()) return stats;
  auto middle = kept.begin() + kept.size() / 2;
  std::nth_element(kept.begin(), middle, kept.end());
  stats.median_depth = *middle;
  return stats;
}

}  // namespace ncslam
