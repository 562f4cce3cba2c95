#include "ncslam/core/sliding_window.h"

#include <gtest/gtest.h>

#include "ncslam/core/factor_graph.h"
#include "ncslam/factors/point_to_point_factor.h"

namespace ncslam {
namespace {

TEST(SlidingWindow, EvictsOldestButNeverAnchored) {
  SlidingWindow window(3);
  EXPECT_TRUE(window.Push(PoseKey(0)).empty());
  window.Anchor(PoseKey(0));
  for (int i = 1; i <= 3; ++i) EXPECT_TRUE(window.Push(PoseKey(i)).empty());
  EXPECT_EQ(window.Push(PoseKey(4)), (std::vector<Key>{PoseKey(1)}));
  EXPECT_EQ(window.keys(), (std::vector<Key>{PoseKey(0), PoseKey(2), PoseKey(3), PoseKey(4)}));
  // Re-pushing moves a key to the newest position without eviction.
  EXPECT_TRUE(window.Push(PoseKey(2)).empty());
  EXPECT_EQ(window.Push(PoseKey(5)), (std::vector<Key>{PoseKey(3)}));
  EXPECT_TRUE(window.Contains(PoseKey(0)));
  EXPECT_THROW(window.Anchor(PoseKey(42)), std::invalid_argument);
  EXPECT_THROW(SlidingWindow(0), std::invalid_argument);
}

TEST(SlidingWindow, PruneRemovesEvictedVariablesAndFactors) {
  FactorGraph graph;
  SlidingWindow window(2);
  for (int i = 0; i < 4; ++i) {
    graph.AddPose(PoseKey(i), SE3());
    if (i > 0) {
      graph.AddFactor(std::make_unique<PointToPointFactor>(
          PoseKey(i - 1), PoseKey(i), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01));
    }
    window.PushAndPrune(PoseKey(i), graph);
  }
  EXPECT_EQ(graph.Keys(), (std::vector<Key>{PoseKey(2), PoseKey(3)}));
  EXPECT_EQ(graph.NumFactors(), 1u);
}

}  // namespace
}  // namespace ncslam
