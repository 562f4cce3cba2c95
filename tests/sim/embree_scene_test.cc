#include "ncslam/sim/embree_scene.h"

#include <gtest/gtest.h>

#include "ncslam/eval/primitive_meshes.h"
#include "tests/sim/sim_test_util.h"

namespace ncslam::sim {
namespace {

TEST(EmbreeScene, HitDistanceIsExactInDoublePrecision) {
  // A quad far from the origin, where single precision alone would be off by ~1e-6 relative.
  const EmbreeScene scene(test::Translated(test::MakeQuad(1.0), {0.0, 0.0, 123.456789}));
  const Eigen::Vector3d origin(0.1234567, -0.2345678, 0.0);
  const Eigen::Vector3d direction(0.001, 0.002, 2.0);  // not unit: t is in units of direction
  RayHit hit;
  ASSERT_TRUE(scene.Intersect(origin, direction, &hit));
  EXPECT_NEAR(hit.t, 123.456789 / 2.0, 1e-12);
  EXPECT_TRUE(hit.normal.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // Barycentric coordinates reproduce the hit point from the triangle's corners.
  const Eigen::Vector3d p = origin + hit.t * direction;
  const io::Mesh quad = test::MakeQuad(1.0);
  const auto corners = quad.triangles.row(hit.triangle);
  const Eigen::Vector3d p_bary =
      (1.0 - hit.barycentric_u - hit.barycentric_v) * quad.vertices.row(corners[0]).transpose() +
      hit.barycentric_u * quad.vertices.row(corners[1]).transpose() +
      hit.barycentric_v * quad.vertices.row(corners[2]).transpose();
  EXPECT_NEAR(p_bary.x(), p.x(), 1e-5);
  EXPECT_NEAR(p_bary.y(), p.y(), 1e-5);
}

TEST(EmbreeScene, NearestHitMissesAndOcclusion) {
  const EmbreeScene scene(eval::MakeBox({2.0, 2.0, 2.0}));
  RayHit hit;
  ASSERT_TRUE(scene.Intersect({0.0, 0.0, -5.0}, {0.0, 0.0, 1.0}, &hit));
  EXPECT_NEAR(hit.t, 4.0, 1e-12);  // the near face, not the far one
  EXPECT_NEAR(std::abs(hit.normal.z()), 1.0, 1e-12);
  EXPECT_FALSE(scene.Intersect({0.0, 0.0, -5.0}, {0.0, 0.0, -1.0}, &hit));  // pointing away
  EXPECT_FALSE(scene.Intersect({0.0, 3.0, -5.0}, {0.0, 0.0, 1.0}, &hit));   // passing by
  EXPECT_TRUE(scene.Occluded({0.0, 0.0, -5.0}, {0.0, 0.0, 1.0}));
  EXPECT_FALSE(scene.Occluded({0.0, 0.0, -5.0}, {0.0, 1.0, 0.0}));
  EXPECT_FALSE(scene.Occluded({0.0, 0.0, 1.001}, {0.0, 0.0, 1.0}));  // leaving the box
}

TEST(EmbreeScene, AMeshWithoutTrianglesHitsNothing) {
  const EmbreeScene scene{io::Mesh()};
  RayHit hit;
  EXPECT_FALSE(scene.Intersect({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, &hit));
  EXPECT_FALSE(scene.Occluded({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}));
}

}  // namespace
}  // namespace ncslam::sim
