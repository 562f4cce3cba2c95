#include "ncslam/frontends/trfe/area_uniform_points.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace ncslam {

std::vector<Eigen::Vector3d> AreaUniformPoints(const trfe::CloudMatrix6f& cloud, double voxel) {
  if (cloud.rows() == 0) throw std::invalid_argument("AreaUniformCentroid: empty cloud");
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    throw std::invalid_argument("AreaUniformCentroid: the voxel must be positive");
  }
  // Hand-written (a hash of voxel indices) rather than PCL's VoxelGrid: the frontends library
  // does not link PCL, and this is a few lines.
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
  };
  std::unordered_map<std::uint64_t, Cell> cells;
  for (Eigen::Index r = 0; r < cloud.rows(); ++r) {
    const Eigen::Vector3d p = cloud.block<1, 3>(r, 0).transpose().cast<double>();
    const Eigen::Vector3d q = (p / voxel).array().floor();
    const auto key =
        (static_cast<std::uint64_t>(static_cast<std::int64_t>(q.x()) & 0x1fffff) << 42) |
        (static_cast<std::uint64_t>(static_cast<std::int64_t>(q.y()) & 0x1fffff) << 21) |
        (static_cast<std::uint64_t>(static_cast<std::int64_t>(q.z()) & 0x1fffff));
    Cell& cell = cells[key];
    cell.sum += p;
    ++cell.count;
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(cells.size());
  for (const auto& [key, cell] : cells) points.push_back(cell.sum / cell.count);
  return points;
}

Eigen::Vector3d AreaUniformCentroid(const trfe::CloudMatrix6f& cloud, double voxel) {
  const std::vector<Eigen::Vector3d> points = AreaUniformPoints(cloud, voxel);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

}  // namespace ncslam
