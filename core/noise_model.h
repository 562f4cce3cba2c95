// The noise model of a factor: how its residual r (in the residual's own units) is weighted and
// which robust kernel acts on it. With a square-root information matrix L (L^T L = Sigma^-1,
// the inverse covariance of r) the factor contributes
//
//   rho(|L r|^2)        (r' = L r is the whitened residual, unitless: "sigmas")
//
// to twice the cost. The kernel's width is in whitened units. For a unit model (L = I) the
// whitened residual is the residual itself, so NoiseModel::Unit(3).Robust(RobustKernel::Huber(
// 0.01)) is a Huber width of 1 cm on a residual in metres. Isotropic(dim, sigma) is L = I / sigma,
// Diagonal(sigmas) is L = diag(1 / sigma_k), SqrtInformation(L) any invertible L (GTSAM's
// noiseModel::Gaussian::SqrtInformation; upper-triangular is usual, e.g. the Cholesky factor of
// an information matrix, but not required).
//
// A value type: a factor keeps a copy; Factor::CreateCost whitens with L (core/factor.h) and
// Factor::CreateLoss makes the kernel. Throws std::invalid_argument, naming what is wrong, for a
// dimension < 1, sigmas that are not positive and finite, a non-square, non-finite or singular
// L, a robust kernel of width <= 0 (or not finite), and a residual of the wrong size.
#pragma once

#include <Eigen/Core>
#include <string>

#include "ncslam/core/robust_kernel.h"

namespace ncslam {

class NoiseModel {
 public:
  // L = I: the residual is already whitened (or weighs in its own units).
  static NoiseModel Unit(int dim);
  // Every component has standard deviation sigma (in the residual's units).
  static NoiseModel Isotropic(int dim, double sigma);
  // Independent components with these standard deviations.
  static NoiseModel Diagonal(const Eigen::VectorXd& sigmas);
  // Any invertible square L with L^T L the information matrix.
  static NoiseModel SqrtInformation(const Eigen::MatrixXd& sqrt_information);

  // A copy of this model whose kernel acts on the whitened residual.
  NoiseModel Robust(const RobustKernel& kernel) const;

  int dim() const { return static_cast<int>(sqrt_information_.rows()); }
  const Eigen::MatrixXd& sqrt_information() const { return sqrt_information_; }
  const RobustKernel& kernel() const { return kernel_; }
  // L is exactly the identity (the kernel may still be robust): whitening is skipped.
  bool IsUnit() const { return is_unit_; }
  // L is diagonal: whitening scales rows (what the whitened cost uses to avoid a product).
  bool IsDiagonal() const { return is_diagonal_; }

  // L r. Throws std::invalid_argument if r does not have dim() entries.
  Eigen::VectorXd Whiten(const Eigen::VectorXd& r) const;
  // rho(|L r|^2), the factor's contribution to twice the cost.
  double Loss(const Eigen::VectorXd& r) const;

  // For messages: "unit(3)", "diagonal(sigmas 0.01 0.01 0.01)" or "sqrt_information(6x6)",
  // then " + huber(0.010000)" when robust.
  std::string ToString() const;

 private:
  explicit NoiseModel(Eigen::MatrixXd sqrt_information);

  Eigen::MatrixXd sqrt_information_;
  RobustKernel kernel_;
  bool is_unit_ = false;
  bool is_diagonal_ = false;
};

}  // namespace ncslam
