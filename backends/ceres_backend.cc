#include "ncslam/backends/ceres_backend.h"

#include <ceres/ceres.h>

#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

// A ceres::Problem over a window's copied blocks (FactorGraph::ExtractWindow); fills
// `ordering` with the blocks' elimination groups. The problem takes the costs, kernels and
// manifolds; `window` keeps the values and must outlive it.
void BuildProblem(WindowProblem& window, ceres::Problem& problem,
                  ceres::ParameterBlockOrdering* ordering) {
  for (WindowProblem::Block& b : window.blocks) {
    double* data = b.values.data();
    problem.AddParameterBlock(data, static_cast<int>(b.values.size()), b.manifold.release());
    if (ordering) ordering->AddElementToGroup(data, b.elimination_group);
    if (b.constant) problem.SetParameterBlockConstant(data);
  }
  std::vector<double*> blocks;
  for (WindowProblem::Residual& r : window.residuals) {
    blocks.clear();
    for (int i : r.blocks) blocks.push_back(window.blocks[i].values.data());
    problem.AddResidualBlock(r.cost.release(), r.loss.release(), blocks);
  }
}

ceres::LinearSolverType ToCeres(CeresBackendOptions::LinearSolver s) {
  using S = CeresBackendOptions::LinearSolver;
  switch (s) {
    case S::kSparseNormalCholesky:
      return ceres::SPARSE_NORMAL_CHOLESKY;
    case S::kSparseSchur:
      return ceres::SPARSE_SCHUR;
    case S::kIterativeSchur:
      return ceres::ITERATIVE_SCHUR;
    case S::kDenseSchur:
      return ceres::DENSE_SCHUR;
    case S::kDenseQr:
      return ceres::DENSE_QR;
    case S::kCgnr:
      return ceres::CGNR;
  }
  return ceres::DENSE_QR;
}

bool IsSchur(ceres::LinearSolverType t) {
  return t == ceres::SPARSE_SCHUR || t == ceres::DENSE_SCHUR || t == ceres::ITERATIVE_SCHUR;
}

}  // namespace

std::string SolveReport::Brief() const {
  return termination + ": cost " + std::to_string(initial_cost) + " -> " +
         std::to_string(final_cost) + " in " + std::to_string(iterations) + " iterations, " +
         std::to_string(time_s * 1e3) + " ms";
}

CeresBackend::CeresBackend(const CeresBackendOptions& options) : options_(options) {
  const ceres::LinearSolverType type = ToCeres(options_.linear_solver);
  const bool sparse = type == ceres::SPARSE_NORMAL_CHOLESKY || type == ceres::SPARSE_SCHUR;
  if (sparse && !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    throw std::runtime_error(
        "CeresBackend: this Ceres build has no SuiteSparse; choose kDenseQr or kDenseSchur");
  }
  if (options_.max_iterations < 0 || options_.num_threads < 1 ||
      options_.max_linear_solver_iterations < 1) {
    throw std::invalid_argument(
        "CeresBackend: max_iterations >= 0, num_threads >= 1 and max_linear_solver_iterations >= 1 "
        "required");
  }
}

SolveReport CeresBackend::Solve(FactorGraph& graph) const {
  return Solve(graph, GraphWindow::Everything());
}

SolveReport CeresBackend::Solve(FactorGraph& graph, const GraphWindow& window) const {
  // The window is copied out under the graph's lock and solved without it, so other modules
  // may read and extend the graph meanwhile; only the free blocks are written back.
  WindowProblem extracted = graph.ExtractWindow(window);
  ceres::Problem problem;
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ToCeres(options_.linear_solver);
  solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  const bool schur = IsSchur(solver_options.linear_solver_type);
  BuildProblem(extracted, problem, schur ? ordering.get() : nullptr);
  if (schur) solver_options.linear_solver_ordering = ordering;

  SolveReport report;
  report.residual_blocks = problem.NumResidualBlocks();
  report.parameter_blocks = problem.NumParameterBlocks();
  if (problem.NumResidualBlocks() == 0) {
    report.termination = "NO_FACTORS";
    report.message = "the graph has no factors; nothing to optimise";
    report.usable = true;
    return report;
  }

  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.gradient_tolerance = options_.gradient_tolerance;
  solver_options.parameter_tolerance = options_.parameter_tolerance;
  solver_options.max_solver_time_in_seconds = options_.max_time_s;
  solver_options.num_threads = options_.num_threads;
  solver_options.max_linear_solver_iterations = options_.max_linear_solver_iterations;
  if (solver_options.linear_solver_type == ceres::CGNR)
    solver_options.preconditioner_type = ceres::JACOBI;
  solver_options.minimizer_progress_to_stdout = options_.verbose;
  solver_options.logging_type = options_.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;

  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  report.iterations = static_cast<int>(summary.iterations.size());
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.time_s = summary.total_time_in_seconds;
  report.termination = ceres::TerminationTypeToString(summary.termination_type);
  report.usable = summary.IsSolutionUsable();
  report.message = summary.message;
  if (report.usable) graph.CommitWindow(extracted);
  return report;
}

double CeresBackend::EvaluateCost(const FactorGraph& graph) const {
  return EvaluateCost(graph, GraphWindow::Everything());
}

double CeresBackend::EvaluateCost(const FactorGraph& graph, const GraphWindow& window) const {
  WindowProblem extracted = graph.ExtractWindow(window);
  ceres::Problem problem;
  BuildProblem(extracted, problem, nullptr);
  double cost = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

Linearization CeresBackend::Linearize(const FactorGraph& graph) const {
  WindowProblem extracted = graph.ExtractWindow(GraphWindow::Everything());
  ceres::Problem problem;
  BuildProblem(extracted, problem, nullptr);
  std::vector<double*> blocks;
  for (WindowProblem::Block& b : extracted.blocks) {
    if (!b.constant) blocks.push_back(b.values.data());
  }
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = blocks;
  Linearization lin;
  std::vector<double> gradient;
  ceres::CRSMatrix J;
  problem.Evaluate(options, &lin.cost, nullptr, &gradient, &J);
  lin.gradient = Eigen::Map<const Eigen::VectorXd>(gradient.data(), gradient.size());
  Eigen::MatrixXd J_dense = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int row = 0; row < J.num_rows; ++row) {
    for (int k = J.rows[row]; k < J.rows[row + 1]; ++k) J_dense(row, J.cols[k]) = J.values[k];
  }
  lin.hessian = J_dense.transpose() * J_dense;
  return lin;
}

}  // namespace ncslam
