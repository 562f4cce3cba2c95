#include "ncslam/io/pose_io.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/file_test_util.h"
#include "tests/test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

TEST(PoseIoTest, FileRoundTripIsExact) {
  TempDir dir;
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    const SE3 T = test::RandomPose(rng, 3.1, 10.0);
    WritePoseFile(dir / "pose.txt", T);
    const SE3 back = ReadPoseFile(dir / "pose.txt");
    EXPECT_EQ(back.translation(), T.translation());
    EXPECT_LT((back.Matrix() - T.Matrix()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(PoseIoTest, ReadsBundleSdfStyleFile) {
  TempDir dir;
  WriteFile(dir / "000000.txt",
            "0.000000000000000000e+00 -1.000000000000000000e+00 0.000000000000000000e+00 "
            "1.0e-01\n"
            "1.000000000000000000e+00 0.000000000000000000e+00 0.000000000000000000e+00 0\n"
            "0 0 1 0.75\n0 0 0 1\n");
  const SE3 T = ReadPoseFile(dir / "000000.txt");
  EXPECT_EQ(T.translation(), Eigen::Vector3d(0.1, 0.0, 0.75));
  EXPECT_LT((T * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0.1, 1.0, 0.75)).norm(), 1e-15);
}

TEST(PoseIoTest, MalformedFilesNameTheFileAndTheProblem) {
  TempDir dir;
  const std::string ok_rows = "1 0 0 0\n0 1 0 0\n0 0 1 1\n";
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  const Case cases[] = {
      {"short.txt", "1 0 0 0\n0 1 0 0\n0 0 1 1\n", "found 12"},
      {"long.txt", ok_rows + "0 0 0 1 7\n", "found 17"},
      {"empty.txt", "", "found 0"},
      {"word.txt", "1 0 0 0\n0 1 0 0\n0 0 1 x\n0 0 0 1\n", "'x' is not a number"},
      {"nan.txt", "1 0 0 0\n0 1 0 NaN\n0 0 1 1\n0 0 0 1\n", "non-finite"},
      {"inf.txt", "1 0 0 inf\n0 1 0 0\n0 0 1 1\n0 0 0 1\n", "non-finite"},
      {"lastrow.txt", ok_rows + "0 0 1 1\n", "last row"},
      {"scaled.txt", "1.1 0 0 0\n0 1 0 0\n0 0 1 1\n0 0 0 1\n", "not orthonormal"},
      {"sheared.txt", "1 0.2 0 0\n0 1 0 0\n0 0 1 1\n0 0 0 1\n", "not orthonormal"},
      {"mirror.txt", "1 0 0 0\n0 1 0 0\n0 0 -1 1\n0 0 0 1\n", "reflection"},
      {"far.txt", "1 0 0 0\n0 1 0 0\n0 0 1 1e200\n0 0 0 1\n", "translation of 1e+200 m, beyond"},
  };
  for (const Case& c : cases) {
    WriteFile(dir / c.name, c.text);
    const std::string error = ErrorOf([&] { ReadPoseFile(dir / c.name); });
    EXPECT_TRUE(Contains(error, (dir / c.name).string()));
    EXPECT_TRUE(Contains(error, c.expected));
  }
  const std::string missing = ErrorOf([&] { ReadPoseFile(dir / "absent.txt"); });
  EXPECT_TRUE(Contains(missing, "absent.txt: file not found"));
}

TEST(PoseIoTest, FileNames) {
  EXPECT_EQ(PoseFileName(0), "000000.txt");
  EXPECT_EQ(PoseFileName(12), "000012.txt");
  EXPECT_EQ(PoseFileName(1234567), "1234567.txt");
}

TEST(PoseIoTest, DirectoryRoundTrip) {
  TempDir dir;
  std::mt19937 rng(2);
  PoseMap poses;
  for (int frame : {0, 1, 2, 12, 999, 100000}) poses[frame] = test::RandomPose(rng, 3.0, 5.0);
  WritePoseDirectory(dir / "run" / "ob_in_cam", poses);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "ob_in_cam" / "000012.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "ob_in_cam" / "100000.txt"));
  const PoseMap back = ReadPoseDirectory(dir / "run" / "ob_in_cam");
  ASSERT_EQ(back.size(), poses.size());
  for (const auto& [frame, T] : poses) {
    ASSERT_EQ(back.count(frame), 1u) << frame;
    EXPECT_EQ(back.at(frame).translation(), T.translation());
    EXPECT_LT((back.at(frame).Matrix() - T.Matrix()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(PoseIoTest, DirectoryIgnoresOtherFilesButRejectsBadNames) {
  TempDir dir;
  const std::string identity = "1 0 0 0\n0 1 0 0\n0 0 1 1\n0 0 0 1\n";
  WriteFile(dir / "poses" / "000003.txt", identity);
  WriteFile(dir / "poses" / "README.md", "not a pose");
  EXPECT_EQ(ReadPoseDirectory(dir / "poses").size(), 1u);
  EXPECT_EQ(ReadPoseDirectory(dir / "poses").begin()->first, 3);

  WriteFile(dir / "poses" / "3.txt", identity);
  std::string error = ErrorOf([&] { ReadPoseDirectory(dir / "poses"); });
  EXPECT_TRUE(Contains(error, "frame 3 is given twice"));
  std::filesystem::remove(dir / "poses" / "3.txt");

  WriteFile(dir / "poses" / "frame_4.txt", identity);
  error = ErrorOf([&] { ReadPoseDirectory(dir / "poses"); });
  EXPECT_TRUE(Contains(error, "frame_4.txt: unexpected pose file name"));
  std::filesystem::remove(dir / "poses" / "frame_4.txt");

  WriteFile(dir / "poses" / "000005.txt", "1 0 0\n");
  error = ErrorOf([&] { ReadPoseDirectory(dir / "poses"); });
  EXPECT_TRUE(Contains(error, "000005.txt: expected 16 numbers"));
}

TEST(PoseIoTest, MissingDirectoryIsAnError) {
  TempDir dir;
  const std::string error = ErrorOf([&] { ReadPoseDirectory(dir / "nope"); });
  EXPECT_TRUE(Contains(error, "nope: pose directory not found"));
  EXPECT_THROW(WritePoseDirectory(dir / "d", {{-1, SE3()}}), std::runtime_error);
}

}  // namespace
}  // namespace ncslam::io
