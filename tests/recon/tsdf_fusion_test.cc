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

// A lidar that returns every other row, at a range where a pixel is about a voxel wide (3 m,
// f = 150: 2 cm): the vertices between two measured rows take the plane of the nearer one, so
// the surface it measured is as observed as with every row (without that, about half of its
// vertices had no evidence and the mesh had nothing), and no more: beside the silhouette
// nothing is measured on the far side, so the surface does not grow past its edge.
TEST(TsdfFusion, VerticesBetweenMeasuredRowsTakeTheirPlane) {
  const test::Sphere sphere;
  const SE3 T_cam_obj = test::LookAtOrigin(Eigen::Vector3d(1, 0.3, 0.2), 3.0);
  const KeyframeImage full = test::RenderSphere(sphere, T_cam_obj, 0);
  KeyframeImage rows = full;
  // The tracker gives the keyframe its normals (its normal map works along the rows); the
  // normals from the depth's own neighbours need every row.
  const std::vector<Eigen::Vector3f> normals = DepthNormals(full);
  for (const Eigen::Vector3f& n : normals) rows.normals.push_back(KeyframeImage::PackNormal(n));
  for (int v = 1; v < rows.height; v += 2) {
    for (int u = 0; u < rows.width; ++u) rows.depth[static_cast<size_t>(v) * rows.width + u] = 0;
  }
  const auto observed_near_surface = [&](const KeyframeImage& image, int* observed_off_surface) {
    VoxelField field(0.02, 0.05);
    FuseKeyframe(test::RenderSphere(sphere, T_cam_obj, 0), T_cam_obj, field);  // same vertices
    VoxelField fused(0.02, 0.05);
    for (const FieldVertex& v : field.vertices()) fused.FindOrAdd(v.index);
    FuseKeyframe(image, T_cam_obj, fused);
    int near = 0;
    *observed_off_surface = 0;
    for (const FieldVertex& v : fused.vertices()) {
      if (v.weight <= 0.0) continue;
      const Eigen::Vector3d x = fused.Position(v.index);
      if (std::abs(sphere.Distance(x)) < 0.01) ++near;
      // Beyond the sphere's outline as the camera sees it: nothing there to measure.
      const Eigen::Vector3d x_cam = T_cam_obj * x, c_cam = T_cam_obj * sphere.centre_obj;
      const double off_axis = (x_cam - x_cam.dot(c_cam.normalized()) * c_cam.normalized()).norm();
      if (off_axis > sphere.radius + 0.04) ++*observed_off_surface;
    }
    return near;
  };
  int full_off = 0, rows_off = 0;
  const int with_every_row = observed_near_surface(full, &full_off);
  const int with_every_other_row = observed_near_surface(rows, &rows_off);
  EXPECT_GT(with_every_row, 500);
  EXPECT_GT(with_every_other_row, 0.97 * with_every_row);
  EXPECT_LE(rows_off, full_off);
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
