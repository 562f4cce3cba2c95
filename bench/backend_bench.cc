// Benchmark of one sliding-window solve (issue target: <= 10 ms per solve on the 2-core
// machine, the share of the 30 Hz budget left to the graph): the current frame plus 10 memory
// frames, 150 matches per pair, point-to-point + normal-angle factors under Huber, from a
// perturbed start, with the oldest frame fixed. Each iteration builds the Ceres problem from the
// graph and solves it, as the tracker does every frame; restoring the start values is untimed.
//
//   build/bench/ncslam_bench_backend --benchmark_repetitions=5
//
// Variants: `star` matches the current frame with each memory frame (10 pairs, 1500 matches);
// `all` matches every pair of the 11 frames (55 pairs, 8250 matches), the full pose graph.
// `per_match` uses one AutoDiff PointToPointFactor + NormalAngleFactor per match (two residual
// blocks each); `match_set` one MatchSetFactor per pair: the same cost, gradient and
// Gauss-Newton model, the same iterations, from 7 rows per pair.
#include <benchmark/benchmark.h>

#include "ncslam/backends/ceres_backend.h"
#include "tests/synthetic_window.h"

namespace ncslam {
namespace {

void BM_WindowSolve(benchmark::State& state, bool all_pairs, bool match_sets,
                    CeresBackendOptions::LinearSolver solver, int threads) {
  test::WindowSpec spec;
  spec.num_poses = 11;
  spec.matches_per_pair = 150;
  spec.all_pairs = all_pairs;
  spec.match_sets = match_sets;
  spec.seed = 7;
  test::Window window = test::MakeWindow(spec);
  std::vector<SE3> start;
  for (int k = 0; k < spec.num_poses; ++k) {
    start.push_back(window.graph.Get<PoseVariable>(PoseKey(k)).value());
  }
  CeresBackendOptions options;
  options.linear_solver = solver;
  options.num_threads = threads;
  const CeresBackend backend(options);
  double iterations = 0.0, max_error_deg = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    for (int k = 0; k < spec.num_poses; ++k) {
      window.graph.Get<PoseVariable>(PoseKey(k)).set_value(start[k]);
    }
    state.ResumeTiming();
    const SolveReport report = backend.Solve(window.graph);
    benchmark::DoNotOptimize(report.final_cost);
    iterations += report.iterations;
  }
  for (int k = 0; k < spec.num_poses; ++k) {
    const SE3 T = window.graph.Get<PoseVariable>(PoseKey(k)).value();
    max_error_deg =
        std::max(max_error_deg,
                 RotationGeodesicDistance(T.rotation(), window.truth[k].rotation()) * 180.0 / M_PI);
  }
  state.counters["factors"] = static_cast<double>(window.graph.NumFactors());
  state.counters["iterations"] = iterations / static_cast<double>(state.iterations());
  state.counters["max_err_deg"] = max_error_deg;
}

using Solver = CeresBackendOptions::LinearSolver;
constexpr Solver kSparse = Solver::kSparseNormalCholesky;
BENCHMARK_CAPTURE(BM_WindowSolve, star_per_match, false, false, kSparse, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WindowSolve, star_match_set, false, true, kSparse, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WindowSolve, star_match_set_dense_qr, false, true, Solver::kDenseQr, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WindowSolve, all_per_match, true, false, kSparse, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WindowSolve, all_match_set, true, true, kSparse, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WindowSolve, all_match_set_2threads, true, true, kSparse, 2)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ncslam

BENCHMARK_MAIN();
