#include "ncslam/io/camera_io.h"

#include <gtest/gtest.h>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

TEST(CameraIoTest, RoundTrip) {
  TempDir dir;
  Eigen::Matrix3d K;
  K << 615.123456789, 0.0, 319.5, 0.0, 614.987654321, 239.25, 0.0, 0.0, 1.0;
  WriteCameraIntrinsics(dir / "cam_K.txt", K);
  EXPECT_EQ(ReadCameraIntrinsics(dir / "cam_K.txt"), K);
}

TEST(CameraIoTest, ReadsBundleSdfStyleFile) {
  TempDir dir;
  WriteFile(dir / "cam_K.txt",
            "3.195820007324218750e+02 0.000000000000000000e+00 3.202149847676955687e+02\n"
            "0.000000000000000000e+00 4.176708068847656250e+02 2.443486680871046701e+02\n"
            "0.000000000000000000e+00 0.000000000000000000e+00 1.000000000000000000e+00\n");
  const Eigen::Matrix3d K = ReadCameraIntrinsics(dir / "cam_K.txt");
  EXPECT_DOUBLE_EQ(K(0, 0), 319.582000732421875);
  EXPECT_DOUBLE_EQ(K(1, 2), 244.3486680871046701);
}

TEST(CameraIoTest, MalformedFilesNameTheFile) {
  TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {"600 0 320\n0 600 240\n", "found 6"},
      {"600 0 320\n0 600 240\n0 0 2\n", "last row of K must be 0 0 1"},
      {"600 0 320\n5 600 240\n0 0 1\n", "K(1,0) must be 0"},
      {"-600 0 320\n0 600 240\n0 0 1\n", "focal lengths must be in [1, 1e6] pixels"},
      {"1e-9 0 320\n0 1e-9 240\n0 0 1\n", "found fx=1e-09 fy=1e-09"},
      {"600 0 320\n0 nan 240\n0 0 1\n", "non-finite"},
  };
  for (const auto& [text, expected] : cases) {
    WriteFile(dir / "cam_K.txt", text);
    const std::string error = ErrorOf([&] { ReadCameraIntrinsics(dir / "cam_K.txt"); });
    EXPECT_TRUE(Contains(error, (dir / "cam_K.txt").string()));
    EXPECT_TRUE(Contains(error, expected));
  }
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadCameraIntrinsics(dir / "none.txt"); }), "not found"));
}

}  // namespace
}  // namespace ncslam::io
