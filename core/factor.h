// The factor interface. A factor constrains the variables named by its keys: it hands the backend
// a Ceres cost over the parameter blocks of those variables (each variable's blocks in the
// variable's own order, variables in key order) and a robust loss, both from its noise model
// (core/noise_model.h):
//
//   CreateCost()  the whitened residual r' = L r, with Jacobians L J for every block (r and J
//                 from the factor's CreateResidualCost); the factor's own cost when L = I
//   CreateLoss()  the noise model's kernel on |r'|^2 (nullptr: plain squared loss)
//
// so every factor weighs its residual the same way: 0.5 * rho(|L r|^2). Factor writers implement
// CreateResidualCost (the unwhitened residual, in its own units); poses are easiest through
// factors/pose_factor.h. A factor that aggregates many terms into few rows (MatchSetFactor)
// applies its noise model per term inside its cost and says so with AppliesNoiseInternally():
// then CreateCost returns its cost as it is and CreateLoss returns nullptr.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <memory>
#include <string>
#include <vector>

#include "ncslam/core/key.h"
#include "ncslam/core/noise_model.h"

namespace ncslam {

class Factor {
 public:
  Factor(std::vector<Key> keys, NoiseModel noise)
      : keys_(std::move(keys)), noise_(std::move(noise)) {}
  Factor(const Factor&) = delete;
  Factor& operator=(const Factor&) = delete;
  virtual ~Factor() = default;

  virtual std::string TypeName() const = 0;
  // Rows of the cost that CreateCost returns; the noise model's dimension unless the factor
  // applies its noise internally.
  virtual int ResidualSize() const = 0;

  // A new whitened Ceres cost, owned by the caller until it is handed to a ceres::Problem.
  // Throws std::invalid_argument when ResidualSize(), the noise model's dimension and the cost's
  // rows disagree. Safe to call from several threads (it only reads the factor).
  std::unique_ptr<ceres::CostFunction> CreateCost() const;
  // A new loss for that cost (the noise model's kernel), or nullptr.
  std::unique_ptr<ceres::LossFunction> CreateLoss() const;

  const std::vector<Key>& keys() const { return keys_; }
  const NoiseModel& noise() const { return noise_; }

 protected:
  // The unwhitened residual's cost, ResidualSize() rows in the residual's own units.
  virtual std::unique_ptr<ceres::CostFunction> CreateResidualCost() const = 0;
  // True for a factor whose cost already carries its noise model (whitening and kernel, per
  // term); the base then neither whitens nor adds a loss.
  virtual bool AppliesNoiseInternally() const { return false; }

  // `noise`, or std::invalid_argument naming the factor type when its dimension is not `dim`:
  // for the derived constructors, so that a wrong model fails where it is made.
  static NoiseModel RequireDim(NoiseModel noise, int dim, const std::string& type_name);

 private:
  std::vector<Key> keys_;
  NoiseModel noise_;
};

}  // namespace ncslam
