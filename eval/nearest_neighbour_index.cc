#include "ncslam/eval/nearest_neighbour_index.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ncslam::eval {
namespace {

constexpr Eigen::Index kChunkSize = 1 << 15;  // queries per summation chunk
constexpr size_t kLeafSize = 16;              // nanoflann's max points per leaf

// nanoflann's dataset interface over the row-major point matrix.
struct PointAdaptor {
  const io::PointMatrix* points;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(points->rows()); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return (*points)(static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(dim));
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointAdaptor>,
                                        PointAdaptor, 3, uint32_t>;

}  // namespace

struct NearestNeighbourIndex::Impl {
  explicit Impl(io::PointMatrix p)
      : points(std::move(p)),
        adaptor{&points},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
  io::PointMatrix points;
  PointAdaptor adaptor;
  KdTree tree;
};

NearestNeighbourIndex::NearestNeighbourIndex(io::PointMatrix points) {
  if (points.rows() == 0) throw std::invalid_argument("NearestNeighbourIndex: no points");
  if (points.rows() > static_cast<Eigen::Index>(UINT32_MAX)) {
    throw std::invalid_argument("NearestNeighbourIndex: too many points");
  }
  impl_ = std::make_unique<Impl>(std::move(points));
}

NearestNeighbourIndex::~NearestNeighbourIndex() = default;

int NearestNeighbourIndex::Nearest(const Eigen::Vector3d& query, double* squared_distance) const {
  uint32_t index = 0;
  double distance_sq = 0.0;
  impl_->tree.knnSearch(query.data(), 1, &index, &distance_sq);
  if (squared_distance != nullptr) *squared_distance = distance_sq;
  return static_cast<int>(index);
}

double NearestNeighbourIndex::Distance(const Eigen::Vector3d& query) const {
  double distance_sq = 0.0;
  Nearest(query, &distance_sq);
  return std::sqrt(distance_sq);
}

const io::PointMatrix& NearestNeighbourIndex::points() const { return impl_->points; }

double NearestNeighbourIndex::MeanDistance(const io::PointMatrix& queries, int num_threads,
                                           const std::vector<std::uint8_t>* subset) const {
  const Eigen::Index n = queries.rows();
  if (subset != nullptr && subset->size() != static_cast<size_t>(n)) {
    throw std::invalid_argument("NearestNeighbourIndex::MeanDistance: one flag per query expected");
  }
  Eigen::Index counted = n;
  if (subset != nullptr)
    counted = std::count_if(subset->begin(), subset->end(), [](auto f) { return f != 0; });
  if (counted == 0) throw std::invalid_argument("NearestNeighbourIndex::MeanDistance: no queries");
  const Eigen::Index num_chunks = (n + kChunkSize - 1) / kChunkSize;
  std::vector<double> chunk_sums(static_cast<size_t>(num_chunks), 0.0);
  std::atomic<Eigen::Index> next_chunk{0};
  auto work = [&] {
    for (Eigen::Index c = next_chunk++; c < num_chunks; c = next_chunk++) {
      double sum = 0.0;
      const Eigen::Index end = std::min(n, (c + 1) * kChunkSize);
      for (Eigen::Index i = c * kChunkSize; i < end; ++i) {
        if (subset != nullptr && (*subset)[static_cast<size_t>(i)] == 0) continue;
        sum += Distance(queries.row(i).transpose());
      }
      chunk_sums[static_cast<size_t>(c)] = sum;
    }
  };
  if (num_threads <= 0) num_threads = static_cast<int>(std::thread::hardware_concurrency());
  num_threads = static_cast<int>(std::clamp<Eigen::Index>(num_threads, 1, num_chunks));
  std::vector<std::thread> threads;
  for (int t = 1; t < num_threads; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  double total = 0.0;
  for (double sum : chunk_sums) total += sum;
  return total / static_cast<double>(counted);
}

}  // namespace ncslam::eval
