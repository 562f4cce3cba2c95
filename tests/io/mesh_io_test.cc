#include "ncslam/io/mesh_io.h"

#include <gtest/gtest.h>

#include "ncslam/eval/primitive_meshes.h"
#include "tests/file_test_util.h"

#ifndef NCSLAM_TEST_MESH_DIR
#define NCSLAM_TEST_MESH_DIR ""
#endif

namespace ncslam::io {
namespace {

using test::Contains;
using test::ErrorOf;
using test::TempDir;
using test::WriteFile;

// A triangle (0,0,0) (1,0,0) (0,1,0) under a node scaled by 2 inside a node translated by
// (1,2,3); the buffer is embedded as base64.
const char kNestedNodesGltf[] =
    R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"children": [1], "translation": [1, 2, 3]}, {"mesh": 0, "scale": [2, 2, 2]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                 {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                "min": [0, 0, 0], "max": [1, 1, 0]},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";

TEST(MeshIoTest, GltfNodeTransformsAreApplied) {
  TempDir dir;
  WriteFile(dir / "nested.gltf", kNestedNodesGltf);
  const Mesh mesh = ReadMesh(dir / "nested.gltf");
  ASSERT_EQ(mesh.NumVertices(), 3);
  ASSERT_EQ(mesh.NumTriangles(), 1);
  const Eigen::Vector3d expected[3] = {{1, 2, 3}, {3, 2, 3}, {1, 4, 3}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d p = mesh.vertices.row(mesh.triangles(0, k));
    EXPECT_LT((p - expected[k]).norm(), 1e-6) << p.transpose();
  }
}

TEST(MeshIoTest, ObjQuadsAreTriangulatedAndMerged) {
  TempDir dir;
  // A unit cube as 6 quads, in two groups (two Assimp sub-meshes).
  WriteFile(dir / "cube.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "g bottom_top\nf 1 4 3 2\nf 5 6 7 8\n"
            "g sides\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const Mesh mesh = ReadMesh(dir / "cube.obj");
  EXPECT_EQ(mesh.NumTriangles(), 12);
  EXPECT_NEAR(SurfaceArea(mesh), 6.0, 1e-12);
  EXPECT_NEAR(BoundingBoxDiagonal(mesh), std::sqrt(3.0), 1e-12);
}

TEST(MeshIoTest, AsciiStl) {
  TempDir dir;
  WriteFile(dir / "tri.stl",
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\n"
            "vertex 0 2 0\nendloop\nendfacet\nendsolid t\n");
  const Mesh mesh = ReadMesh(dir / "tri.stl");
  EXPECT_EQ(mesh.NumTriangles(), 1);
  EXPECT_NEAR(SurfaceArea(mesh), 2.0, 1e-12);
}

TEST(MeshIoTest, PlyGoesThroughThePlyReaderWhateverTheCase) {
  TempDir dir;
  Mesh cloud;
  cloud.vertices = eval::MakeIcosphere(1.0, 1).vertices;
  WritePly(dir / "CLOUD.PLY", cloud);
  const Mesh back = ReadMesh(dir / "CLOUD.PLY");
  EXPECT_TRUE(back.IsPointCloud());
  EXPECT_EQ(back.NumVertices(), cloud.NumVertices());
}

TEST(MeshIoTest, CorruptOrMissingFilesNameTheFile) {
  TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {"empty.obj", ""},
      {"short.obj", "v 1 2"},
      {"badindex.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n"},
      {"truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"},
      {"garbage.glb", std::string("glTF\x02\0\0\0", 8) + std::string(40, '\x7f')},
      {"unknown.xyz123", "hello"},
      {"truncated.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"},
  };
  for (const auto& [name, text] : cases) {
    WriteFile(dir / name, text);
    const std::string error = ErrorOf([&] { ReadMesh(dir / name); });
    EXPECT_TRUE(Contains(error, (dir / name).string())) << name;
  }
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadMesh(dir / "absent.obj"); }), "not found"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadMesh(dir.path()); }), "not found"));
}

// The real spacecraft models of the data set beside the repository (skipped where it is not
// there); the triangle counts and extents are those its source list gives.
TEST(MeshIoTest, RealSpacecraftMeshes) {
  const std::filesystem::path mesh_dir = NCSLAM_TEST_MESH_DIR;
  if (mesh_dir.empty() || !std::filesystem::exists(mesh_dir / "hubble.glb")) {
    GTEST_SKIP() << "no mesh directory (NCSLAM_TEST_MESH_DIR)";
  }
  const Mesh hubble = ReadMesh(mesh_dir / "hubble.glb");
  EXPECT_EQ(hubble.NumTriangles(), 16904);
  const Eigen::RowVector3d extent =
      hubble.vertices.colwise().maxCoeff() - hubble.vertices.colwise().minCoeff();
  EXPECT_NEAR(extent(0), 55.91, 0.01);
  EXPECT_NEAR(extent(1), 31.28, 0.01);
  EXPECT_NEAR(extent(2), 28.38, 0.01);
  if (std::filesystem::exists(mesh_dir / "cubesat.obj")) {
    EXPECT_EQ(ReadMesh(mesh_dir / "cubesat.obj").NumTriangles(), 21100);
  }
}

}  // namespace
}  // namespace ncslam::io
