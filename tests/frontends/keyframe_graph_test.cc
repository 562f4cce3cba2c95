#include "ncslam/frontends/keyframe_graph.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/test_util.h"

namespace ncslam {
namespace {

// Matches of box surface points between two frames, with noise and 20% gross outliers.
std::vector<PointMatch> Matches(const SE3& T_a, const SE3& T_b, int count, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<PointMatch> out;
  for (int k = 0; k < count; ++k) {
    const test::SurfacePoint s = test::RandomBoxSurfacePoint(rng, {0.8, 0.5, 0.4});
    PointMatch m{T_a * s.p, T_a.rotation() * s.n, T_b * s.p, T_b.rotation() * s.n};
    m.p_j += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (k % 5 == 0) m.p_j += 0.3 * test::RandomUnit(rng);
    out.push_back(m);
  }
  return out;
}

double AngleDeg(const SE3& a, const SE3& b) {
  return RotationGeodesicDistance(a.rotation(), b.rotation()) * 180.0 / M_PI;
}

struct Scene {
  SE3 T_ref0{SO3Exp(Eigen::Vector3d(0.0, 0.2, 0.0)), Eigen::Vector3d(0.0, 0.0, 5.2)};
  SE3 T_ref1{SO3Exp(Eigen::Vector3d(0.05, 0.35, 0.0)), Eigen::Vector3d(0.05, 0.0, 5.1)};
  SE3 T_cur{SO3Exp(Eigen::Vector3d(0.1, 0.5, 0.0)), Eigen::Vector3d(0.1, 0.0, 5.0)};
};

// Keyframes 0 (fixed) and 5 with their edge, current frame 10 with edges to both.
KeyframeGraph MakeGraph(const Scene& s, std::mt19937& rng) {
  KeyframeGraph g(GraphConfig{});
  g.AddFrame(0, s.T_ref0);
  g.SetFixed(0, true);
  g.AddFrame(5, s.T_ref1 * test::RandomPose(rng, 0.03, 0.02));
  g.AddFrame(10, s.T_cur * test::RandomPose(rng, 0.08, 0.05));
  EXPECT_EQ(g.AddEdge(0, 5, Matches(s.T_ref0, s.T_ref1, 150, rng), {}), 1);
  g.AddEdge(0, 10, Matches(s.T_ref0, s.T_cur, 150, rng), {});
  g.AddEdge(5, 10, Matches(s.T_ref1, s.T_cur, 150, rng), {});
  return g;
}

TEST(KeyframeGraph, RefinesTheCurrentFrameAgainstFixedAndFreeReferences) {
  std::mt19937 rng(70);
  const Scene s;
  KeyframeGraph g = MakeGraph(s, rng);
  const SolveReport report = g.Solve({10, 5});
  ASSERT_TRUE(report.usable) << report.message;
  EXPECT_EQ(report.residual_blocks, 3);
  EXPECT_LT(AngleDeg(g.Pose(10), s.T_cur), 0.1);
  EXPECT_LT((g.Pose(10).translation() - s.T_cur.translation()).norm(), 0.002);
  EXPECT_LT(AngleDeg(g.Pose(5), s.T_ref1), 0.1);
  EXPECT_EQ(g.Pose(0).Matrix(), s.T_ref0.Matrix());  // fixed
}

TEST(KeyframeGraph, AWindowMovesOnlyItsFrames) {
  std::mt19937 rng(71);
  const Scene s;
  KeyframeGraph g = MakeGraph(s, rng);
  const SE3 ref1_before = g.Pose(5);
  const SolveReport report = g.Solve({10});
  ASSERT_TRUE(report.usable) << report.message;
  EXPECT_EQ(report.residual_blocks, 2);  // the edges of frame 10; 0-5 is outside the window
  EXPECT_EQ(g.Pose(5).Matrix(), ref1_before.Matrix());
  // Against a perturbed reference the current frame settles between the two references' views
  // of it, not at the truth: the window held frame 5 where it was.
  EXPECT_GT(AngleDeg(g.Pose(10), s.T_cur), 0.0);
  EXPECT_LT(AngleDeg(g.Pose(10), s.T_cur), 3.0);
}

TEST(KeyframeGraph, EdgesBetweenKeyframesPersistUntilAKeyframeIsRemoved) {
  std::mt19937 rng(72);
  const Scene s;
  KeyframeGraph g = MakeGraph(s, rng);
  EXPECT_EQ(g.NumEdges(), 3u);
  EXPECT_EQ(g.RemoveEdges(10), 2u);  // the current frame's edges only
  EXPECT_TRUE(g.HasEdge(0, 5));
  EXPECT_TRUE(g.HasFrame(10));
  g.AddEdge(5, 10, Matches(s.T_ref1, s.T_cur, 50, rng), Matches(s.T_ref1, s.T_cur, 50, rng));
  EXPECT_EQ(g.NumEdges(), 3u);  // 0-5, and 5-10 as a feature and a dense factor
  EXPECT_EQ(g.RemoveFrame(5), 3u);
  EXPECT_FALSE(g.HasFrame(5));
  EXPECT_FALSE(g.HasEdge(0, 10));
  EXPECT_EQ(g.NumEdges(), 0u);
  EXPECT_EQ(g.NumFrames(), 2u);
  EXPECT_THROW(g.Solve({5}), std::invalid_argument);
  EXPECT_THROW(g.AddFrame(0, SE3()), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
