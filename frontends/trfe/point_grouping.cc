#include "frontends/trfe/point_grouping.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ncslam::trfe {

// Both index functions are plain loops over the float data, parallel over the batch: the same
// algorithms written as torch ops (one op per FPS step, cdist + topk) measured 10x slower here.
torch::Tensor FarthestPointSample(const torch::Tensor& xyz_in, int64_t num_samples) {
  torch::NoGradGuard no_grad;
  auto xyz = xyz_in.to(torch::kFloat).contiguous();
  const int64_t batch = xyz.size(0), n = xyz.size(1);
  if (num_samples > n || num_samples < 1) {
    throw std::invalid_argument("FarthestPointSample: " + std::to_string(num_samples) +
                                " samples asked from " + std::to_string(n) + " points");
  }
  auto index = torch::empty({batch, num_samples}, torch::kLong);
  const float* data = xyz.data_ptr<float>();
  int64_t* out = index.data_ptr<int64_t>();
  at::parallel_for(0, batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> min_dist(n);
    for (int64_t b = begin; b < end; ++b) {
      const float* p = data + b * n * 3;
      float cx = 0, cy = 0, cz = 0;
      for (int64_t i = 0; i < n; ++i) cx += p[3 * i], cy += p[3 * i + 1], cz += p[3 * i + 2];
      cx /= n, cy /= n, cz /= n;
      auto dist2 = [&](int64_t i, float x, float y, float z) {
        const float dx = p[3 * i] - x, dy = p[3 * i + 1] - y, dz = p[3 * i + 2] - z;
        return dx * dx + dy * dy + dz * dz;
      };
      int64_t farthest = 0;
      for (int64_t i = 0; i < n; ++i) {
        if (dist2(i, cx, cy, cz) > dist2(farthest, cx, cy, cz)) farthest = i;
      }
      std::fill(min_dist.begin(), min_dist.end(), std::numeric_limits<float>::max());
      for (int64_t s = 0; s < num_samples; ++s) {
        out[b * num_samples + s] = farthest;
        const float x = p[3 * farthest], y = p[3 * farthest + 1], z = p[3 * farthest + 2];
        int64_t next = 0;
        float best = -1.0f;
        for (int64_t i = 0; i < n; ++i) {
          min_dist[i] = std::min(min_dist[i], dist2(i, x, y, z));
          if (min_dist[i] > best) best = min_dist[i], next = i;
        }
        farthest = next;
      }
    }
  });
  return index;
}

torch::Tensor KnnIndices(const torch::Tensor& query_in, const torch::Tensor& points_in, int64_t k) {
  torch::NoGradGuard no_grad;
  auto query = query_in.to(torch::kFloat).contiguous();
  auto points = points_in.to(torch::kFloat).contiguous();
  const int64_t batch = query.size(0), m = query.size(1), n = points.size(1);
  if (k > n || k < 1) {
    throw std::invalid_argument("KnnIndices: k = " + std::to_string(k) + " for " +
                                std::to_string(n) + " points");
  }
  auto index = torch::empty({batch, m, k}, torch::kLong);
  const float* q = query.data_ptr<float>();
  const float* p = points.data_ptr<float>();
  int64_t* out = index.data_ptr<int64_t>();
  at::parallel_for(0, batch * m, 64, [&](int64_t begin, int64_t end) {
    std::vector<std::pair<float, int64_t>> dist(n);
    for (int64_t bq = begin; bq < end; ++bq) {
      const int64_t b = bq / m;
      const float* x = q + bq * 3;
      const float* pb = p + b * n * 3;
      for (int64_t i = 0; i < n; ++i) {
        const float dx = pb[3 * i] - x[0], dy = pb[3 * i + 1] - x[1], dz = pb[3 * i + 2] - x[2];
        dist[i] = {dx * dx + dy * dy + dz * dz, i};
      }
      std::nth_element(dist.begin(), dist.begin() + (k - 1), dist.end());
      std::sort(dist.begin(), dist.begin() + k);
      for (int64_t j = 0; j < k; ++j) out[bq * k + j] = dist[j].second;
    }
  });
  return index;
}

torch::Tensor GatherPoints(const torch::Tensor& values, const torch::Tensor& index) {
  const int64_t batch = values.size(0), channels = values.size(2);
  auto flat = index.reshape({batch, -1});  // (B, M*k)
  auto gathered = values.gather(1, flat.unsqueeze(-1).expand({batch, flat.size(1), channels}));
  auto shape = index.sizes().vec();
  shape.push_back(channels);
  return gathered.reshape(shape);
}

}  // namespace ncslam::trfe
