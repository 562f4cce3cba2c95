// Optimises a FactorGraph with Ceres. Each solve builds a fresh ceres::Problem from the graph
// (variables -> parameter blocks with their manifolds, fixed variables constant, factors ->
// residual blocks with their robust kernels), solves it, and writes the values back into the
// graph's variables (Ceres works on them in place).
#pragma once

#include <Eigen/Core>
#include <string>

#include "ncslam/core/factor_graph.h"

namespace ncslam {

struct CeresBackendOptions {
  enum class LinearSolver {
    kSparseNormalCholesky,  // default: CHOLMOD (SuiteSparse); pose graphs
    kSparseSchur,           // eliminates the lower elimination groups first (field bricks)
    kIterativeSchur,        // large problems, preconditioned CG on the Schur complement
    kDenseSchur,
    kDenseQr,  // small problems, or when SuiteSparse is missing
  };
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
  int max_iterations = 50;
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  double max_time_s = 1e6;  // wall-clock cap on one solve
  int num_threads = 1;
  bool verbose = false;  // Ceres' per-iteration log to stdout
};

struct SolveReport {
  int iterations = 0;
  double initial_cost = 0.0;  // 0.5 * sum of rho(|r|^2), as Ceres defines it
  double final_cost = 0.0;
  double time_s = 0.0;
  std::string termination;  // CONVERGENCE, NO_CONVERGENCE, FAILURE, USER_SUCCESS, ...
  bool usable = false;      // the result may be used (converged, or stopped by a limit)
  std::string message;      // Ceres' explanation of the termination
  int residual_blocks = 0;
  int parameter_blocks = 0;
  std::string Brief() const;
};

// The Gauss-Newton model of a graph at its current values, in the tangent space of the free
// variables (blocks in key order, each variable's blocks in order): cost = 0.5 sum rho(|r|^2),
// gradient = J^T r and hessian = J^T J, with robust kernels applied as Ceres applies them.
struct Linearization {
  double cost = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};

class CeresBackend {
 public:
  explicit CeresBackend(const CeresBackendOptions& options = {});

  // Optimises the free variables of the graph in place. Throws std::invalid_argument when a
  // factor's cost does not fit its variables' blocks, or std::runtime_error when the chosen
  // linear solver is not available in this Ceres build.
  SolveReport Solve(FactorGraph& graph) const;
  // Total cost 0.5 * sum rho(|r|^2) at the graph's current values, without changing them.
  double EvaluateCost(FactorGraph& graph) const;
  // For diagnostics and tests (dense: meant for small graphs).
  Linearization Linearize(FactorGraph& graph) const;

  const CeresBackendOptions& options() const { return options_; }

 private:
  CeresBackendOptions options_;
};

}  // namespace ncslam
