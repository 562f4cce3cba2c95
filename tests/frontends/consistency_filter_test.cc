#include "ncslam/frontends/consistency_filter.h"

#include <gtest/gtest.h>

#include <random>

#include "ncslam/frontends/ransac.h"
#include "tests/frontends/frontend_test_util.h"
#include "tests/test_util.h"

namespace ncslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A flat, left-right symmetric panel (a solar array, a bus face) in the object frame: points
// (x, y, 0), |x| in [0.3, 1.5], |y| <= 1, normal +z. Its mirror image M: x -> -x looks the
// same, so descriptors happily match a point to its mirror twin. In 3D the mirrored matches
// keep every distance and normal angle (M is an isometry) and, the panel being flat, even fit
// a rigid motion: turning the panel over (M q = Rot_y(pi) q for z = 0), which flips the
// normals. Their handedness is reversed.
struct SymmetricScene {
  SE3 T_i_obj, T_j_obj;
  std::vector<PointMatch> correct, mirrored, random;

  SymmetricScene(int n_correct, int n_mirrored, int n_random, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), x_abs(0.3, 1.5);
    std::normal_distribution<double> noise(0.0, 0.002);
    // The panel 5 m in front of camera i, facing it; camera j moved by a 10 degree turn.
    T_i_obj = SE3(SO3Exp(Eigen::Vector3d(M_PI, 0.1, 0.0)), Eigen::Vector3d(0.1, -0.2, 5.0));
    T_j_obj = SE3(SO3Exp(Eigen::Vector3d(0.05, 10.0 * kDeg, 0.1)), Eigen::Vector3d(0.2, 0.0, 0.3)) *
              T_i_obj;
    const Eigen::Vector3d n_obj = Eigen::Vector3d::UnitZ();
    auto sample = [&]() {
      return Eigen::Vector3d((u(rng) < 0 ? -1 : 1) * x_abs(rng), u(rng), 0.0);
    };
    auto noisy_normal = [&](const Eigen::Vector3d& n) {
      return (n + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * 15.0).normalized();
    };
    auto noisy = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector3d(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    };
    for (int k = 0; k < n_correct + n_mirrored; ++k) {
      const Eigen::Vector3d q = sample();
      const Eigen::Vector3d q_j = k < n_correct ? q : Eigen::Vector3d(-q.x(), q.y(), q.z());
      PointMatch m{noisy(T_i_obj * q), noisy_normal(T_i_obj.rotation() * n_obj),
                   noisy(T_j_obj * q_j), noisy_normal(T_j_obj.rotation() * n_obj)};
      (k < n_correct ? correct : mirrored).push_back(m);
    }
    for (int k = 0; k < n_random; ++k) {
      random.push_back({T_i_obj * sample(), T_i_obj.rotation() * n_obj, T_j_obj * sample(),
                        T_j_obj.rotation() * n_obj});
    }
  }
  SE3 T_j_i() const { return T_j_obj * T_i_obj.Inverse(); }
  // correct, then mirrored, then random.
  std::vector<PointMatch> All() const {
    std::vector<PointMatch> all = correct;
    all.insert(all.end(), mirrored.begin(), mirrored.end());
    all.insert(all.end(), random.begin(), random.end());
    return all;
  }
  int Kind(int index) const {  // 0 correct, 1 mirrored, 2 random
    const int c = static_cast<int>(correct.size()), m = static_cast<int>(mirrored.size());
    return index < c ? 0 : index < c + m ? 1 : 2;
  }
};

double RotationErrorDeg(const SE3& a, const SE3& b) {
  return RotationGeodesicDistance(a.rotation(), b.rotation()) / kDeg;
}

TEST(ConsistencyFilterTest, PairTestsAcceptRigidAndRejectDeformedPairs) {
  const SymmetricScene scene(2, 0, 0, 1);
  const ConsistencyFilterConfig config;
  EXPECT_TRUE(PairConsistent(scene.correct[0], scene.correct[1], config));
  PointMatch stretched = scene.correct[1];
  stretched.p_j += 0.2 * (stretched.p_j - scene.correct[0].p_j).normalized();
  EXPECT_FALSE(PairConsistent(scene.correct[0], stretched, config));
  PointMatch bent = scene.correct[1];
  bent.n_j =
      (SO3Exp(Eigen::Vector3d(0.0, 0.0, 0.0) + 60.0 * kDeg * Eigen::Vector3d::UnitX()) * bent.n_j);
  EXPECT_FALSE(PairConsistent(scene.correct[0], bent, config));
  ConsistencyFilterConfig distances_only = config;
  distances_only.use_normals = false;
  EXPECT_TRUE(PairConsistent(scene.correct[0], bent, distances_only));
}

