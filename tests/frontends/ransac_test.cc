#include "ncslam/frontends/ransac.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/frontends/frontend_test_util.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// `inliers` matches of points of an object 3 m in front of camera i, seen in camera j through
// T_j_i with N(0, noise) on every coordinate, then `outliers` matches to random points.
std::vector<PointMatch> SyntheticMatches(const SE3& T_j_i, int inliers, int outliers, double noise,
                                         unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<PointMatch> matches;
  for (int k = 0; k < inliers + outliers; ++k) {
    PointMatch m;
    m.p_i = Eigen::Vector3d(u(rng), u(rng), 3.0 + 0.5 * u(rng));
    m.n_i = test::RandomUnit(rng);
    if (k < inliers) {
      m.p_j = T_j_i * m.p_i + Eigen::Vector3d(n(rng), n(rng), n(rng));
      m.n_j = T_j_i.rotation() * m.n_i;
    } else {
      m.p_j = Eigen::Vector3d(u(rng), u(rng), 3.0 + 0.5 * u(rng));
      m.n_j = test::RandomUnit(rng);
    }
    matches.push_back(m);
  }
  std::shuffle(matches.begin(), matches.end(), rng);  // inliers are not the first ones
  return matches;
}

int CountTrueInliers(const std::vector<PointMatch>& matches, const std::vector<int>& indices,
                     const SE3& T_j_i) {
  int count = 0;
  for (int m : indices) count += (T_j_i * matches[m].p_i - matches[m].p_j).norm() < 0.01 ? 1 : 0;
  return count;
}

TEST(RansacTest, RecoversAKnownPoseWithHalfOutliers) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const SE3 T_j_i = test::RandomPose(rng, 30.0 * kDeg, 0.5);
    const std::vector<PointMatch> matches = SyntheticMatches(T_j_i, 100, 100, 0.0005, trial);
    const RansacResult result = EstimateRigidTransformRansac(matches, RansacConfig{});
    ASSERT_TRUE(result.success) << trial;
    EXPECT_LT(RotationGeodesicDistance(result.T_j_i.rotation(), T_j_i.rotation()), 0.1 * kDeg);
    EXPECT_LT((result.T_j_i.translation() - T_j_i.translation()).norm(), 0.001);
    EXPECT_EQ(CountTrueInliers(matches, result.inliers, T_j_i), 100) << trial;
    EXPECT_LE(result.inliers.size(), 101u) << trial;  // a random outlier may fall within 7 cm
    EXPECT_TRUE(std::is_sorted(result.inliers.begin(), result.inliers.end()));
  }
}

TEST(RansacTest, IsDeterministicAndAdaptsItsIterations) {
  std::mt19937 rng(5);
  const SE3 T_j_i = test::RandomPose(rng, 0.3, 0.2);
  const std::vector<PointMatch> clean = SyntheticMatches(T_j_i, 90, 10, 0.001, 1);
  const RansacResult a = EstimateRigidTransformRansac(clean, RansacConfig{});
  const RansacResult b = EstimateRigidTransformRansac(clean, RansacConfig{});
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.T_j_i.Matrix(), b.T_j_i.Matrix());
  // 90% inliers: log(0.001) / log(1 - 0.9^3) = 6.3 samples suffice once one is found.
  EXPECT_LT(a.iterations, 50);
  const std::vector<PointMatch> hard = SyntheticMatches(T_j_i, 20, 180, 0.001, 2);
  RansacConfig config;
  config.max_iterations = 300;
  const RansacResult capped = EstimateRigidTransformRansac(hard, config);
  EXPECT_EQ(capped.iterations, 300);  // 10% inliers would need ~6900: the cap holds
}

TEST(RansacTest, NormalsRejectMatchesWithWrongNormals) {
  std::mt19937 rng(6);
  const SE3 T_j_i = test::RandomPose(rng, 0.3, 0.2);
  std::vector<PointMatch> matches = SyntheticMatches(T_j_i, 60, 0, 0.001, 3);
  for (int m = 0; m < 20; ++m) matches[m].n_j = -matches[m].n_j;  // right place, wrong normal
  const RansacResult points_only = EstimateRigidTransformRansac(matches, RansacConfig{});
  EXPECT_EQ(points_only.inliers.size(), 60u);
  RansacConfig config;
  config.max_normal_angle = 30.0 * kDeg;
  const RansacResult with_normals = EstimateRigidTransformRansac(matches, config);
  ASSERT_TRUE(with_normals.success);
  EXPECT_EQ(with_normals.inliers.size(), 40u);
  EXPECT_EQ(with_normals.inliers.front(), 20);
}

TEST(RansacTest, FailsWithoutEnoughOrWithDegenerateMatches) {
  std::mt19937 rng(7);
  const SE3 T_j_i = test::RandomPose(rng, 0.3, 0.2);
  EXPECT_FALSE(EstimateRigidTransformRansac(SyntheticMatches(T_j_i, 2, 0, 0.0, 1), {}).success);
  // All points on one line: the rotation about it is unknown.
  std::vector<PointMatch> line;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d p(0.1 * k, 0.05 * k, 3.0);
    line.push_back(
        {p, Eigen::Vector3d::UnitZ(), T_j_i * p, T_j_i.rotation() * Eigen::Vector3d::UnitZ()});
  }
  EXPECT_FALSE(EstimateRigidTransformRansac(line, {}).success);
  RansacConfig bad;
  bad.confidence = 1.0;
  EXPECT_THROW(EstimateRigidTransformRansac(line, bad), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
