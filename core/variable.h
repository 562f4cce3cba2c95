// Variables of the factor graph. A variable owns one or more contiguous parameter blocks (what
// Ceres optimises); each block may carry a manifold. Poses are two blocks (a unit quaternion
// stored x, y, z, w on RightQuaternionManifold, and a translation); large variables such
// as a brick of an implicit field are one Euclidean block of any size (VectorVariable).
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"

namespace ncslam {

class Variable {
 public:
  Variable(const Variable&) = delete;
  Variable& operator=(const Variable&) = delete;
  virtual ~Variable() = default;

  virtual std::string TypeName() const = 0;
  // A new manifold for block i, handed to the backend, or nullptr for a Euclidean block.
  virtual std::unique_ptr<ceres::Manifold> CreateManifold(int block) const { return nullptr; }

  int NumBlocks() const { return static_cast<int>(blocks_.size()); }
  int BlockSize(int block) const { return static_cast<int>(blocks_.at(block).size()); }
  double* BlockData(int block) { return blocks_.at(block).data(); }
  const double* BlockData(int block) const { return blocks_.at(block).data(); }
  // Sum of block sizes (ambient dimension).
  int Dimension() const;

 protected:
  // Block sizes are fixed at construction, so the data pointers stay valid for the variable's
  // lifetime (the backend and Ceres hold them during a solve).
  explicit Variable(const std::vector<int>& block_sizes);
  std::vector<std::vector<double>> blocks_;
};

// A rigid transform: block 0 = quaternion (x, y, z, w), block 1 = translation (metres).
class PoseVariable : public Variable {
 public:
  static constexpr int kRotationBlock = 0;
  static constexpr int kTranslationBlock = 1;

  explicit PoseVariable(const SE3& value = SE3());
  std::string TypeName() const override { return "pose"; }
  std::unique_ptr<ceres::Manifold> CreateManifold(int block) const override;

  SE3 value() const;
  void set_value(const SE3& value);
};

// A Euclidean vector of any size, e.g. the SDF/colour values of one brick of an implicit field.
class VectorVariable : public Variable {
 public:
  explicit VectorVariable(const Eigen::VectorXd& value);
  std::string TypeName() const override { return "vector"; }

  Eigen::Map<Eigen::VectorXd> value() { return {blocks_[0].data(), BlockSize(0)}; }
  Eigen::Map<const Eigen::VectorXd> value() const { return {blocks_[0].data(), BlockSize(0)}; }
};

}  // namespace ncslam
