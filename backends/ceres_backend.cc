#include "ncslam/backends/ceres_backend.h"

#include <ceres/ceres.h>

#include <stdexcept>
#include <vector>

namespace ncslam {
namespace {

// The parameter blocks of a factor: the blocks of each of its variables, variables in key order.
std::vector<double*> FactorBlocks(const Factor& factor, FactorGraph& graph) {
  std::vector<double*> blocks;
  for (Key key : factor.keys()) {
    Variable& v = graph.variable(key);
    for (int b = 0; b < v.NumBlocks(); ++b) blocks.push_back(v.BlockData(b));
  }
  return blocks;
}

void CheckBlockSizes(const Factor& factor, const ceres::CostFunction& cost, FactorGraph& graph) {
  std::vector<int> expected;
  for (Key key : factor.keys()) {
    const Variable& v = graph.variable(key);
    for (int b = 0; b < v.NumBlocks(); ++b) expected.push_back(v.BlockSize(b));
  }
  if (expected != cost.parameter_block_sizes() || cost.num_residuals() != factor.ResidualSize()) {
    throw std::invalid_argument("factor " + factor.TypeName() +
                                ": its cost does not fit the blocks of its variables");
  }
}

// Builds the problem; fills `ordering` with the graph's elimination groups.
void BuildProblem(FactorGraph& graph, ceres::Problem& problem,
                  ceres::ParameterBlockOrdering* ordering) {
  for (Key key : graph.Keys()) {
    Variable& v = graph.variable(key);
    for (int b = 0; b < v.NumBlocks(); ++b) {
      problem.AddParameterBlock(v.BlockData(b), v.BlockSize(b), v.CreateManifold(b).release());
      if (ordering) ordering->AddElementToGroup(v.BlockData(b), graph.EliminationGroup(key));
      if (graph.IsFixed(key)) problem.SetParameterBlockConstant(v.BlockData(b));
    }
  }
  for (const auto& [id, factor] : graph.factors()) {
    std::unique_ptr<ceres::CostFunction> cost = factor->CreateCost();
    CheckBlockSizes(*factor, *cost, graph);
    problem.AddResidualBlock(cost.release(), factor->CreateLoss().release(),
                             FactorBlocks(*factor, graph));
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
  if (options_.max_iterations < 0 || options_.num_threads < 1) {
    throw std::invalid_argument("CeresBackend: max_iterations >= 0 and num_threads >= 1 required");
  }
}

SolveReport CeresBackend::Solve(FactorGraph& graph) const {
  ceres::Problem problem;
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ToCeres(options_.linear_solver);
  solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  const bool schur = IsSchur(solver_options.linear_solver_type);
  BuildProblem(graph, problem, schur ? ordering.get() : nullptr);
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
  return report;
}

double CeresBackend::EvaluateCost(FactorGraph& graph) const {
  ceres::Problem problem;
  BuildProblem(graph, problem, nullptr);
  double cost = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

Linearization CeresBackend::Linearize(FactorGraph& graph) const {
  ceres::Problem problem;
  BuildProblem(graph, problem, nullptr);
  std::vector<double*> blocks;
  for (Key key : graph.Keys()) {
    if (graph.IsFixed(key)) continue;
    Variable& v = graph.variable(key);
    for (int b = 0; b < v.NumBlocks(); ++b) blocks.push_back(v.BlockData(b));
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
