#include "ncslam/io/ply_writer.h"

#include <gtest/gtest.h>

#include "ncslam/eval/primitive_meshes.h"
#include "ncslam/io/ply_reader.h"
#include "tests/file_test_util.h"

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;

Mesh ColouredSphere() {
  Mesh mesh = eval::MakeIcosphere(0.75, 2);
  mesh.colors.resize(mesh.NumVertices(), 3);
  for (int i = 0; i < mesh.NumVertices(); ++i) {
    mesh.colors.row(i) << static_cast<uint8_t>(i % 256), static_cast<uint8_t>(255 - i % 256),
        static_cast<uint8_t>(7 * i % 256);
  }
  return mesh;
}

// The sphere with its outward unit normals, one of them zero (written and read as given).
Mesh ColouredSphereWithNormals() {
  Mesh mesh = ColouredSphere();
  mesh.normals = mesh.vertices.rowwise().normalized();
  mesh.normals.row(5).setZero();
  return mesh;
}

void ExpectSameMesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.NumVertices(), b.NumVertices());
  EXPECT_LT((a.vertices - b.vertices).cwiseAbs().maxCoeff(), 1e-7);  // stored as float
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.colors, b.colors);
  ASSERT_EQ(a.normals.rows(), b.normals.rows());
  if (a.HasNormals()) {
    EXPECT_LT((a.normals - b.normals).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(PlyWriterTest, BinaryAndAsciiRoundTrip) {
  TempDir dir;
  const Mesh mesh = ColouredSphere();
  for (PlyEncoding encoding : {PlyEncoding::kBinary, PlyEncoding::kAscii}) {
    WritePly(dir / "model.ply", mesh, encoding);
    const std::string text = test::ReadFile(dir / "model.ply");
    EXPECT_TRUE(
        Contains(text, encoding == PlyEncoding::kBinary ? "binary_little_endian" : "format ascii"));
    EXPECT_TRUE(Contains(text, "element face 320\n"));
    EXPECT_TRUE(Contains(text, "property uchar red\n"));
    ExpectSameMesh(ReadPly(dir / "model.ply"), mesh);
  }
}

TEST(PlyWriterTest, NormalsRoundTripInBothEncodings) {
  TempDir dir;
  const Mesh mesh = ColouredSphereWithNormals();
  Mesh cloud_only;
  cloud_only.vertices = mesh.vertices;
  cloud_only.normals = mesh.normals;
  const Mesh& cloud = cloud_only;
  for (PlyEncoding encoding : {PlyEncoding::kBinary, PlyEncoding::kAscii}) {
    for (const Mesh* m : {&mesh, &cloud}) {
      WritePly(dir / "normals.ply", *m, encoding);
      const std::string text = test::ReadFile(dir / "normals.ply");
      // After x y z, before the colours.
      const size_t z = text.find("property float z\n"), nx = text.find("property float nx\n");
      ASSERT_NE(nx, std::string::npos);
      EXPECT_LT(z, nx);
      EXPECT_TRUE(Contains(text, "property float nx\nproperty float ny\nproperty float nz\n"));
      if (m->HasColors()) {
        EXPECT_LT(nx, text.find("property uchar red\n"));
      }
      const Mesh back = ReadPly(dir / "normals.ply");
      EXPECT_TRUE(back.HasNormals());
      EXPECT_EQ(back.normals.row(5).norm(), 0.0);
      ExpectSameMesh(back, *m);
    }
  }
}

TEST(PlyWriterTest, NoNormalPropertiesWithoutNormals) {
  TempDir dir;
  WritePly(dir / "model.ply", ColouredSphere(), PlyEncoding::kAscii);
  EXPECT_FALSE(Contains(test::ReadFile(dir / "model.ply"), "property float nx"));
  EXPECT_FALSE(ReadPly(dir / "model.ply").HasNormals());
}

TEST(PlyWriterTest, BinaryFileHasTheExpectedSize) {
  TempDir dir;
  const Mesh mesh = ColouredSphere();
  WritePly(dir / "model.ply", mesh);
  const std::string text = test::ReadFile(dir / "model.ply");
  const size_t header = text.find("end_header\n") + 11;
  EXPECT_EQ(text.size() - header,
            static_cast<size_t>(mesh.NumVertices() * 15 + mesh.NumTriangles() * 13));
}

TEST(PlyWriterTest, BinaryFileWithNormalsHasTheExpectedSize) {
  TempDir dir;
  const Mesh mesh = ColouredSphereWithNormals();
  WritePly(dir / "model.ply", mesh);
  const std::string text = test::ReadFile(dir / "model.ply");
  const size_t header = text.find("end_header\n") + 11;
  EXPECT_EQ(text.size() - header,
            static_cast<size_t>(mesh.NumVertices() * 27 + mesh.NumTriangles() * 13));
}

TEST(PlyWriterTest, PointCloudHasNoFaces) {
  TempDir dir;
  Mesh cloud;
  cloud.vertices = eval::MakeIcosphere(1.0, 1).vertices;
  WritePly(dir / "cloud.ply", cloud);
  EXPECT_FALSE(Contains(test::ReadFile(dir / "cloud.ply"), "element face"));
  const Mesh back = ReadPly(dir / "cloud.ply");
  EXPECT_TRUE(back.IsPointCloud());
  EXPECT_FALSE(back.HasColors());
  ExpectSameMesh(back, cloud);
}

TEST(PlyWriterTest, InvalidMeshOrPathIsAnError) {
  TempDir dir;
  Mesh mesh = eval::MakeBox(Eigen::Vector3d::Ones());
  mesh.triangles(0, 0) = 100;
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePly(dir / "bad.ply", mesh); }), "bad.ply"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.ply"));
  mesh = eval::MakeBox(Eigen::Vector3d::Ones());
  mesh.normals = PointMatrix::Zero(mesh.NumVertices() - 1, 3);
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePly(dir / "bad.ply", mesh); }), "normals for"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.ply"));
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         WritePly(dir / "no" / "x.ply", eval::MakeBox({1, 1, 1}));
                       }),
                       "cannot be written"));
}

}  // namespace
}  // namespace ncslam::io
