#include "ncslam/core/variable.h"

#include <numeric>
#include <stdexcept>

#include "ncslam/core/right_quaternion_manifold.h"

namespace ncslam {

Variable::Variable(const std::vector<int>& block_sizes) {
  for (int size : block_sizes) {
    if (size <= 0) throw std::invalid_argument("Variable: block sizes must be positive");
    blocks_.emplace_back(static_cast<size_t>(size), 0.0);
  }
}

int Variable::Dimension() const {
  int dim = 0;
  for (const auto& b : blocks_) dim += static_cast<int>(b.size());
  return dim;
}

PoseVariable::PoseVariable(const SE3& value) : Variable({4, 3}) { set_value(value); }

std::unique_ptr<ceres::Manifold> PoseVariable::CreateManifold(int block) const {
  if (block == kRotationBlock) return std::make_unique<RightQuaternionManifold>();
  return nullptr;
}

SE3 PoseVariable::value() const {
  const double* q = BlockData(kRotationBlock);
  const double* t = BlockData(kTranslationBlock);
  return SE3::FromXyzw(Eigen::Vector4d(q[0], q[1], q[2], q[3]), Eigen::Vector3d(t[0], t[1], t[2]));
}

void PoseVariable::set_value(const SE3& value) {
  Eigen::Map<Eigen::Vector4d>(BlockData(kRotationBlock)) = value.Xyzw();
  Eigen::Map<Eigen::Vector3d>(BlockData(kTranslationBlock)) = value.translation();
}

VectorVariable::VectorVariable(const Eigen::VectorXd& value)
    : Variable({static_cast<int>(value.size())}) {
  this->value() = value;
}

}  // namespace ncslam
