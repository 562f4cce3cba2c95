// Optimises a FactorGraph with Ceres, a window at a time (core/graph_window.h). Each solve copies
// the window out of the graph (FactorGraph::ExtractWindow: free variables, the constants its
// factors touch, the factors' costs and kernels), builds a fresh ceres::Problem over the copy,
// solves it without holding the graph's lock, and writes the free variables back when the result
// is usable (FactorGraph::CommitWindow).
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
    // Conjugate gradients on the normal equations, Jacobi-preconditioned: no factorisation, so
    // memory and time grow linearly with the residuals; the reconstruction's fields (tens of
    // thousands of voxel blocks, where a sparse Cholesky fills in and takes 8x longer).
    kCgnr,
  };
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
  int max_iterations = 50;
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  double max_time_s = 1e6;  // wall-clock cap on one solve
  int num_threads = 1;
  int max_linear_solver_iterations = 500;  // conjugate-gradient steps per iteration (kCgnr etc.)
  bool verbose = false;                    // Ceres' per-iteration log to stdout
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

  // Optimises every free variable of the graph. Throws std::invalid_argument when the window
  // names a key that is not in the graph.
  SolveReport Solve(FactorGraph& graph) const;
  // Optimises the window's free variables; the rest of the graph conditions them as constants.
  SolveReport Solve(FactorGraph& graph, const GraphWindow& window) const;
  // Total cost 0.5 * sum rho(|r|^2) at the graph's current values (every factor, or the
  // window's), without changing them.
  double EvaluateCost(const FactorGraph& graph) const;
  double EvaluateCost(const FactorGraph& graph, const GraphWindow& window) const;
  // For diagnostics and tests (dense: meant for small graphs).
  Linearization Linearize(const FactorGraph& graph) const;

  const CeresBackendOptions& options() const { return options_; }

 private:
  CeresBackendOptions options_;
};

}  // namespace ncslam
