#include "ncslam/io/matrix_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

// Runs f, which must throw std::runtime_error whose message contains every given fragment.
template <typename F>
void ExpectErrorMentions(F f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    for (const std::string& fragment : fragments) EXPECT_TRUE(Contains(e.what(), fragment));
  }
}

TEST(MatrixTextTest, ReadsNumbersAcrossLinesAndSkipsComments) {
  TempDir dir;
  WriteFile(dir / "m.txt", "# header\n1 2.5e-3\t-3\n\n  4 # trailing\r\n5\n");
  EXPECT_EQ(ReadNumbers(dir / "m.txt"), (std::vector<double>{1, 2.5e-3, -3, 4, 5}));
}

TEST(MatrixTextTest, BadNumbersNameFileAndLine) {
  TempDir dir;
  WriteFile(dir / "word.txt", "1 2\n3 abc\n");
  ExpectErrorMentions([&] { ReadNumbers(dir / "word.txt"); },
                      {(dir / "word.txt").string(), "line 2", "'abc' is not a number"});
  WriteFile(dir / "nan.txt", "1 nan 3\n");
  ExpectErrorMentions([&] { ReadNumbers(dir / "nan.txt"); }, {"nan.txt", "non-finite"});
  WriteFile(dir / "inf.txt", "-inf\n");
  ExpectErrorMentions([&] { ReadNumbers(dir / "inf.txt"); }, {"inf.txt", "non-finite"});
  WriteFile(dir / "overflow.txt", "1e999\n");
  ExpectErrorMentions([&] { ReadNumbers(dir / "overflow.txt"); }, {"overflow.txt", "non-finite"});
  WriteFile(dir / "glued.txt", "1.0.0\n");
  ExpectErrorMentions([&] { ReadNumbers(dir / "glued.txt"); }, {"glued.txt", "not a number"});
}

TEST(MatrixTextTest, MissingFileAndDirectoryAreErrors) {
  TempDir dir;
  ExpectErrorMentions([&] { ReadTextFile(dir / "absent.txt"); }, {"absent.txt", "not found"});
  ExpectErrorMentions([&] { ReadTextFile(dir.path()); }, {"is a directory"});
  ExpectErrorMentions([&] { WriteTextFile(dir / "no" / "such" / "dir.txt", "x"); },
                      {"dir.txt", "cannot be written"});
}

TEST(MatrixTextTest, FormatExactRoundTrips) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-17, 6.02214076e23, std::nextafter(1.0, 2.0)}) {
    EXPECT_EQ(std::strtod(FormatExact(x).c_str(), nullptr), x) << FormatExact(x);
  }
  EXPECT_EQ(FormatExact(0.1), "0.1");
}

TEST(MatrixTextTest, RigidTransformChecks) {
  const double identity[16] = {1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
  EXPECT_EQ(RigidTransformFromRowMajor(identity, "m").translation(), Eigen::Vector3d(1, 2, 3));
  const double scaled[16] = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  ExpectErrorMentions([&] { RigidTransformFromRowMajor(scaled, "pose.txt"); },
                      {"pose.txt", "orthonormal"});
  const double mirror[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  ExpectErrorMentions([&] { RigidTransformFromRowMajor(mirror, "pose.txt"); }, {"reflection"});
  const double projective[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0.5, 1};
  ExpectErrorMentions([&] { RigidTransformFromRowMajor(projective, "pose.txt"); }, {"last row"});
}

}  // namespace
}  // namespace ncslam::io
