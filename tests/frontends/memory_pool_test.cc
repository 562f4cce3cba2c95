#include "ncslam/frontends/memory_pool.h"

#include <gtest/gtest.h>

namespace ncslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A target `range` metres in front of a camera turned by `angle_deg` about the target's y axis
// (the camera orbits the target: T_cam_srf rotates, the target stays on the optical axis).
SE3 Orbit(double angle_deg, double range) {
  return SE3(SO3Exp(Eigen::Vector3d(0, angle_deg * kDeg, 0)), Eigen::Vector3d(0, 0, range));
}

// A keyframe whose sparse cloud is a plate facing its camera.
std::shared_ptr<Keyframe> MakeKeyframe(int index, const SE3& T_cam_srf) {
  auto kf = std::make_shared<Keyframe>();
  kf->frame_index = index;
  kf->T_cam_srf = T_cam_srf;
  for (int u = -2; u <= 2; ++u) {
    for (int v = -2; v <= 2; ++v) {
      kf->p_cam.push_back(T_cam_srf * Eigen::Vector3d(0.1 * u, 0.1 * v, 0.0));
      kf->n_cam.push_back(-Eigen::Vector3d::UnitZ());  // towards the camera
    }
  }
  return kf;
}

TEST(MemoryPool, KeyframeRulesUseRelativeMeasures) {
  MemoryPoolConfig config;
  config.keyframe_rotation_deg = 10.0;
  config.keyframe_displacement_ratio = 0.1;
  for (double range : {40.0, 3.0}) {
    MemoryPool pool(config);
    EXPECT_TRUE(pool.ShouldInsert(Orbit(0, range)));
    pool.Insert(MakeKeyframe(0, Orbit(0, range)));
    EXPECT_FALSE(pool.ShouldInsert(Orbit(4, range)));
    EXPECT_TRUE(pool.ShouldInsert(Orbit(11, range)));
    // A sideways camera move of 5% of the range is not enough, 15% is, at any range.
    const SE3 side5(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.05 * range, 0, range));
    const SE3 side15(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.15 * range, 0, range));
    EXPECT_FALSE(pool.ShouldInsert(side5)) << range;
    EXPECT_TRUE(pool.ShouldInsert(side15)) << range;
  }
}

TEST(MemoryPool, SelectsVisibleKeyframesClosestInRotation) {
  MemoryPool pool(MemoryPoolConfig{});
  for (int k = 0; k < 12; ++k) pool.Insert(MakeKeyframe(k, Orbit(30.0 * k, 5.0)));
  // From 65 degrees: the plates of 30, 60, 90 face it; 180 degrees away does not.
  const auto selected = pool.Select(Orbit(65, 5.0), 3);
  ASSERT_EQ(selected.size(), 3u);
  EXPECT_EQ(selected[0]->frame_index, 2);  // 60 degrees: 5 away
  EXPECT_EQ(selected[1]->frame_index, 3);  // 90: 25 away
  EXPECT_EQ(selected[2]->frame_index, 1);  // 30: 35 away
  EXPECT_GT(pool.VisibleFraction(*pool.keyframes()[2], Orbit(65, 5.0)), 0.9);
  EXPECT_EQ(pool.VisibleFraction(*pool.keyframes()[8], Orbit(65, 5.0)), 0.0);  // 240 degrees
  // Only the visible ones are offered, however many are asked for.
  for (const auto& kf : pool.Select(Orbit(65, 5.0), 12)) {
    EXPECT_GT(pool.VisibleFraction(*kf, Orbit(65, 5.0)), 0.3) << kf->frame_index;
  }
}

TEST(MemoryPool, BoundedAndKeepsTheAnchor) {
  MemoryPoolConfig config;
  config.max_keyframes = 5;
  MemoryPool pool(config);
  pool.Insert(MakeKeyframe(0, Orbit(0, 5.0)));
  // Two near-duplicates of 40 degrees among spread-out views: one of them goes first.
  const double angles[] = {40, 80, 120, 41, 160};
  int evicted = -1;
  for (int k = 0; k < 5; ++k) evicted = pool.Insert(MakeKeyframe(k + 1, Orbit(angles[k], 5.0)));
  EXPECT_EQ(pool.size(), 5);
  EXPECT_TRUE(evicted == 1 || evicted == 4) << evicted;
  EXPECT_EQ(pool.anchor().frame_index, 0);
  EXPECT_EQ(pool.last().frame_index, 5);
  for (int k = 6; k < 30; ++k) pool.Insert(MakeKeyframe(k, Orbit(7.0 * k, 5.0)));
  EXPECT_EQ(pool.size(), 5);
  EXPECT_EQ(pool.anchor().frame_index, 0);
  EXPECT_THROW(MemoryPool(MemoryPoolConfig{10, 0.1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam
