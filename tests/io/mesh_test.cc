#include "ncslam/io/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ncslam/eval/primitive_meshes.h"
#include "tests/file_test_util.h"

namespace ncslam::io {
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
  const Mesh mesh_a = eval::MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0));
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

TEST(MeshTest, TransformRotatesNormalsWithoutTranslatingThem) {
  Mesh mesh_a = eval::MakeIcosphere(1.0, 1);
  mesh_a.normals = mesh_a.vertices.rowwise().normalized();
  mesh_a.normals.row(0).setZero();  // a zero normal stays zero
  EXPECT_TRUE(mesh_a.HasNormals());
  const SE3 T_b_a(
      Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 3).normalized())),
      Eigen::Vector3d(4.0, -5.0, 6.0));
  const Mesh mesh_b = TransformMesh(T_b_a, mesh_a);
  ASSERT_EQ(mesh_b.normals.rows(), mesh_a.normals.rows());
  const Eigen::Matrix3d R_b_a = T_b_a.RotationMatrix();
  for (int i = 0; i < mesh_a.NumVertices(); ++i) {
    const Eigen::Vector3d n_a = mesh_a.normals.row(i);
    const Eigen::Vector3d n_b = mesh_b.normals.row(i);
    EXPECT_LT((n_b - R_b_a * n_a).norm(), 1e-14);
  }
  EXPECT_EQ(mesh_b.normals.row(0).norm(), 0.0);
  // Still the outward normals of the moved sphere.
  const Eigen::Vector3d centre_b = T_b_a.translation();
  for (int i = 1; i < mesh_b.NumVertices(); ++i) {
    const Eigen::Vector3d p_b = mesh_b.vertices.row(i);
    const Eigen::Vector3d n_b = mesh_b.normals.row(i);
    EXPECT_LT((n_b - (p_b - centre_b).normalized()).norm(), 1e-12);
  }
  EXPECT_FALSE(TransformMesh(T_b_a, eval::MakeBox({1, 1, 1})).HasNormals());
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
  mesh = Triangle();
  mesh.normals = PointMatrix::Zero(3, 3);  // zero-length normals are allowed
  EXPECT_NO_THROW(ValidateMesh(mesh, "ok"));
  mesh.normals.resize(4, 3);
  mesh.normals.setConstant(1.0);
  EXPECT_TRUE(Contains(ErrorOf([&] { ValidateMesh(mesh, "m.ply"); }), "m.ply: 4 normals for 3"));
  mesh.normals = PointMatrix::Zero(3, 3);
  mesh.normals(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(ErrorOf([&] { ValidateMesh(mesh, "m.ply"); }), "m.ply: a normal has a"));
}

}  // namespace
}  // namespace ncslam::io
