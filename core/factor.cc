#include "ncslam/core/factor.h"

#include <stdexcept>

namespace ncslam {
namespace {

// r' = L r and J' = L J for every block of the wrapped cost. The wrapped cost writes straight
// into Ceres' buffers and the rows are transformed in place: a row scaling for a diagonal L (no
// allocation), a product otherwise. Evaluate is const and keeps no state, so Ceres may call it
// from several threads.
class WhitenedCost : public ceres::CostFunction {
 public:
  WhitenedCost(std::unique_ptr<ceres::CostFunction> cost, const NoiseModel& noise)
      : cost_(std::move(cost)),
        sqrt_information_(noise.sqrt_information()),
        diagonal_(noise.sqrt_information().diagonal()),
        is_diagonal_(noise.IsDiagonal()) {
    set_num_residuals(cost_->num_residuals());
    *mutable_parameter_block_sizes() = cost_->parameter_block_sizes();
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!cost_->Evaluate(parameters, residuals, jacobians)) return false;
    const int n = num_residuals();
    Eigen::Map<Eigen::VectorXd> r(residuals, n);
    if (is_diagonal_) {
      r.array() *= diagonal_.array();
    } else {
      r = sqrt_information_ * r;  // Eigen evaluates products into a temporary: no aliasing
    }
    if (jacobians == nullptr) return true;
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    for (size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
          jacobians[b], n, sizes[b]);
      if (is_diagonal_) {
        J = diagonal_.asDiagonal() * J;
      } else {
        J = sqrt_information_ * J;
      }
    }
    return true;
  }

 private:
  std::unique_ptr<ceres::CostFunction> cost_;
  Eigen::MatrixXd sqrt_information_;
  Eigen::VectorXd diagonal_;
  bool is_diagonal_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> Factor::CreateCost() const {
  std::unique_ptr<ceres::CostFunction> cost = CreateResidualCost();
  if (!cost) throw std::invalid_argument(TypeName() + ": CreateResidualCost returned no cost");
  if (cost->num_residuals() != ResidualSize()) {
    throw std::invalid_argument(
        TypeName() + ": its cost has " + std::to_string(cost->num_residuals()) +
        " residuals but ResidualSize() is " + std::to_string(ResidualSize()));
  }
  if (AppliesNoiseInternally()) return cost;
  if (noise_.dim() != ResidualSize()) {
    throw std::invalid_argument(TypeName() + ": noise model " + noise_.ToString() +
                                " does not fit its " + std::to_string(ResidualSize()) +
                                " residuals");
  }
  if (noise_.IsUnit()) return cost;
  return std::make_unique<WhitenedCost>(std::move(cost), noise_);
}

std::unique_ptr<ceres::LossFunction> Factor::CreateLoss() const {
  if (AppliesNoiseInternally()) return nullptr;
  return noise_.kernel().Create();
}

NoiseModel Factor::RequireDim(NoiseModel noise, int dim, const std::string& type_name) {
  if (noise.dim() != dim) {
    throw std::invalid_argument(type_name + ": noise model " + noise.ToString() +
                                " has dimension " + std::to_string(noise.dim()) +
                                ", the residual " + std::to_string(dim));
  }
  return noise;
}

}  // namespace ncslam
