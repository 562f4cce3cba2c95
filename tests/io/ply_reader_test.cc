#include "ncslam/io/ply_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

const char kAsciiHeader[] =
    "ply\nformat ascii 1.0\ncomment made by hand\n"
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyReaderTest, AsciiQuadIsFanTriangulated) {
  TempDir dir;
  WriteFile(dir / "quad.ply",
            std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const Mesh mesh = ReadPly(dir / "quad.ply");
  ASSERT_EQ(mesh.NumVertices(), 4);
  ASSERT_EQ(mesh.NumTriangles(), 2);
  EXPECT_EQ(mesh.triangles.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(mesh.triangles.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(mesh.vertices.row(2), Eigen::RowVector3d(1, 1, 0));
}

// Big-endian bytes of a value.
template <typename T>
std::string BigEndian(T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  std::reverse(bytes, bytes + sizeof(T));  // the test machine is little-endian
  return std::string(bytes, sizeof(T));
}

TEST(PlyReaderTest, BigEndianDoublesFloatColoursAndSkippedElements) {
  TempDir dir;
  std::string data =
      "ply\r\nformat binary_big_endian 1.0\r\n"
      "element vertex 3\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
      "property float intensity\r\nproperty float red\r\nproperty float green\r\nproperty float "
      "blue\r\n"
      "element edge 1\r\nproperty int a\r\nproperty list uchar short b\r\n"
      "element face 1\r\nproperty uchar flags\r\nproperty list uint uint vertex_index\r\n"
      "end_header\r\n";
  const double xyz[3][3] = {{0.1, 0.2, 0.3}, {1.5, 0, 0}, {0, -2.25, 1e-9}};
  for (const auto& p : xyz) {
    for (double c : p) data += BigEndian(c);
    data += BigEndian(0.5f) + BigEndian(1.0f) + BigEndian(0.0f) + BigEndian(0.5f);
  }
  data +=
      BigEndian<int32_t>(7) + BigEndian<uint8_t>(2) + BigEndian<int16_t>(1) + BigEndian<int16_t>(2);
  data += BigEndian<uint8_t>(9) + BigEndian<uint32_t>(3) + BigEndian<uint32_t>(2) +
          BigEndian<uint32_t>(1) + BigEndian<uint32_t>(0);
  WriteFile(dir / "be.ply", data);
  const Mesh mesh = ReadPly(dir / "be.ply");
  ASSERT_EQ(mesh.NumVertices(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(mesh.vertices.row(i), Eigen::RowVector3d(xyz[i][0], xyz[i][1], xyz[i][2]));
    EXPECT_EQ(mesh.colors.row(i).cast<int>(), Eigen::RowVector3i(255, 0, 128));
  }
  ASSERT_EQ(mesh.NumTriangles(), 1);
  EXPECT_EQ(mesh.triangles.row(0), Eigen::RowVector3i(2, 1, 0));
}

TEST(PlyReaderTest, AsciiNormalsOfAnyTypeAreReadAsGiven) {
  TempDir dir;
  WriteFile(dir / "normals.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\n"
            "property double nz\nproperty float x\nproperty float y\nproperty float z\n"
            "property int ny\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float nx\nend_header\n"
            "1 0 0 0 0 10 20 30 0\n"
            "0.6 1 2 3 0 1 2 3 0.8\n"
            "0 -1 0 0 0 0 0 0 0\n");  // a zero normal: kept, not renormalised
  const Mesh mesh = ReadPly(dir / "normals.ply");
  ASSERT_EQ(mesh.NumVertices(), 3);
  ASSERT_TRUE(mesh.HasNormals());
  ASSERT_TRUE(mesh.HasColors());
  EXPECT_TRUE(mesh.IsPointCloud());
  EXPECT_EQ(mesh.normals.row(0), Eigen::RowVector3d(0, 0, 1));
  EXPECT_EQ(mesh.normals.row(1), Eigen::RowVector3d(0.8, 0, 0.6));
  EXPECT_EQ(mesh.normals.row(2), Eigen::RowVector3d(0, 0, 0));
  EXPECT_EQ(mesh.vertices.row(1), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(mesh.colors.row(0).cast<int>(), Eigen::RowVector3i(10, 20, 30));
}

TEST(PlyReaderTest, BinaryNormalsWithFaces) {
  TempDir dir;
  std::string data =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty double nx\nproperty short ny\n"
      "property float nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (const auto& p : xyz) {
    for (float c : p) data += BigEndian(c);
    data += BigEndian(0.25) + BigEndian<int16_t>(-1) + BigEndian(0.5f);
  }
  data +=
      BigEndian<uint8_t>(3) + BigEndian<int32_t>(0) + BigEndian<int32_t>(1) + BigEndian<int32_t>(2);
  WriteFile(dir / "be_normals.ply", data);
  const Mesh mesh = ReadPly(dir / "be_normals.ply");
  ASSERT_EQ(mesh.NumVertices(), 3);
  ASSERT_EQ(mesh.NumTriangles(), 1);
  ASSERT_TRUE(mesh.HasNormals());
  EXPECT_FALSE(mesh.HasColors());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(mesh.vertices.row(i), Eigen::RowVector3d(xyz[i][0], xyz[i][1], xyz[i][2]));
    EXPECT_EQ(mesh.normals.row(i), Eigen::RowVector3d(0.25, -1, 0.5));
  }
}

TEST(PlyReaderTest, WithoutNormalPropertiesThereAreNoNormals) {
  TempDir dir;
  WriteFile(dir / "quad.ply",
            std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_FALSE(ReadPly(dir / "quad.ply").HasNormals());
}

TEST(PlyReaderTest, CorruptFilesAreErrorsNamingTheFile) {
  TempDir dir;
  const std::string header(kAsciiHeader);
  const std::string binary_header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  const std::pair<std::string, std::string> cases[] = {
      {"", "does not start with 'ply'"},
      {"solid cube\n", "does not start with 'ply'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header"},  // hangs Assimp 5.2
      {"ply\nelement vertex 0\nend_header\n", "no format line"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n",
       "unknown property"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "no 'y'"},
      {header + "0 0 0\n1 0 0\n", "unexpected end of file"},
      {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 7\n", "index out of range"},
      {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 -3\n", "index -3 out of range"},
      {header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 1\n", "fewer than 3"},
      {header + "0 0 0\n1 0 nan\n1 1 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {header + "0 0 0\n1 0 zero\n1 1 0\n0 1 0\n3 0 1 2\n", "'zero' is not a number"},
      {binary_header + std::string(13, '\0'), "truncated"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float x\n"
       "end_header\n",
       "exceeds the data"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty float nx\nend_header\n0 0 0 1\n",
       "normals need all three of nx, ny, nz, found only 'nx'"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nproperty float nz\nproperty float ny\n"
       "end_header\n" +
           std::string(20, '\0'),
       "found only 'ny', 'nz'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
       "end_header\n0 0 0 1 nan 0\n",
       "normal has a non-finite"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::filesystem::path path = dir / ("bad" + std::to_string(i++) + ".ply");
    WriteFile(path, text);
    const std::string error = ErrorOf([&] { ReadPly(path); });
    EXPECT_TRUE(Contains(error, path.string()));
    EXPECT_TRUE(Contains(error, expected));
  }
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPly(dir / "absent.ply"); }), "not found"));
}

// Found while writing the fuzz target (tests/fuzz/ply_fuzzer.cc, whose UndefinedBehaviorSanitizer
// reports it): an ascii list length of nan was converted to size_t (undefined behaviour); 3.5
// was read as 3, a vertex index of 1.5 as 1.
TEST(PlyReaderTest, ListLengthsAndVertexIndicesMustBeWholeNumbers) {
  TempDir dir;
  const std::string body = std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  const std::pair<std::string, std::string> cases[] = {
      {body + "nan 0 1 2\n", "bad list length nan"},
      {body + "3.5 0 1 2\n", "bad list length 3.5"},
      {body + "3 0 1.5 2\n", "vertex index 1.5 out of range"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::filesystem::path path = dir / ("list" + std::to_string(i++) + ".ply");
    WriteFile(path, text);
    EXPECT_THROW(ReadPly(path), std::runtime_error);
    const std::string error = ErrorOf([&] { ReadPly(path); });
    EXPECT_TRUE(Contains(error, path.string()));
    EXPECT_TRUE(Contains(error, expected));
  }
}

// A list is read and dropped, so a coordinate, normal or colour given as one left the vertex
// values unset (uninitialised memory in the mesh).
TEST(PlyReaderTest, CoordinatesNormalsOrColoursGivenAsListsAreErrors) {
  TempDir dir;
  const std::string xy =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\n";
  const std::pair<std::string, std::string> cases[] = {
      {xy + "property list uchar float z\nend_header\n0 0 1 0\n", "'z' is a list"},
      {xy + "property float z\nproperty float nx\nproperty float ny\n"
            "property list uchar float nz\nend_header\n0 0 0 1 0 1 1\n",
       "'nz' is a list"},
      {xy + "property float z\nproperty uchar red\nproperty list uchar uchar green\n"
            "property uchar blue\nend_header\n0 0 0 1 1 2 3\n",
       "'green' is a list"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::filesystem::path path = dir / ("vertex" + std::to_string(i++) + ".ply");
    WriteFile(path, text);
    const std::string error = ErrorOf([&] { ReadPly(path); });
    EXPECT_TRUE(Contains(error, path.string()));
    EXPECT_TRUE(Contains(error, expected));
  }
}

}  // namespace
}  // namespace ncslam::io
