#include "eval/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eval/primitive_meshes.h"
#include "tests/eval/eval_test_util.h"

namespace ncslam::eval {
namespace {

using test::Contains;
using test::ErrorOf;

Mesh Triangle() {
  Mesh mesh;
  mesh.vertices.resize(3, 3);
  mesh.vertices << 0, 0, 0, 2, 0, 0, 0, 3, 0;
  mesh.triangles.resize(1, 3);
  mesh.triangles << 0, 1, 2;
  return mesh;
}

TEST(MeshTest, AreaAndBoundingBox) {
  const Mesh mesh = Triangle();
  EXPECT_DOUBLE_EQ(SurfaceArea(mesh), 3.0);
  EXPECT_DOUBLE_EQ(BoundingBoxDiagonal(mesh), std::sqrt(13.0));
  EXPECT_FALSE(mesh.IsPointCloud());
  EXPECT_FALSE(mesh.HasColors());
  EXPECT_EQ(BoundingBoxDiagonal(Mesh()), 0.0);
}

TEST(MeshTest, TransformMovesEveryVertex) {
  const Mesh mesh_a = MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0));
  const SE3 T_b_a(Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized())),
                  Eigen::Vector3d(0.5, -1.0, 2.0));
  const Mesh mesh_b = TransformMesh(T_b_a, mesh_a);
  ASSERT_EQ(mesh_b.NumVertices(), mesh_a.NumVertices());
  EXPECT_EQ(mesh_b.triangles, mesh_a.triangles);
  for (int i = 0; i < mesh_a.NumVertices(); ++i) {
    const Eigen::Vector3d p_a = mesh_a.vertices.row(i);
    const Eigen::Vector3d p_b = mesh_b.vertices.row(i);
    EXPECT_LT((p_b - T_b_a * p_a).norm(), 1e-14);
  }
  EXPECT_NEAR(SurfaceArea(mesh_b), SurfaceArea(mesh_a), 1e-12);
}

TEST(MeshTest, ValidateRejectsInconsistentMeshes) {
  Mesh mesh = Triangle();
  EXPECT_NO_THROW(ValidateMesh(mesh, "ok"));
  mesh.triangles(0, 2) = 3;
  EXPECT_TRUE(Contains(ErrorOf([&] { ValidateMesh(mesh, "m.ply"); }), "m.ply: triangle vertex"));
  mesh = Triangle();
  mesh.vertices(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(ErrorOf([&] { ValidateMesh(mesh, "m.ply"); }), "non-finite"));
  mesh = Triangle();
  mesh.colors.resize(2, 3);
  EXPECT_TRUE(Contains(ErrorOf([&] { ValidateMesh(mesh, "m.ply"); }), "2 colours for 3"));
}

}  // namespace
}  // namespace ncslam::eval
