#include "ncslam/backends/ceres_backend.h"

#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "tests/synthetic_window.h"

namespace ncslam {
namespace {

using Solver = CeresBackendOptions::LinearSolver;

using test::Window;

// `num_poses` views of a box target, every pair matched with point and normal factors; 1 mm
// point noise, 0.5 degree normal noise, 20% gross outliers; pose 0 fixed at the truth, the others
// start perturbed by up to ~8 degrees and 6 cm.
Window MakeWindow(int num_poses, int matches_per_pair, unsigned seed) {
  test::WindowSpec spec;
  spec.num_poses = num_poses;
  spec.matches_per_pair = matches_per_pair;
  spec.seed = seed;
  return test::MakeWindow(spec);
}

void ExpectRecovered(Window& w) {
  for (size_t k = 0; k < w.truth.size(); ++k) {
    const SE3 T = w.graph.Get<PoseVariable>(PoseKey(k)).value();
    EXPECT_LT(RotationGeodesicDistance(T.rotation(), w.truth[k].rotation()), 0.1 * M_PI / 180)
        << "pose " << k;
    EXPECT_LT((T.translation() - w.truth[k].translation()).norm(), 0.002) << "pose " << k;
  }
}

TEST(CeresBackend, RecoversMultiFrameWindowWithFirstPoseFixed) {
  Window w = MakeWindow(6, 60, 40);
  const SE3 T0_before = w.graph.Get<PoseVariable>(PoseKey(0)).value();
  CeresBackend backend;
  const double cost_before = backend.EvaluateCost(w.graph);
  const SolveReport report = backend.Solve(w.graph);
  ASSERT_TRUE(report.usable) << report.message;
  EXPECT_EQ(report.termination, "CONVERGENCE");
  EXPECT_NEAR(report.initial_cost, cost_before, 1e-9 * cost_before);
  EXPECT_LT(report.final_cost, report.initial_cost);
  EXPECT_GT(report.iterations, 1);
  EXPECT_EQ(report.residual_blocks, 2 * 15 * 60);
  EXPECT_EQ(report.parameter_blocks, 12);
  EXPECT_NEAR(backend.EvaluateCost(w.graph), report.final_cost, 1e-9);
  // The fixed pose did not move.
  EXPECT_EQ(w.graph.Get<PoseVariable>(PoseKey(0)).value().Matrix(), T0_before.Matrix());
  ExpectRecovered(w);
}

TEST(CeresBackend, SchurAndDenseSolversAgree) {
  for (Solver solver : {Solver::kSparseSchur, Solver::kDenseSchur, Solver::kDenseQr,
                        Solver::kIterativeSchur, Solver::kCgnr}) {
    Window w = MakeWindow(5, 40, 41);
    CeresBackendOptions options;
    options.linear_solver = solver;
    const SolveReport report = CeresBackend(options).Solve(w.graph);
    ASSERT_TRUE(report.usable) << report.message;
    ExpectRecovered(w);
  }
}

TEST(CeresBackend, EmptyGraphIsANoOp) {
  FactorGraph graph;
  graph.AddPose(PoseKey(0), SE3());
  const SolveReport report = CeresBackend().Solve(graph);
  EXPECT_TRUE(report.usable);
  EXPECT_EQ(report.termination, "NO_FACTORS");
}

TEST(CeresBackend, RejectsBadOptions) {
  CeresBackendOptions options;
  options.num_threads = 0;
  EXPECT_THROW(CeresBackend{options}, std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
