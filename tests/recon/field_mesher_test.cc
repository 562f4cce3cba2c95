#include "ncslam/recon/field_mesher.h"

#include <gtest/gtest.h>

#include "ncslam/recon/tsdf_fusion.h"
#include "tests/recon/analytic_views.h"

namespace ncslam::recon {
namespace {

VoxelField FuseSphere(const test::Sphere& sphere, const std::vector<Eigen::Vector3d>& from) {
  VoxelField field(0.02, 0.08);
  for (size_t i = 0; i < from.size(); ++i) {
    const SE3 T_cam_obj = test::LookAtOrigin(from[i], 3.0);
    FuseKeyframe(test::RenderSphere(sphere, T_cam_obj, i), T_cam_obj, field);
  }
  return field;
}

TEST(FieldMesher, MeshLiesOnTheSphereWithOutwardFacesAndColours) {
  const test::Sphere sphere;
  const std::vector<Eigen::Vector3d> from = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                             {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const io::Mesh mesh = ExtractMesh(FuseSphere(sphere, from));
  ASSERT_GT(mesh.NumTriangles(), 1000);
  ASSERT_TRUE(mesh.HasColors());
  double max_distance = 0.0, sum_squares = 0.0;
  for (int i = 0; i < mesh.NumVertices(); ++i) {
    const double e = std::abs(sphere.Distance(mesh.vertices.row(i).transpose()));
    max_distance = std::max(max_distance, e);
    sum_squares += e * e;
  }
  // 2 cm voxels: within a quarter voxel RMS, and no vertex a voxel off.
  EXPECT_LT(std::sqrt(sum_squares / mesh.NumVertices()), 0.005);
  EXPECT_LT(max_distance, 0.02);
  // Counter-clockwise seen from outside: every face normal points away from the centre.
  int outward = 0;
  for (int f = 0; f < mesh.NumTriangles(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(f, 2)).transpose();
    outward += (b - a).cross(c - a).dot((a + b + c) / 3.0 - sphere.centre_obj) > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(outward, mesh.NumTriangles());
  EXPECT_NO_THROW(io::ValidateMesh(mesh, "extracted"));
}

// Seen from one side only: faces cover the seen cap, none on the far side (holes, not guesses).
TEST(FieldMesher, UnobservedSideHasNoFaces) {
  const test::Sphere sphere;
  const io::Mesh mesh =
      ExtractMesh(FuseSphere(sphere, {{1, 0, 0}, {1, 0.3, 0}, {1, 0, 0.3}}), MeshOptions{0.5});
  ASSERT_GT(mesh.NumTriangles(), 100);
  for (int i = 0; i < mesh.NumVertices(); ++i) {
    EXPECT_GT(mesh.vertices(i, 0) - sphere.centre_obj.x(), -0.1) << "vertex " << i;
  }
  EXPECT_EQ(ExtractMesh(VoxelField(0.02, 0.08)).NumVertices(), 0);
}

}  // namespace
}  // namespace ncslam::recon
