// Exact nearest-neighbour queries in a fixed 3-D point set: a KD-tree (nanoflann), built once.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "ncslam/io/mesh.h"

namespace ncslam::eval {

class NearestNeighbourIndex {
 public:
  // Takes the points (N x 3); builds the tree. Throws std::invalid_argument when empty.
  explicit NearestNeighbourIndex(io::PointMatrix points);
  ~NearestNeighbourIndex();
  NearestNeighbourIndex(const NearestNeighbourIndex&) = delete;
  NearestNeighbourIndex& operator=(const NearestNeighbourIndex&) = delete;

  // Row index of the nearest point to `query`, and its squared distance.
  int Nearest(const Eigen::Vector3d& query, double* squared_distance) const;
  double Distance(const Eigen::Vector3d& query) const;

  const io::PointMatrix& points() const;

  // Mean distance from each row of `queries` to its nearest point, over `num_threads` threads
  // (0: all cores). The sum is taken in fixed-size chunks in a fixed order, so the result does
  // not depend on the thread count. With `subset` (one flag per query), only the queries whose
  // flag is non-zero count. Throws std::invalid_argument when no query counts.
  double MeanDistance(const io::PointMatrix& queries, int num_threads = 0,
                      const std::vector<std::uint8_t>* subset = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ncslam::eval