TEST(ConsistencyFilterTest, HandednessFlipsUnderReflection) {
  const SymmetricScene scene(0, 3, 0, 2);
  const auto [h_i, h_j] = Handedness(scene.mirrored[0], scene.mirrored[1], scene.mirrored[2]);
  EXPECT_GT(std::abs(h_i), 0.1);
  EXPECT_NEAR(h_i, -h_j, 0.05);
  const SymmetricScene rigid(3, 0, 0, 2);
  const auto [r_i, r_j] = Handedness(rigid.correct[0], rigid.correct[1], rigid.correct[2]);
  EXPECT_NEAR(r_i, r_j, 0.05);
}

TEST(ConsistencyFilterTest, KeepsTheRigidSetAmongRandomOutliers) {
  const SymmetricScene scene(60, 0, 140, 3);
  const std::vector<PointMatch> all = scene.All();
  const ConsistencyFilterResult result = FilterConsistentMatches(all, ConsistencyFilterConfig{});
  int kept_correct = 0;
  for (int k : result.kept) kept_correct += scene.Kind(k) == 0 ? 1 : 0;
  EXPECT_GE(kept_correct, 57);
  EXPECT_LE(static_cast<int>(result.kept.size()) - kept_correct, 2);
  EXPECT_TRUE(std::is_sorted(result.kept.begin(), result.kept.end()));
}

// The case the filter exists for: more matches to the mirror twins than correct ones.
TEST(ConsistencyFilterTest, RejectsMirroredMatchesThatFoolRansac) {
  const SymmetricScene scene(40, 70, 30, 4);
  const std::vector<PointMatch> all = scene.All();

  // RANSAC on points alone is fooled: the mirrored majority fits "the panel turned over".
  const RansacResult fooled = EstimateRigidTransformRansac(all, RansacConfig{});
  ASSERT_TRUE(fooled.success);
  EXPECT_GT(RotationErrorDeg(fooled.T_j_i, scene.T_j_i()), 170.0);
  int fooled_mirrored = 0;
  for (int k : fooled.inliers) fooled_mirrored += scene.Kind(k) == 1 ? 1 : 0;
  EXPECT_GE(fooled_mirrored, 65);

  // Pairwise tests alone keep the mirrored majority: reflections preserve them.
  ConsistencyFilterConfig no_handedness;
  no_handedness.check_handedness = false;
  const ConsistencyFilterResult pairwise = FilterConsistentMatches(all, no_handedness);
  int pairwise_mirrored = 0;
  for (int k : pairwise.kept) pairwise_mirrored += scene.Kind(k) == 1 ? 1 : 0;
  EXPECT_GE(pairwise_mirrored, 65);

  // With the handedness test the correct set is kept and the mirrored one dropped.
  const ConsistencyFilterResult filtered = FilterConsistentMatches(all, ConsistencyFilterConfig{});
  int kept[3] = {0, 0, 0};
  for (int k : filtered.kept) ++kept[scene.Kind(k)];
  EXPECT_GE(kept[0], 38);
  EXPECT_LE(kept[1], 2);
  EXPECT_LE(kept[2], 2);

  // RANSAC on the filtered matches finds the true motion.
  std::vector<PointMatch> kept_matches;
  for (int k : filtered.kept) kept_matches.push_back(all[k]);
  const RansacResult right = EstimateRigidTransformRansac(kept_matches, RansacConfig{});
  ASSERT_TRUE(right.success);
  EXPECT_LT(RotationErrorDeg(right.T_j_i, scene.T_j_i()), 0.5);
  EXPECT_LT((right.T_j_i.translation() - scene.T_j_i().translation()).norm(), 0.01);
}

TEST(ConsistencyFilterTest, BoundedCostForFiveHundredCandidates) {
  const SymmetricScene scene(150, 100, 250, 5);
  const ConsistencyFilterResult result =
      FilterConsistentMatches(scene.All(), ConsistencyFilterConfig{});
  EXPECT_LE(result.seeds_tried, ConsistencyFilterConfig{}.max_seeds);
  int kept_correct = 0;
  for (int k : result.kept) kept_correct += scene.Kind(k) == 0 ? 1 : 0;
  EXPECT_GE(kept_correct, 140);
}

TEST(ConsistencyFilterTest, EdgeCasesAndBadConfig) {
  EXPECT_TRUE(FilterConsistentMatches({}, ConsistencyFilterConfig{}).kept.empty());
  const SymmetricScene scene(1, 0, 0, 6);
  EXPECT_EQ(FilterConsistentMatches(scene.correct, ConsistencyFilterConfig{}).kept,
            std::vector<int>{0});
  ConsistencyFilterConfig bad;
  bad.num_anchors = 1;
  EXPECT_THROW(FilterConsistentMatches(scene.correct, bad), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
