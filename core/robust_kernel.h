// Robust kernels, as a value type: a noise model (core/noise_model.h) stores which kernel and its
// width, and a fresh ceres::LossFunction is made for each residual block handed to Ceres.
//   Huber(s) with width d:  s            for s <= d^2
//                            2 d sqrt(s) - d^2   otherwise  (s = squared residual norm)
#pragma once

#include <ceres/loss_function.h>

#include <memory>
#include <string>

namespace ncslam {

struct RobustKernel {
  enum class Type { kNone, kHuber, kCauchy };

  Type type = Type::kNone;
  // In the units of what it acts on: a factor's whitened residual (core/noise_model.h), which
  // under a unit noise model is the residual's own units (e.g. metres for point distances).
  double width = 0.0;

  static RobustKernel None() { return {}; }
  static RobustKernel Huber(double width) { return {Type::kHuber, width}; }
  static RobustKernel Cauchy(double width) { return {Type::kCauchy, width}; }

  // nullptr for kNone (plain squared loss). Throws std::invalid_argument for width <= 0.
  std::unique_ptr<ceres::LossFunction> Create() const;
  // rho(s) for a squared residual norm s, as Ceres applies it (for tests and cost reports).
  double Evaluate(double squared_norm) const;
  std::string ToString() const;
};

}  // namespace ncslam
