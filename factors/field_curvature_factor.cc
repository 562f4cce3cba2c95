#include "ncslam/factors/field_curvature_factor.h"

#include <ceres/cost_function.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace ncslam {
namespace {

int CheckedDim(int dim) {
  if (dim < 1) {
    throw std::invalid_argument("FieldCurvatureFactor: dim " + std::to_string(dim) +
                                " must be at least 1");
  }
  return dim;
}

std::vector<Key> CheckedKeys(Key minus, Key centre, Key plus) {
  if (minus == centre || centre == plus || minus == plus) {
    throw std::invalid_argument("FieldCurvatureFactor: keys " + KeyString(minus) + ", " +
                                KeyString(centre) + ", " + KeyString(plus) +
                                " must be three distinct variables");
  }
  return {minus, centre, plus};
}

// r = v_minus - 2 v_centre + v_plus; J = I, -2 I, I.
class FieldCurvatureCost : public ceres::CostFunction {
 public:
  explicit FieldCurvatureCost(int dim) {
    set_num_residuals(dim);
    *mutable_parameter_block_sizes() = {dim, dim, dim};
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int dim = num_residuals();
    using ConstMap = Eigen::Map<const Eigen::VectorXd>;
    Eigen::Map<Eigen::VectorXd>(residuals, dim) = ConstMap(parameters[0], dim) -
                                                  2.0 * ConstMap(parameters[1], dim) +
                                                  ConstMap(parameters[2], dim);
    if (jacobians == nullptr) return true;
    static constexpr double kWeights[3] = {1.0, -2.0, 1.0};
    for (int b = 0; b < 3; ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::MatrixXd> J(jacobians[b], dim, dim);  // diagonal: row/column-major alike
      J.setZero();
      J.diagonal().setConstant(kWeights[b]);
    }
    return true;
  }
};

}  // namespace

FieldCurvatureFactor::FieldCurvatureFactor(Key minus, Key centre, Key plus, int dim,
                                           NoiseModel noise)
    : Factor(CheckedKeys(minus, centre, plus),
             RequireDim(std::move(noise), CheckedDim(dim), "FieldCurvatureFactor")),
      dim_(dim) {}

Eigen::VectorXd FieldCurvatureFactor::Residual(const Eigen::VectorXd& minus,
                                               const Eigen::VectorXd& centre,
                                               const Eigen::VectorXd& plus) {
  if (minus.size() != centre.size() || plus.size() != centre.size() || centre.size() == 0) {
    throw std::invalid_argument("FieldCurvatureFactor: values of sizes " +
                                std::to_string(minus.size()) + ", " +
                                std::to_string(centre.size()) + ", " + std::to_string(plus.size()) +
                                " (must be equal and non-zero)");
  }
  Eigen::VectorXd r(centre.size());
  const double* parameters[] = {minus.data(), centre.data(), plus.data()};
  FieldCurvatureCost(static_cast<int>(centre.size())).Evaluate(parameters, r.data(), nullptr);
  return r;
}

std::unique_ptr<ceres::CostFunction> FieldCurvatureFactor::CreateResidualCost() const {
  return std::make_unique<FieldCurvatureCost>(dim_);
}

}  // namespace ncslam
