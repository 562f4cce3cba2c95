#include "ncslam/io/symmetry_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

const char kHalfTurnX[] = "1 0 0 0\n0 -1 0 0\n0 0 -1 0\n0 0 0 1\n";
const char kIdentity[] = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";

TEST(SymmetryIoTest, IdentityIsImpliedAndNotDuplicated) {
  TempDir dir;
  WriteFile(dir / "s.txt", std::string("# half-turn about X\n") + kHalfTurnX);
  std::vector<SE3> candidates = ReadSymmetries(dir / "s.txt");
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_TRUE(candidates[0].Matrix().isIdentity(0.0));
  EXPECT_NEAR(candidates[1].rotation().angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))),
              0.0, 1e-12);

  WriteFile(dir / "s.txt", std::string(kIdentity) + kHalfTurnX);
  EXPECT_EQ(ReadSymmetries(dir / "s.txt").size(), 2u);
  WriteFile(dir / "s.txt", "# no symmetry\n");
  EXPECT_EQ(ReadSymmetries(dir / "s.txt").size(), 1u);
}

TEST(SymmetryIoTest, SequenceWithoutFileHasOnlyIdentity) {
  TempDir dir;
  EXPECT_EQ(ReadSequenceSymmetries(dir.path()).size(), 1u);
  WriteFile(dir / "model" / "symmetries.txt", kHalfTurnX);
  EXPECT_EQ(ReadSequenceSymmetries(dir.path()).size(), 2u);
}

TEST(SymmetryIoTest, RoundTrip) {
  TempDir dir;
  const std::vector<SE3> candidates = {
      SE3::Identity(),
      SE3(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())),
          Eigen::Vector3d::Zero()),
      SE3(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())),
          Eigen::Vector3d(0.01, 0, 0))};
  WriteSymmetries(dir / "s.txt", candidates);
  const std::vector<SE3> back = ReadSymmetries(dir / "s.txt");
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_LT((back[i].Matrix() - candidates[i].Matrix()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(SymmetryIoTest, MalformedFilesNameTheFileAndMatrix) {
  TempDir dir;
  WriteFile(dir / "s.txt", std::string(kHalfTurnX) + "1 0 0\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadSymmetries(dir / "s.txt"); }),
                       "multiple of 16 numbers), found 19"));
  WriteFile(dir / "s.txt", std::string(kHalfTurnX) + "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  const std::string error = ErrorOf([&] { ReadSymmetries(dir / "s.txt"); });
  EXPECT_TRUE(Contains(error, (dir / "s.txt").string() + ": matrix 2: not a rigid transform"));
  WriteFile(dir / "model" / "symmetries.txt", "nan");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadSequenceSymmetries(dir.path()); }), "non-finite"));
}

}  // namespace
}  // namespace ncslam::io
