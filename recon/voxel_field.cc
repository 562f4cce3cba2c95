#include "ncslam/recon/voxel_field.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ncslam/core/key.h"
#include "ncslam/factors/field_cell.h"

namespace ncslam::recon {

VoxelField::VoxelField(double voxel_size, double truncation)
    : voxel_size_(voxel_size), truncation_(truncation) {
  if (!(std::isfinite(voxel_size) && voxel_size > 0.0 && std::isfinite(truncation) &&
        truncation > voxel_size)) {
    throw std::invalid_argument("VoxelField: need 0 < voxel_size < truncation, got voxel_size " +
                                std::to_string(voxel_size) + " m, truncation " +
                                std::to_string(truncation) + " m");
  }
}

std::uint64_t VoxelField::Hash(const Eigen::Vector3i& index) {
  // The key packing of core/key.h (18 bits per axis), which also range-checks.
  return KeyIndex(VoxelKey(kSdfKey, index.x(), index.y(), index.z()));
}

int VoxelField::Find(const Eigen::Vector3i& index) const {
  if (!VoxelIndexInRange(index.x(), index.y(), index.z())) return -1;
  const auto it = lookup_.find(Hash(index));
  return it == lookup_.end() ? -1 : it->second;
}

int VoxelField::FindOrAdd(const Eigen::Vector3i& index) {
  const auto [it, added] = lookup_.try_emplace(Hash(index), static_cast<int>(vertices_.size()));
  if (added) {
    // Grown by a quarter at a time rather than doubled: a field is the largest object of a
    // round, and a doubling would leave up to half of its list unused (and hold three times
    // its size while it copies).
    if (vertices_.size() == vertices_.capacity()) {
      vertices_.reserve(vertices_.size() + vertices_.size() / 4 + 1024);
    }
    FieldVertex v;
    v.index = index;
    v.sdf = static_cast<float>(truncation_);
    vertices_.push_back(v);
  }
  return it->second;
}

std::optional<std::array<int, 8>> VoxelField::ObservedCell(const Eigen::Vector3d& x_obj) const {
  if (!x_obj.allFinite()) return std::nullopt;
  const Eigen::Vector3i base = factors::CellOf(x_obj, voxel_size_);
  std::array<int, 8> corners;
  for (int c = 0; c < factors::kCellCorners; ++c) {
    const int p = Find(base + factors::CellCornerOffset(c));
    if (p < 0 || vertices_[p].weight <= 0.0) return std::nullopt;
    corners[c] = p;
  }
  return corners;
}

std::optional<double> VoxelField::Sdf(const Eigen::Vector3d& x_obj) const {
  const auto cell = ObservedCell(x_obj);
  if (!cell) return std::nullopt;
  const Eigen::Vector3i base = factors::CellOf(x_obj, voxel_size_);
  const auto w =
      factors::TrilinearWeights<double>(factors::CellCoordinates(x_obj, voxel_size_, base));
  double value = 0.0;
  for (int c = 0; c < factors::kCellCorners; ++c) value += w[c] * vertices_[(*cell)[c]].sdf;
  return value;
}

std::optional<Eigen::Vector3d> VoxelField::SdfGradient(const Eigen::Vector3d& x_obj) const {
  const auto cell = ObservedCell(x_obj);
  if (!cell) return std::nullopt;
  const Eigen::Vector3i base = factors::CellOf(x_obj, voxel_size_);
  const Eigen::Vector3d u = factors::CellCoordinates(x_obj, voxel_size_, base);
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int c = 0; c < factors::kCellCorners; ++c) {
    const Eigen::Vector3i d = factors::CellCornerOffset(c);
    const double s = vertices_[(*cell)[c]].sdf;
    for (int a = 0; a < 3; ++a) {
      double w = d[a] ? 1.0 : -1.0;
      for (int b = 0; b < 3; ++b) {
        if (b != a) w *= d[b] ? u[b] : 1.0 - u[b];
      }
      g[a] += w * s;
    }
  }
  return g / voxel_size_;
}

std::optional<Appearance> VoxelField::AppearanceAt(const Eigen::Vector3d& x_obj) const {
  const auto cell = ObservedCell(x_obj);
  if (!cell) return std::nullopt;
  const Eigen::Vector3i base = factors::CellOf(x_obj, voxel_size_);
  const auto w =
      factors::TrilinearWeights<double>(factors::CellCoordinates(x_obj, voxel_size_, base));
  Appearance a = Appearance::Zero();
  for (int c = 0; c < factors::kCellCorners; ++c)
    a += w[c] * vertices_[(*cell)[c]].AppearanceValue();
  return a;
}

size_t VoxelField::MemoryBytes() const {
  return vertices_.capacity() * sizeof(FieldVertex) +
         lookup_.size() * (sizeof(std::uint64_t) + sizeof(int) + 2 * sizeof(void*)) +
         lookup_.bucket_count() * sizeof(void*);
}

}  // namespace ncslam::recon
