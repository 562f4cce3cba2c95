// The factor interface. A factor constrains the variables named by its keys; it hands the
// backend a Ceres cost over the parameter blocks of those variables (each variable's blocks in
// the variable's own order, variables in key order) and, optionally, a robust kernel.
#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <string>
#include <vector>

#include "ncslam/core/key.h"
#include "ncslam/core/robust_kernel.h"

namespace ncslam {

class Factor {
 public:
  Factor(std::vector<Key> keys, RobustKernel kernel) : keys_(std::move(keys)), kernel_(kernel) {}
  Factor(const Factor&) = delete;
  Factor& operator=(const Factor&) = delete;
  virtual ~Factor() = default;

  virtual std::string TypeName() const = 0;
  virtual int ResidualSize() const = 0;
  // A new Ceres cost, owned by the caller until it is handed to a ceres::Problem.
  virtual std::unique_ptr<ceres::CostFunction> CreateCost() const = 0;

  const std::vector<Key>& keys() const { return keys_; }
  const RobustKernel& kernel() const { return kernel_; }
  std::unique_ptr<ceres::LossFunction> CreateLoss() const { return kernel_.Create(); }

 private:
  std::vector<Key> keys_;
  RobustKernel kernel_;
};

}  // namespace ncslam
