// Field prior: softly holds one vertex variable of the reconstruction's explicit grid (its SDF
// value, or its appearance vector) near a value, the fused field the round started from, so that
// the field's least squares stay well posed where few observations reach a vertex and the field
// does not drift between rounds.
//
//   r = v - v_prior                (dim residuals, in the variable's own units)
//
// Noise model: dim-D on r, e.g. NoiseModel::Isotropic(1, sigma_sdf) in metres for an SDF vertex,
// Diagonal(...) for an appearance vector; a robust kernel acts on the whitened residual. The
// residual is linear in v with Jacobian I, so the cost is analytic (a constant Jacobian).
// Key: one VectorVariable of the prior's size (VoxelKey(kSdfKey or kColourKey, i, j, k), or any
// other vector).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "ncslam/core/factor.h"

namespace ncslam {

class FieldPriorFactor : public Factor {
 public:
  // Throws std::invalid_argument for an empty or non-finite prior, or a noise model whose
  // dimension is not the prior's size.
  FieldPriorFactor(Key key, const Eigen::VectorXd& prior, NoiseModel noise);

  // The unwhitened residual r above (sizes must agree: std::invalid_argument otherwise).
  static Eigen::VectorXd Residual(const Eigen::VectorXd& value, const Eigen::VectorXd& prior);

  std::string TypeName() const override { return "FieldPrior"; }
  int ResidualSize() const override { return static_cast<int>(prior_.size()); }

  const Eigen::VectorXd& prior() const { return prior_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  Eigen::VectorXd prior_;
};

}  // namespace ncslam
