#include "ncslam/sim/trajectory.h"

#include <gtest/gtest.h>

namespace ncslam::sim {
namespace {

const PinholeCamera kCamera = PinholeCamera::FromFov(640, 480, 50.0 * M_PI / 180.0);

Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) {
  const Eigen::Vector3d uvw = kCamera.K * p_cam;
  return uvw.head<2>() / uvw.z();
}

TEST(Trajectory, ConstantSpinWithoutChaserMotion) {
  TrajectorySpec spec;
  spec.frames = 50;
  spec.spin_rate_deg_s = 6.0;
  const auto frames = MakeTrajectory(spec, kCamera, 3);
  ASSERT_EQ(frames.size(), 50u);
  for (size_t k = 1; k < frames.size(); ++k) {
    const double step = RotationGeodesicDistance(frames[k - 1].T_cam_obj.rotation(),
                                                 frames[k].T_cam_obj.rotation());
    EXPECT_NEAR(step, 6.0 * M_PI / 180.0 / 30.0, 1e-9);
    EXPECT_NEAR(frames[k].T_cam_obj.translation().norm(), 10.0, 1e-9);
    // The target centre is on the optical axis, in front of the camera.
    EXPECT_NEAR(frames[k].T_cam_obj.translation().z(), 10.0, 1e-9);
    EXPECT_NEAR(frames[k].time_s, k / 30.0, 1e-12);
  }
}

TEST(Trajectory, ApproachIsGeometricAndFlyAroundTurnsTheLineOfSight) {
  TrajectorySpec spec;
  spec.frames = 101;
  spec.start_range = 40.0;
  spec.end_range = 10.0;
  spec.flyaround_rate_deg_s = 3.0;
  spec.spin_rate_deg_s = 0.0;
  const auto frames = MakeTrajectory(spec, kCamera, 4);
  EXPECT_NEAR(frames.front().range, 40.0, 1e-9);
  EXPECT_NEAR(frames.back().range, 10.0, 1e-9);
  EXPECT_NEAR(frames[50].range, 20.0, 1e-9);  // geometric mean half way
  // With a still target, the camera's rotation relative to it changes at the fly-around rate.
  const double turned = RotationGeodesicDistance(frames.front().T_cam_obj.rotation(),
                                                 frames.back().T_cam_obj.rotation());
  EXPECT_NEAR(turned, 3.0 * M_PI / 180.0 * 100.0 / 30.0, 1e-6);
  // The sun direction is fixed in the world: in the camera it turns with the camera.
  EXPECT_NEAR(frames.front().sun_direction_cam.norm(), 1.0, 1e-12);
}

TEST(Trajectory, AccelerationChangesAreBoundedByTheSpinCap) {
  TrajectorySpec spec;
  spec.frames = 300;
  spec.spin_rate_deg_s = 5.0;
  spec.max_spin_rate_deg_s = 12.0;
  spec.accel_changes_per_s = 2.0;
  spec.max_accel_deg_s2 = 10.0;
  const auto frames = MakeTrajectory(spec, kCamera, 5);
  double max_step = 0.0, min_step = 1e9;
  for (size_t k = 1; k < frames.size(); ++k) {
    const double step = RotationGeodesicDistance(frames[k - 1].T_cam_obj.rotation(),
                                                 frames[k].T_cam_obj.rotation());
    max_step = std::max(max_step, step);
    min_step = std::min(min_step, step);
  }
  EXPECT_LE(max_step, 12.0 * M_PI / 180.0 / 30.0 + 1e-9);
  EXPECT_GT(max_step - min_step, 0.5 * M_PI / 180.0 / 30.0);  // the rate really changes
}

TEST(Trajectory, PointingSwingMovesTheTargetTowardsTheBorder) {
  TrajectorySpec spec;
  spec.frames = 120;
  spec.pointing_swing = 0.9;
  spec.pointing_period_s = 4.0;
  const auto frames = MakeTrajectory(spec, kCamera, 6);
  double max_offset = 0.0;
  for (const auto& f : frames) {
    max_offset = std::max(max_offset, std::abs(Project(f.T_cam_obj.translation()).x() - 319.5));
  }
  EXPECT_GT(max_offset, 0.85 * 320.0);
  EXPECT_LT(max_offset, 0.95 * 320.0);
}

TEST(Trajectory, DeterministicFromSeed) {
  TrajectorySpec spec;
  spec.accel_changes_per_s = 1.0;
  spec.max_accel_deg_s2 = 5.0;
  const auto a = MakeTrajectory(spec, kCamera, 9), b = MakeTrajectory(spec, kCamera, 9),
             c = MakeTrajectory(spec, kCamera, 10);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].T_cam_obj.Matrix(), b[k].T_cam_obj.Matrix());
  }
  EXPECT_NE(a[5].T_cam_obj.Matrix(), c[5].T_cam_obj.Matrix());
  spec.frames = 0;
  EXPECT_THROW(MakeTrajectory(spec, kCamera, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::sim
