#include "ncslam/core/graph_window.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "ncslam/core/factor_graph.h"
#include "ncslam/factors/point_to_point_factor.h"
#include "ncslam/factors/pose_prior_factor.h"

namespace ncslam {
namespace {

// A chain 0 - 1 - 2 - 3 of point-to-point factors, and a prior on 3.
FactorGraph Chain() {
  FactorGraph graph;
  for (int i = 0; i < 4; ++i) graph.AddPose(PoseKey(i), SE3());
  for (int i = 0; i < 3; ++i) {
    graph.AddFactor(std::make_unique<PointToPointFactor>(
        PoseKey(i), PoseKey(i + 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0), 0.1));
  }
  graph.AddFactor(std::make_unique<PosePriorFactor>(PoseKey(3), SE3(), 0.1, 0.1));
  return graph;
}

std::set<Key> Keys(const WindowProblem& p, bool constant) {
  std::set<Key> keys;
  for (const auto& b : p.blocks) {
    if (b.constant == constant) keys.insert(b.key);
  }
  return keys;
}

TEST(GraphWindow, TakesTheFactorsOfItsFreeKeysAndHoldsTheirNeighbours) {
  const FactorGraph graph = Chain();
  const WindowProblem p = graph.ExtractWindow(GraphWindow{PoseKey(1)});
  EXPECT_EQ(Keys(p, false), (std::set<Key>{PoseKey(1)}));
  EXPECT_EQ(Keys(p, true), (std::set<Key>{PoseKey(0), PoseKey(2)}));
  EXPECT_EQ(p.residuals.size(), 2u);  // 0-1 and 1-2, not 2-3 nor the prior on 3
  EXPECT_EQ(p.NumFreeBlocks(), 2);    // a pose is two blocks
  for (const auto& r : p.residuals) EXPECT_EQ(r.blocks.size(), 4u);
}

TEST(GraphWindow, FixedVariablesStayConstantEvenWhenNamed) {
  FactorGraph graph = Chain();
  graph.SetFixed(PoseKey(2));
  const WindowProblem p = graph.ExtractWindow(GraphWindow{PoseKey(1), PoseKey(2)});
  EXPECT_EQ(Keys(p, false), (std::set<Key>{PoseKey(1)}));
  EXPECT_EQ(p.residuals.size(), 2u);  // the fixed key brings no factor of its own
}

TEST(GraphWindow, EverythingTakesEveryVariableAndFactor) {
  FactorGraph graph = Chain();
  graph.SetFixed(PoseKey(0));
  const WindowProblem p = graph.ExtractWindow(GraphWindow::Everything());
  EXPECT_EQ(Keys(p, false), (std::set<Key>{PoseKey(1), PoseKey(2), PoseKey(3)}));
  EXPECT_EQ(Keys(p, true), (std::set<Key>{PoseKey(0)}));
  EXPECT_EQ(p.residuals.size(), 4u);
}

TEST(GraphWindow, UnknownKeysAreErrors) {
  const FactorGraph graph = Chain();
  EXPECT_THROW(graph.ExtractWindow(GraphWindow{PoseKey(9)}), std::invalid_argument);
}

TEST(GraphWindow, CommitWritesFreeBlocksOfVariablesStillThere) {
  FactorGraph graph = Chain();
  WindowProblem p = graph.ExtractWindow(GraphWindow{PoseKey(1), PoseKey(2)});
  for (auto& b : p.blocks) {
    if (!b.constant && b.index == PoseVariable::kTranslationBlock) b.values = {1.0, 2.0, 3.0};
  }
  graph.RemoveVariable(PoseKey(2));  // removed while "solving"
  EXPECT_EQ(graph.CommitWindow(p), 1u);
  EXPECT_EQ(graph.PoseValue(PoseKey(1)).translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(graph.PoseValue(PoseKey(0)).translation(), Eigen::Vector3d::Zero());
}

// One thread extracts and commits windows while another reads values and adds and removes
// variables and factors; every read sees a whole pose (a unit quaternion), nothing crashes.
TEST(GraphWindow, GraphIsSafeToReadAndExtendWhileAWindowIsCommitted) {
  FactorGraph graph = Chain();
  std::atomic<bool> stop{false};
  std::thread solver([&] {
    for (int round = 0; !stop && round < 2000; ++round) {
      WindowProblem p = graph.ExtractWindow(GraphWindow{PoseKey(1)});
      for (auto& b : p.blocks) {
        if (!b.constant && b.index == PoseVariable::kRotationBlock) {
          const double a = 0.001 * round;
          b.values = {std::sin(a / 2), 0.0, 0.0, std::cos(a / 2)};
        }
      }
      graph.CommitWindow(p);
    }
  });
  int bad = 0;
  for (int i = 0; i < 2000; ++i) {
    const SE3 T = graph.PoseValue(PoseKey(1));
    if (std::abs(T.rotation().norm() - 1.0) > 1e-12) ++bad;
    const Key extra = PoseKey(100 + i);
    graph.AddPose(extra, SE3());
    graph.AddFactor(std::make_unique<PosePriorFactor>(extra, SE3(), 0.1, 0.1));
    graph.RemoveVariable(extra);
  }
  stop = true;
  solver.join();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(graph.NumVariables(), 4u);
  EXPECT_EQ(graph.NumFactors(), 4u);
}

}  // namespace
}  // namespace ncslam
