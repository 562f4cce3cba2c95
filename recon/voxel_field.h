// The reconstruction's field: a sparse, narrow-band grid of signed distances and colours in the
// object frame (the SRF), the state that TSDF fusion (tsdf_fusion.h) initialises and the
// reconstruction rounds (reconstruction_round.h) refine.
//
// Vertex (i, j, k) sits at h * (i, j, k) metres (factors/field_cell.h); only vertices within the
// truncation band of an observed surface exist. Each holds
//   sdf        signed distance, metres, positive outside (towards the cameras that saw it),
//              clamped to [-truncation, truncation]
//   weight     how much evidence fused into it (0: allocated but never observed)
//   appearance albedo RGB in [0, 1] and three view-dependence coefficients
//              (factors/photometric_factor.h), the colour model of the photometric factor
//
// Why a hand-written hash grid rather than an OpenVDB grid for the state: the rounds hand each
// vertex's values to Ceres as parameter blocks and write them back, so the values live in
// plain arrays indexed by vertex; OpenVDB is used where it is strong, for meshing
// (field_mesher.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace ncslam::recon {

inline constexpr int kAppearanceSize = 6;
using Appearance = Eigen::Matrix<double, kAppearanceSize, 1>;

// Stored in single precision (48 bytes a vertex instead of 96): a field holds 1e5-1e6 of them,
// and float's 7 digits are far below what the values resolve (a micrometre of a 5 cm
// truncation, 1e-7 of a colour). Every computation on them is in double.
struct FieldVertex {
  Eigen::Vector3i index = Eigen::Vector3i::Zero();
  float sdf = 0.0f;
  float weight = 0.0f;
  Eigen::Matrix<float, kAppearanceSize, 1> appearance =
      Eigen::Matrix<float, kAppearanceSize, 1>::Zero();
  float colour_weight = 0.0f;

  Appearance AppearanceValue() const { return appearance.cast<double>(); }
};

class VoxelField {
 public:
  // Throws std::invalid_argument unless 0 < voxel_size and voxel_size < truncation (finite).
  VoxelField(double voxel_size, double truncation);

  double voxel_size() const { return voxel_size_; }
  double truncation() const { return truncation_; }
  size_t size() const { return vertices_.size(); }
  bool empty() const { return vertices_.empty(); }

  // The vertex's position in list order, or -1 when it does not exist.
  int Find(const Eigen::Vector3i& index) const;
  // Finds or adds the vertex (sdf = truncation, weight 0); returns its position. Throws
  // std::out_of_range for an index beyond the key range (core/key.h).
  int FindOrAdd(const Eigen::Vector3i& index);
  FieldVertex& vertex(int position) { return vertices_[position]; }
  const FieldVertex& vertex(int position) const { return vertices_[position]; }
  const std::vector<FieldVertex>& vertices() const { return vertices_; }

  Eigen::Vector3d Position(const Eigen::Vector3i& index) const {
    return voxel_size_ * index.cast<double>();
  }
  // The 8 corner positions of the cell that holds x (corner order of factors/field_cell.h), or
  // nullopt when one is missing or was never observed.
  std::optional<std::array<int, 8>> ObservedCell(const Eigen::Vector3d& x_obj) const;
  // Trilinear SDF / gradient / appearance at x, or nullopt outside the observed band.
  std::optional<double> Sdf(const Eigen::Vector3d& x_obj) const;
  std::optional<Eigen::Vector3d> SdfGradient(const Eigen::Vector3d& x_obj) const;
  std::optional<Appearance> AppearanceAt(const Eigen::Vector3d& x_obj) const;

  // Approximate memory held, bytes (vertices and the hash table).
  size_t MemoryBytes() const;
  // Frees the vertex list's unused capacity (after fusion, before the field is kept).
  void ShrinkToFit() { vertices_.shrink_to_fit(); }

 private:
  static std::uint64_t Hash(const Eigen::Vector3i& index);
  double voxel_size_;
  double truncation_;
  std::vector<FieldVertex> vertices_;
  std::unordered_map<std::uint64_t, int> lookup_;
};

}  // namespace ncslam::recon
