#include "ncslam/recon/tsdf_fusion.h"

#include <gtest/gtest.h>

#include "tests/recon/analytic_views.h"

namespace ncslam::recon {
namespace {

// Six views around a sphere: near the surface the fused distance has the right sign and size
// (the projective distance is exact along the ray, so errors stay within a voxel), and the band
// stays narrow.
TEST(TsdfFusion, FusedDistancesMatchTheSphereNearItsSurface) {
  const test::Sphere sphere;
  VoxelField field(0.02, 0.08);
  const std::vector<Eigen::Vector3d> from = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                             {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (size_t i = 0; i < from.size(); ++i) {
    const KeyframeImage image = test::RenderSphere(sphere, test::LookAtOrigin(from[i], 3.0), i);
    const FusionStats stats = FuseKeyframe(image, test::LookAtOrigin(from[i], 3.0), field);
    EXPECT_GT(stats.pixels, 100);
    EXPECT_GT(stats.updated, 0);
  }
  int checked = 0;
  double max_error = 0.0;
  for (const FieldVertex& v : field.vertices()) {
    if (v.weight < 0.5) continue;
    const double truth = sphere.Distance(field.Position(v.index));
    if (std::abs(truth) > 0.03) continue;
    max_error = std::max(max_error, std::abs(v.sdf - truth));
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(max_error, 0.02);
  // Narrow band: the field holds a shell, far fewer vertices than the sphere's bounding cube.
  EXPECT_LT(field.size(), 0.5 * std::pow(2 * 0.6 / 0.02, 3));
  // Colour comes from the images.
  const Eigen::Vector3d on_surface = sphere.centre_obj + Eigen::Vector3d(sphere.radius, 0, 0);
  ASSERT_TRUE(field.AppearanceAt(on_surface));
  EXPECT_LT(
      (field.AppearanceAt(on_surface)->head<3>() - sphere.Colour(on_surface).cast<double>()).norm(),
      0.05);
}

TEST(TsdfFusion, RejectsInconsistentImages) {
  VoxelField field(0.02, 0.08);
  KeyframeImage image;
  image.width = 4;
  image.height = 4;
  image.depth.assign(15, 1.0f);
  image.rgb.assign(16, PackedColour::Zero());
  EXPECT_THROW(FuseKeyframe(image, SE3(), field), std::invalid_argument);
  image.depth.assign(16, std::nanf(""));
  EXPECT_THROW(FuseKeyframe(image, SE3(), field), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::recon
