#include "ncslam/core/robust_kernel.h"

#include <stdexcept>

namespace ncslam {

std::unique_ptr<ceres::LossFunction> RobustKernel::Create() const {
  if (type == Type::kNone) return nullptr;
  if (!(width > 0.0)) {
    throw std::invalid_argument("robust kernel " + ToString() + ": width must be positive");
  }
  if (type == Type::kHuber) return std::make_unique<ceres::HuberLoss>(width);
  return std::make_unique<ceres::CauchyLoss>(width);
}

double RobustKernel::Evaluate(double squared_norm) const {
  auto loss = Create();
  if (!loss) return squared_norm;
  double rho[3];
  loss->Evaluate(squared_norm, rho);
  return rho[0];
}

std::string RobustKernel::ToString() const {
  switch (type) {
    case Type::kNone:
      return "none";
    case Type::kHuber:
      return "huber(" + std::to_string(width) + ")";
    case Type::kCauchy:
      return "cauchy(" + std::to_string(width) + ")";
  }
  return "unknown";
}

}  // namespace ncslam
