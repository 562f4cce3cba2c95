#include "ncslam/frontends/pose_graph.h"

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

TEST(PoseGraph, RefinesTheCurrentFrameAgainstFixedAndFreeReferences) {
  std::mt19937 rng(70);
  const SE3 T_cur(SO3Exp(Eigen::Vector3d(0.1, 0.5, 0.0)), Eigen::Vector3d(0.1, 0.0, 5.0));
  const SE3 T_ref0(SO3Exp(Eigen::Vector3d(0.0, 0.2, 0.0)), Eigen::Vector3d(0.0, 0.0, 5.2));
  const SE3 T_ref1(SO3Exp(Eigen::Vector3d(0.05, 0.35, 0.0)), Eigen::Vector3d(0.05, 0.0, 5.1));
  std::vector<GraphVertex> vertices = {{10, T_cur * test::RandomPose(rng, 0.08, 0.05), false},
                                       {0, T_ref0, true},
                                       {5, T_ref1 * test::RandomPose(rng, 0.03, 0.02), false}};
  std::vector<GraphEdge> edges = {{1, 0, Matches(T_ref0, T_cur, 150, rng)},
                                  {2, 0, Matches(T_ref1, T_cur, 150, rng)},
                                  {1, 2, Matches(T_ref0, T_ref1, 150, rng)}};
  const PoseGraphResult result = OptimizePoseGraph(vertices, edges, GraphConfig{});
  ASSERT_TRUE(result.report.usable) << result.report.message;
  EXPECT_EQ(result.report.residual_blocks, 3);
  EXPECT_LT(RotationGeodesicDistance(result.T_cam_srf[0].rotation(), T_cur.rotation()),
            0.1 * M_PI / 180);
  EXPECT_LT((result.T_cam_srf[0].translation() - T_cur.translation()).norm(), 0.002);
  EXPECT_LT(RotationGeodesicDistance(result.T_cam_srf[2].rotation(), T_ref1.rotation()),
            0.1 * M_PI / 180);
  EXPECT_EQ(result.T_cam_srf[1].Matrix(), T_ref0.Matrix());  // fixed
}

TEST(PoseGraph, RejectsAFreeGaugeAndBadEdges) {
  std::vector<GraphVertex> vertices = {{0, SE3(), false}, {1, SE3(), false}};
  EXPECT_THROW(OptimizePoseGraph(vertices, {}, GraphConfig{}), std::invalid_argument);
  vertices[1].fixed = true;
  EXPECT_THROW(OptimizePoseGraph(vertices, {{0, 2, {}}}, GraphConfig{}), std::invalid_argument);
  EXPECT_NO_THROW(OptimizePoseGraph(vertices, {{0, 1, {}}}, GraphConfig{}));
}

}  // namespace
}  // namespace ncslam
