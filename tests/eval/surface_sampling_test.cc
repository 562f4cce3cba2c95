#include "ncslam/eval/surface_sampling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ncslam/eval/primitive_meshes.h"

namespace ncslam::eval {
namespace {

SurfaceSamplingOptions Spacing(double spacing, std::uint64_t seed = 0) {
  SurfaceSamplingOptions options;
  options.spacing = spacing;
  options.seed = seed;
  return options;
}

TEST(SurfaceSamplingTest, OneSamplePerSpacingSquared) {
  const io::Mesh box = MakeBox(Eigen::Vector3d(1.0, 1.0, 1.0));
  const SurfaceSamples samples = SampleSurface(box, Spacing(0.125));  // 6 m^2 / (1/64 m^2)
  EXPECT_EQ(samples.num_samples, 384);
  EXPECT_EQ(samples.points.rows(), 384);
  EXPECT_FALSE(samples.capped);
  EXPECT_FALSE(samples.from_point_cloud);
  EXPECT_DOUBLE_EQ(samples.area, 6.0);
  EXPECT_DOUBLE_EQ(samples.effective_spacing, 0.125);
}

TEST(SurfaceSamplingTest, SamplesLieOnTheSurfaceInProportionToArea) {
  const Eigen::Vector3d size(1.0, 2.0, 3.0);  // face areas 6, 3, 2 (m^2), twice each
  const io::Mesh box = MakeBox(size);
  const SurfaceSamples samples = SampleSurface(box, Spacing(1.0 / 64.0));
  const int n = 22 * 64 * 64;
  EXPECT_EQ(samples.num_samples, n);
  int on_face[3] = {0, 0, 0};  // by the axis the face is normal to
  for (int i = 0; i < samples.points.rows(); ++i) {
    const Eigen::Vector3d p = samples.points.row(i);
    const Eigen::Vector3d distance_to_face = (0.5 * size - p.cwiseAbs()).cwiseAbs();
    Eigen::Index axis = 0;
    ASSERT_LT(distance_to_face.minCoeff(&axis), 1e-12) << p.transpose();
    ASSERT_LE((p.cwiseAbs() - 0.5 * size).maxCoeff(), 1e-12);
    ++on_face[axis];
  }
  // Systematic sampling gives each triangle floor or ceil of its share: within 2 per face pair.
  EXPECT_NEAR(on_face[0], n * 12.0 / 22.0, 4.0);
  EXPECT_NEAR(on_face[1], n * 6.0 / 22.0, 4.0);
  EXPECT_NEAR(on_face[2], n * 4.0 / 22.0, 4.0);
}

// Each sample's normal is its face's outward normal (the box is wound counter-clockwise seen
// from outside); without the option there are none.
TEST(SurfaceSamplingTest, NormalsAreTheFacesOutwardNormals) {
  const Eigen::Vector3d size(1.0, 2.0, 3.0);
  SurfaceSamplingOptions options = Spacing(1.0 / 16.0);
  EXPECT_EQ(SampleSurface(MakeBox(size), options).normals.rows(), 0);
  options.normals = true;
  const SurfaceSamples samples = SampleSurface(MakeBox(size), options);
  ASSERT_EQ(samples.normals.rows(), samples.points.rows());
  for (int i = 0; i < samples.points.rows(); ++i) {
    const Eigen::Vector3d p = samples.points.row(i);
    Eigen::Index axis = 0;
    (0.5 * size - p.cwiseAbs()).cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d outward = std::copysign(1.0, p[axis]) * Eigen::Vector3d::Unit(axis);
    ASSERT_LT((samples.normals.row(i).transpose() - outward).norm(), 1e-12) << p.transpose();
  }
}

TEST(SurfaceSamplingTest, UniformInsideATriangle) {
  io::Mesh triangle;
  triangle.vertices.resize(3, 3);
  triangle.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  triangle.triangles.resize(1, 3);
  triangle.triangles << 0, 1, 2;
  const SurfaceSamples samples = SampleSurface(triangle, Spacing(0.002, 5));  // 125000 samples
  const Eigen::RowVector3d mean = samples.points.colwise().mean();
  // The centroid is (1/3, 1/3); the mean of 125000 uniform samples has std ~0.24/354 = 7e-4.
  EXPECT_NEAR(mean(0), 1.0 / 3.0, 4e-3);
  EXPECT_NEAR(mean(1), 1.0 / 3.0, 4e-3);
  // A quarter of the area (the sub-triangle at vertex 0 with half the side) holds ~1/4 of them.
  const double near_origin =
      ((samples.points.col(0) + samples.points.col(1)).array() < 0.5).cast<double>().mean();
  EXPECT_NEAR(near_origin, 0.25, 0.01);
}

TEST(SurfaceSamplingTest, DeterministicForASeed) {
  const io::Mesh sphere = MakeIcosphere(0.3, 3);
  const SurfaceSamples a = SampleSurface(sphere, Spacing(0.01, 7));
  const SurfaceSamples b = SampleSurface(sphere, Spacing(0.01, 7));
  const SurfaceSamples c = SampleSurface(sphere, Spacing(0.01, 8));
  EXPECT_EQ(a.points, b.points);
  ASSERT_EQ(a.points.rows(), c.points.rows());
  EXPECT_NE(a.points, c.points);
}

TEST(SurfaceSamplingTest, CapIncreasesTheSpacingAndSaysSo) {
  const io::Mesh box = MakeBox(Eigen::Vector3d(10.0, 10.0, 10.0));  // 600 m^2: 24 M samples at 5 mm
  SurfaceSamplingOptions options = Spacing(0.005);
  options.max_samples = 10000;
  const SurfaceSamples samples = SampleSurface(box, options);
  EXPECT_TRUE(samples.capped);
  EXPECT_EQ(samples.num_samples, 10000);
  EXPECT_NEAR(samples.effective_spacing, std::sqrt(600.0 / 10000.0), 1e-12);
}

TEST(SurfaceSamplingTest, PointCloudIsUsedAsItIs) {
  io::Mesh cloud;
  cloud.vertices = MakeIcosphere(1.0, 2).vertices;
  SurfaceSamplingOptions options = Spacing(0.5);
  options.max_samples = 10;  // not applied to a cloud
  options.normals = true;    // a cloud has no triangles to take them from
  const SurfaceSamples samples = SampleSurface(cloud, options);
  EXPECT_TRUE(samples.from_point_cloud);
  EXPECT_EQ(samples.points, cloud.vertices);
  EXPECT_EQ(samples.normals.rows(), 0);
}

TEST(SurfaceSamplingTest, BadInputsThrow) {
  const io::Mesh box = MakeBox(Eigen::Vector3d::Ones());
  EXPECT_THROW(SampleSurface(box, Spacing(0.0)), std::invalid_argument);
  EXPECT_THROW(SampleSurface(box, Spacing(-1.0)), std::invalid_argument);
  io::Mesh flat = box;
  flat.vertices.setZero();
  EXPECT_THROW(SampleSurface(flat, Spacing(0.01)), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::eval
