#include "ncslam/factors/field_prior_factor.h"

#include <ceres/cost_function.h>

#include <stdexcept>
#include <string>

namespace ncslam {
namespace {

const Eigen::VectorXd& CheckedPrior(const Eigen::VectorXd& prior) {
  if (prior.size() == 0) throw std::invalid_argument("FieldPriorFactor: the prior is empty");
  if (!prior.allFinite()) {
    throw std::invalid_argument("FieldPriorFactor: the prior (size " +
                                std::to_string(prior.size()) + ") is not finite");
  }
  return prior;
}

// r = v - v_prior, J = I.
class FieldPriorCost : public ceres::CostFunction {
 public:
  explicit FieldPriorCost(Eigen::VectorXd prior) : prior_(std::move(prior)) {
    const int dim = static_cast<int>(prior_.size());
    set_num_residuals(dim);
    mutable_parameter_block_sizes()->push_back(dim);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int dim = num_residuals();
    Eigen::Map<Eigen::VectorXd>(residuals, dim) =
        Eigen::Map<const Eigen::VectorXd>(parameters[0], dim) - prior_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::MatrixXd>(jacobians[0], dim, dim).setIdentity();  // symmetric: no order
    }
    return true;
  }

 private:
  Eigen::VectorXd prior_;
};

}  // namespace

FieldPriorFactor::FieldPriorFactor(Key key, const Eigen::VectorXd& prior, NoiseModel noise)
    : Factor({key}, RequireDim(std::move(noise), static_cast<int>(CheckedPrior(prior).size()),
                               "FieldPriorFactor")),
      prior_(prior) {}

Eigen::VectorXd FieldPriorFactor::Residual(const Eigen::VectorXd& value,
                                           const Eigen::VectorXd& prior) {
  if (value.size() != prior.size()) {
    throw std::invalid_argument("FieldPriorFactor: value of size " + std::to_string(value.size()) +
                                " for a prior of size " + std::to_string(prior.size()));
  }
  Eigen::VectorXd r(prior.size());
  const double* parameters[] = {value.data()};
  FieldPriorCost(prior).Evaluate(parameters, r.data(), nullptr);
  return r;
}

std::unique_ptr<ceres::CostFunction> FieldPriorFactor::CreateResidualCost() const {
  return std::make_unique<FieldPriorCost>(prior_);
}

}  // namespace ncslam
