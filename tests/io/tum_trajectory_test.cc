#include "ncslam/io/tum_trajectory.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "tests/file_test_util.h"
#include "tests/test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

TEST(TumTrajectoryTest, WritesTheCameraInTheTargetFrame) {
  TempDir dir;
  // Target 2 m in front of the camera, not rotated: the camera is at z = -2 in the target frame.
  const PoseMap T_cam_obj = {{0, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 2))},
                             {15, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 2))}};
  WriteTumTrajectory(dir / "trajectory_tum.txt", T_cam_obj, 30.0);
  std::istringstream lines(test::ReadFile(dir / "trajectory_tum.txt"));
  std::string header, first, second, extra;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(header[0], '#');
  EXPECT_EQ(first, "0 0 0 -2 0 0 0 1");
  EXPECT_EQ(second, "0.5 -1 0 -2 0 0 0 1");
  EXPECT_FALSE(std::getline(lines, extra));
}

TEST(TumTrajectoryTest, RoundTrip) {
  TempDir dir;
  std::mt19937 rng(3);
  PoseMap T_cam_obj;
  for (int k = 0; k < 50; k += 1 + k % 3) T_cam_obj[k] = test::RandomPose(rng, 3.0, 4.0);
  WriteTumTrajectory(dir / "t.txt", T_cam_obj, 30.0);
  const std::vector<TumPose> trajectory = ReadTumTrajectory(dir / "t.txt");
  ASSERT_EQ(trajectory.size(), T_cam_obj.size());
  const PoseMap back = TumToPoseMap(trajectory, 30.0);
  ASSERT_EQ(back.size(), T_cam_obj.size());
  auto it = T_cam_obj.begin();
  for (const auto& [frame, T] : back) {
    EXPECT_EQ(frame, it->first);
    EXPECT_LT((T.Matrix() - it->second.Matrix()).cwiseAbs().maxCoeff(), 1e-14);
    ++it;
  }
}

TEST(TumTrajectoryTest, MalformedLinesNameFileAndLine) {
  TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {"# ok\n0 0 0 0 0 0 0 1\n1 2 3\n", "line 3: expected 8 numbers"},
      {"0 0 0 0 0 0 0 one\n", "line 1: 'one' is not a finite number"},
      {"0 0 0 nan 0 0 0 1\n", "line 1: 'nan' is not a finite number"},
      {"0 0 0 0 0 0 0 2\n", "line 1: quaternion norm 2 is not 1"},
      {"1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", "line 2: timestamps decrease"},
  };
  for (const auto& [text, expected] : cases) {
    WriteFile(dir / "t.txt", text);
    const std::string error = ErrorOf([&] { ReadTumTrajectory(dir / "t.txt"); });
    EXPECT_TRUE(Contains(error, (dir / "t.txt").string()));
    EXPECT_TRUE(Contains(error, expected));
  }
  EXPECT_THROW(WriteTumTrajectory(dir / "t.txt", {}, 0.0), std::runtime_error);
}

TEST(TumTrajectoryTest, TimestampsMustFallOnFrames) {
  TumPose pose;
  pose.timestamp = 0.05;  // 1.5 frames at 30 fps
  EXPECT_TRUE(Contains(ErrorOf([&] { TumToPoseMap({pose}, 30.0); }), "not a frame time"));
  pose.timestamp = 0.1;
  EXPECT_EQ(TumToPoseMap({pose}, 30.0).begin()->first, 3);
  EXPECT_TRUE(Contains(ErrorOf([&] { TumToPoseMap({pose, pose}, 30.0); }), "two poses"));
}

}  // namespace
}  // namespace ncslam::io
