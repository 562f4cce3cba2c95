#include "ncslam/frontends/trfe/point_grouping.h"

#include <ATen/Parallel.h>

#include <nanoflann.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ncslam::trfe {

// FPS is a plain loop over the float data, parallel over the batch: the same algorithm written
// as torch ops (one op per FPS step; cdist + topk for the kNN) measured 10x slower here.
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

namespace {

// nanoflann's dataset interface over one cloud's row-major xyz floats.
struct CloudAdaptor {
  const float* xyz;
  size_t n;
  size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(size_t index, size_t dim) const { return xyz[3 * index + dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using CloudKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                        CloudAdaptor, 3, uint32_t>;

}  // namespace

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
  // A KD-tree per cloud (nanoflann): the brute-force scan with nth_element over all N points
  // took a third of the network's forward time (measured 42 of 122 ms for 4 clouds).
  at::parallel_for(0, batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<uint32_t> found(k);
    std::vector<float> distance(k);
    for (int64_t b = begin; b < end; ++b) {
      const CloudAdaptor cloud{p + b * n * 3, static_cast<size_t>(n)};
      CloudKdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
      for (int64_t j = 0; j < m; ++j) {
        const size_t got = tree.knnSearch(q + (b * m + j) * 3, static_cast<size_t>(k), found.data(),
                                          distance.data());
        if (got != static_cast<size_t>(k)) throw std::logic_error("KnnIndices: short result");
        for (int64_t i = 0; i < k; ++i) out[(b * m + j) * k + i] = found[i];  // nearest first
      }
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
