#include "ncslam/eval/chamfer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ncslam/eval/primitive_meshes.h"

namespace ncslam::eval {
namespace {

constexpr double kSpacing = 0.005;  // the paper's 5 mm

ChamferOptions DefaultOptions() {
  ChamferOptions options;
  options.sampling.spacing = kSpacing;
  return options;
}

TEST(ChamferTest, MeshWithItselfIsZero) {
  const io::Mesh cube = MakeBox(Eigen::Vector3d(1.0, 1.0, 1.0));
  const ChamferResult result = ComputeChamfer(cube, cube, DefaultOptions());
  EXPECT_EQ(result.chamfer, 0.0);  // same mesh, same seed: the same samples
  EXPECT_EQ(result.estimate_samples.num_samples, 240000);
  EXPECT_NEAR(result.reference_diagonal, std::sqrt(3.0), 1e-15);
}

// The same surface triangulated in another order is sampled at other points. Samples on a face
// are close to a 2-D Poisson process of density 1/s^2, whose mean nearest-neighbour distance is
// s/2; so both one-way means, and the chamfer distance, are about s/2 (a little less: near the
// edges a neighbour on the adjacent face can be closer).
TEST(ChamferTest, SameSurfaceSampledIndependentlyIsAboutHalfTheSpacing) {
  const io::Mesh cube = MakeBox(Eigen::Vector3d(1.0, 1.0, 1.0));
  io::Mesh reordered = cube;
  reordered.triangles = cube.triangles.colwise().reverse();
  const ChamferResult result = ComputeChamfer(reordered, cube, DefaultOptions());
  EXPECT_GT(result.chamfer, 0.4 * kSpacing);
  EXPECT_LT(result.chamfer, 0.55 * kSpacing);
}

// A sphere of radius R shifted by d (< R): a point at polar angle theta from the shift axis is
// |sqrt(R^2 + 2 R d cos(theta) + d^2) - R| from the other sphere, whose mean over the sphere is
// exactly d/2 (integrate over u = cos(theta), uniform in [-1, 1]). Sampling adds about
// s^2 / (2 pi d) ln(d / s) + (s / d) * s / 2 ~ 0.25 mm at d = 20 s (points near the equator,
// where the true distance is below s, see a sample spacing instead), and the icosphere's flat
// facets are < 0.1 mm inside the sphere: hence a 1 mm (0.2 s) tolerance.
TEST(ChamferTest, SphereShiftedByDIsHalfD) {
  const double radius = 0.5, d = 0.1;
  const io::Mesh sphere = MakeIcosphere(radius, 5);
  const io::Mesh shifted =
      io::TransformMesh(SE3(Eigen::Quaterniond::Identity(), d * Eigen::Vector3d::UnitX()), sphere);
  const ChamferResult result = ComputeChamfer(shifted, sphere, DefaultOptions());
  EXPECT_NEAR(result.chamfer, d / 2.0, 0.2 * kSpacing);
  EXPECT_NEAR(result.mean_estimate_to_reference, d / 2.0, 0.2 * kSpacing);
  EXPECT_NEAR(result.mean_reference_to_estimate, d / 2.0, 0.2 * kSpacing);
  EXPECT_NEAR(result.relative, result.chamfer / (2.0 * radius * std::sqrt(3.0)), 1e-4);
}

TEST(ChamferTest, HalvesTheSumOfBothDirections) {
  // Point clouds are used as they are, so the distances are exact: the estimate is the
  // reference plus one outlier point about 2 m off the unit sphere.
  io::Mesh reference;
  reference.vertices = MakeIcosphere(1.0, 2).vertices;  // 162 points
  io::Mesh estimate = reference;
  estimate.vertices.conservativeResize(163, 3);
  estimate.vertices.row(162) << 3.0, 0.2, 0.1;
  const Eigen::Index n = reference.vertices.rows();
  const double outlier =
      (reference.vertices.rowwise() - estimate.vertices.row(162)).rowwise().norm().minCoeff();
  const ChamferResult result = ComputeChamfer(estimate, reference, DefaultOptions());
  EXPECT_NEAR(result.mean_estimate_to_reference, outlier / (n + 1.0), 1e-15);
  EXPECT_EQ(result.mean_reference_to_estimate, 0.0);
  EXPECT_NEAR(result.chamfer, 0.5 * outlier / (n + 1.0), 1e-15);
  EXPECT_TRUE(result.estimate_samples.from_point_cloud);
}

// The estimate is the upper half of the reference's points (exact distances, point clouds), and
// the upper half is what was observed: over that part nothing is missing, over the whole the
// lower half counts, and the whole scores the floor of a model of only the observed part.
TEST(ChamferTest, TheObservedPartCountsOnlyTheFlaggedReferenceSamples) {
  io::Mesh reference;
  reference.vertices = MakeIcosphere(1.0, 2).vertices;
  io::Mesh estimate;
  std::vector<Eigen::Index> upper;
  for (Eigen::Index i = 0; i < reference.vertices.rows(); ++i) {
    if (reference.vertices(i, 2) > 0.0) upper.push_back(i);
  }
  estimate.vertices.resize(static_cast<Eigen::Index>(upper.size()), 3);
  for (size_t k = 0; k < upper.size(); ++k) {
    estimate.vertices.row(static_cast<Eigen::Index>(k)) = reference.vertices.row(upper[k]);
  }
  ChamferOptions options = DefaultOptions();
  options.mark_observed = [](const io::PointMatrix& points, const io::PointMatrix&) {
    std::vector<std::uint8_t> flags(static_cast<size_t>(points.rows()));
    for (Eigen::Index i = 0; i < points.rows(); ++i) flags[i] = points(i, 2) > 0.0 ? 1 : 0;
    return flags;
  };
  const ChamferResult result = ComputeChamfer(estimate, reference, options);
  ASSERT_TRUE(result.observed.has_value());
  EXPECT_NEAR(result.observed->fraction,
              static_cast<double>(upper.size()) / reference.vertices.rows(), 1e-15);
  EXPECT_EQ(result.observed->mean_reference_to_estimate, 0.0);
  EXPECT_EQ(result.observed->chamfer, 0.0);
  EXPECT_GT(result.mean_reference_to_estimate, 0.1);  // the lower half is missing
  EXPECT_EQ(result.mean_estimate_to_reference, 0.0);
  // The estimate is exactly the observed part, so it scores the observed part's floor.
  EXPECT_NEAR(result.observed->floor, result.chamfer, 1e-15);
  EXPECT_NEAR(result.observed->floor_relative, result.relative, 1e-15);

  options.mark_observed = [](const io::PointMatrix& points, const io::PointMatrix&) {
    return std::vector<std::uint8_t>(static_cast<size_t>(points.rows()), 0);
  };
  EXPECT_FALSE(ComputeChamfer(estimate, reference, options).observed.has_value());
  options.mark_observed = [](const io::PointMatrix&, const io::PointMatrix&) {
    return std::vector<std::uint8_t>(3, 1);
  };
  EXPECT_THROW(ComputeChamfer(estimate, reference, options), std::invalid_argument);
}

TEST(ChamferTest, DegenerateMeshesThrow) {
  const io::Mesh cube = MakeBox(Eigen::Vector3d::Ones());
  EXPECT_THROW(ComputeChamfer(io::Mesh(), cube, DefaultOptions()), std::invalid_argument);
  io::Mesh point;
  point.vertices = io::PointMatrix::Zero(1, 3);
  EXPECT_THROW(ComputeChamfer(cube, point, DefaultOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace ncslam::eval
