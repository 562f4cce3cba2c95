#include "ncslam/eval/primitive_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

namespace ncslam::eval {
namespace {

// Volume by the divergence theorem: positive when every triangle faces outwards.
double SignedVolume(const io::Mesh& mesh) {
  double volume = 0.0;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(i, 0));
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(i, 1));
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(i, 2));
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

// Closed and consistently oriented: every directed edge appears once, and its reverse once.
bool IsClosedAndOriented(const io::Mesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    for (int k = 0; k < 3; ++k) ++edges[{mesh.triangles(i, k), mesh.triangles(i, (k + 1) % 3)}];
  }
  for (const auto& [edge, count] : edges) {
    if (count != 1) return false;
    const auto reverse = edges.find({edge.second, edge.first});
    if (reverse == edges.end() || reverse->second != 1) return false;
  }
  return true;
}

TEST(PrimitiveMeshesTest, Box) {
  const io::Mesh box = MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(box.NumVertices(), 8);
  EXPECT_EQ(box.NumTriangles(), 12);
  EXPECT_NEAR(io::SurfaceArea(box), 2.0 * (2.0 + 3.0 + 6.0), 1e-12);
  EXPECT_NEAR(SignedVolume(box), 6.0, 1e-12);
  EXPECT_TRUE(IsClosedAndOriented(box));
  EXPECT_NEAR(box.vertices.colwise().maxCoeff()(2), 1.5, 1e-15);
  EXPECT_THROW(MakeBox(Eigen::Vector3d(1.0, 0.0, 1.0)), std::invalid_argument);
}

TEST(PrimitiveMeshesTest, Icosphere) {
  const double radius = 0.5;
  for (int level = 0; level <= 4; ++level) {
    const io::Mesh sphere = MakeIcosphere(radius, level);
    EXPECT_EQ(sphere.NumTriangles(), 20 * (1 << (2 * level)));
    EXPECT_EQ(sphere.NumVertices(), 10 * (1 << (2 * level)) + 2);  // Euler: V = F/2 + 2
    EXPECT_TRUE(IsClosedAndOriented(sphere));
    EXPECT_GT(SignedVolume(sphere), 0.0);
    for (int i = 0; i < sphere.NumVertices(); ++i) {
      EXPECT_NEAR(sphere.vertices.row(i).norm(), radius, 1e-15);
    }
  }
  // Inscribed polyhedra converge to the sphere from below.
  const io::Mesh fine = MakeIcosphere(radius, 5);
  const double sphere_area = 4.0 * M_PI * radius * radius;
  EXPECT_LT(io::SurfaceArea(fine), sphere_area);
  EXPECT_GT(io::SurfaceArea(fine), 0.999 * sphere_area);
  EXPECT_THROW(MakeIcosphere(-1.0, 2), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::eval
