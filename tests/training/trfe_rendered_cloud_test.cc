#include "ncslam/training/trfe_rendered_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ncslam/sim/procedural_spacecraft.h"
#include "ncslam/sim/trfe_shape.h"

namespace ncslam::trfe {
namespace {

sim::TrfeShape Shape(const std::string& name, sim::ShapeCategory category) {
  sim::TrfeShapeOptions options;
  options.num_samples = 20000;
  return sim::MakeTrfeShape(sim::MakeProceduralModel(name), category, options);
}

// Brute-force nearest sample (the clouds here are small): distance and index.
std::pair<double, int> Nearest(const sim::TrfeShape& shape, const Eigen::Vector3d& p) {
  double best = 1e300;
  int index = -1;
  for (int i = 0; i < shape.samples.size(); ++i) {
    const double d = (shape.samples.points.row(i).transpose() - p).squaredNorm();
    if (d < best) best = d, index = i;
  }
  return {std::sqrt(best), index};
}

double Quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(q * (values.size() - 1))];
}

// Point-to-plane distances (to the nearest sample's tangent plane, in radii) and normal angles
// (degrees) of every 4th row of a merged cloud.
void SurfaceErrors(const sim::TrfeShape& shape, const TrfeMergedCloud& merged,
                   std::vector<double>* distances, std::vector<double>* angles) {
  for (int i = 0; i < merged.points_normals.rows(); i += 4) {
    const Eigen::Vector3d p = merged.points_normals.row(i).head<3>().cast<double>().transpose();
    const Eigen::Vector3d n = merged.points_normals.row(i).tail<3>().cast<double>().transpose();
    const int k = Nearest(shape, p).second;
    const Eigen::Vector3d s = shape.samples.points.row(k).transpose();
    const Eigen::Vector3d s_n = shape.samples.normals.row(k).transpose();
    distances->push_back(std::abs(s_n.dot(p - s)) / shape.radius);
    // The tracker's normals point towards the camera, the samples' outwards: the same side.
    angles->push_back(std::acos(std::clamp(n.dot(s_n), -1.0, 1.0)) * 180.0 / M_PI);
  }
}

TEST(TrfeRenderedCloud, PointsLieOnTheSurfaceWithItsNormalsInTheBodyFrame) {
  const sim::TrfeShape shape = Shape("random_nosym_3", sim::ShapeCategory::kNoSymmetry);
  const sim::Renderer renderer(sim::MakeProceduralModel(shape.name));
  TrfeRenderOptions options;
  options.sensor = sim::SensorKind::kIdeal;
  options.pose_noise_deg = options.pose_noise_ratio = 0.0;
  const TrfeMergedCloud ideal = RenderMergedCloud(renderer, shape.radius, options, 7);
  ASSERT_GE(ideal.points_normals.rows(), 500);
  EXPECT_GE(ideal.keyframes, options.min_keyframes);
  std::vector<double> distances, angles;
  SurfaceErrors(shape, ideal, &distances, &angles);
  // Exact but where the nearest sample lies on the next face across an edge.
  EXPECT_LT(Quantile(distances, 0.5), 0.001);
  EXPECT_LT(Quantile(distances, 0.9), 0.03);
  EXPECT_LT(Quantile(angles, 0.5), 5.0);
  // With stereo at 4 m and the tracker's pose error, noisier but on the surface still.
  options = {};
  options.min_range = options.max_range = 4.0;
  const TrfeMergedCloud stereo = RenderMergedCloud(renderer, shape.radius, options, 7);
  distances.clear(), angles.clear();
  SurfaceErrors(shape, stereo, &distances, &angles);
  EXPECT_LT(Quantile(distances, 0.5), 0.015);
  EXPECT_LT(Quantile(distances, 0.9), 0.05);
  EXPECT_LT(Quantile(angles, 0.5), 15.0);
}

TEST(TrfeRenderedCloud, TheRangeChoosesTheSensor) {
  const sim::TrfeShape shape = Shape("random_twofold_5", sim::ShapeCategory::kTwoFold);
  const sim::Renderer renderer(sim::MakeProceduralModel(shape.name));
  TrfeRenderOptions options;
  options.min_distance = options.max_distance = 3.0;  // the range stays the first keyframe's
  options.min_range = options.max_range = 4.0;
  const TrfeMergedCloud near = RenderMergedCloud(renderer, shape.radius, options, 1);
  EXPECT_EQ(near.stereo_keyframes, near.keyframes);
  EXPECT_DOUBLE_EQ(near.range, 4.0);
  options.min_range = options.max_range = 40.0;
  const TrfeMergedCloud far = RenderMergedCloud(renderer, shape.radius, options, 1);
  EXPECT_EQ(far.lidar_keyframes, far.keyframes);
}

TEST(TrfeRenderedCloud, MoreKeyframesOverALongerArcSeeMoreOfTheShape) {
  const sim::TrfeShape shape = Shape("random_square_2", sim::ShapeCategory::kSquare);
  const sim::Renderer renderer(sim::MakeProceduralModel(shape.name));
  const auto covered = [&](int keyframes, double arc_deg) {
    TrfeRenderOptions options;
    options.min_keyframes = options.max_keyframes = keyframes;
    options.min_arc_deg = options.max_arc_deg = arc_deg;
    options.min_range = options.max_range = 5.0;
    const TrfeMergedCloud merged = RenderMergedCloud(renderer, shape.radius, options, 3);
    // The share of the shape's samples with a merged point within 3% of the radius.
    std::vector<bool> seen(shape.samples.size(), false);
    for (int i = 0; i < merged.points_normals.rows(); ++i) {
      const Eigen::Vector3d p = merged.points_normals.row(i).head<3>().cast<double>().transpose();
      for (int k = 0; k < shape.samples.size(); ++k) {
        if ((shape.samples.points.row(k).transpose() - p).norm() < 0.03 * shape.radius) {
          seen[k] = true;
        }
      }
    }
    return std::count(seen.begin(), seen.end(), true) / double(seen.size());
  };
  const double one = covered(1, 0.0), many = covered(12, 150.0);
  EXPECT_LT(one, 0.6);  // one side of a prism
  EXPECT_GT(many, one + 0.15);
}

TEST(TrfeRenderedCloud, TheSameSeedGivesTheSameCloud) {
  const sim::TrfeShape shape = Shape("random_axial_4", sim::ShapeCategory::kAxial);
  const sim::Renderer renderer(sim::MakeProceduralModel(shape.name));
  TrfeRenderOptions options;
  options.max_keyframes = 4;
  const TrfeMergedCloud a = RenderMergedCloud(renderer, shape.radius, options, 11);
  const TrfeMergedCloud b = RenderMergedCloud(renderer, shape.radius, options, 11);
  const TrfeMergedCloud c = RenderMergedCloud(renderer, shape.radius, options, 12);
  ASSERT_EQ(a.points_normals.rows(), b.points_normals.rows());
  EXPECT_TRUE(a.points_normals == b.points_normals);
  EXPECT_FALSE(a.points_normals.rows() == c.points_normals.rows() &&
               a.points_normals == c.points_normals);
}

TEST(TrfeRenderedCloud, TheNetworksCloudIsLabelledByItsRotation) {
  const sim::TrfeShape shape = Shape("random_nosym_8", sim::ShapeCategory::kNoSymmetry);
  const sim::Renderer renderer(sim::MakeProceduralModel(shape.name));
  TrfeRenderOptions options;
  options.max_keyframes = 4;
  const TrfeMergedCloud merged = RenderMergedCloud(renderer, shape.radius, options, 5);
  const sim::TrfeCloud cloud = ToTrfeCloud(merged, shape, 2048, 9);
  ASSERT_EQ(cloud.points_normals.rows(), 2048);
  EXPECT_EQ(cloud.category, sim::ShapeCategory::kNoSymmetry);
  EXPECT_EQ(cloud.shape_name, shape.name);
  EXPECT_NEAR(cloud.points_normals.leftCols<3>().rowwise().norm().maxCoeff(), 1.0, 1e-4);
  // Every row maps back, p_trf = R^T (scale p + centroid), onto a row of the merged cloud.
  for (int i = 0; i < 2048; i += 97) {
    const Eigen::Vector3d p = cloud.points_normals.row(i).head<3>().cast<double>().transpose();
    const Eigen::Vector3d p_trf =
        cloud.R_cloud_trf.transpose() * (cloud.scale * p + cloud.centroid);
    double best = 1e300;
    for (int k = 0; k < merged.points_normals.rows(); ++k) {
      best = std::min(
          best, (merged.points_normals.row(k).head<3>().cast<double>().transpose() - p_trf).norm());
    }
    EXPECT_LT(best, 1e-4 * shape.radius) << "row " << i;
  }
}

TEST(TrfeRenderedCloud, BanksAreTheSameOnOneThreadOrTwo) {
  const std::vector<sim::TrfeShape> shapes = {
      Shape("random_twofold_9", sim::ShapeCategory::kTwoFold),
      Shape("random_square_4", sim::ShapeCategory::kSquare),
      Shape("random_axial_2", sim::ShapeCategory::kAxial)};
  TrfeRenderOptions options;
  options.max_keyframes = 3;
  options.width = 320, options.height = 240;
  int calls = 0;
  const auto one = RenderMergedClouds(shapes, 2, options, 4, 1, [&](int, int) { ++calls; });
  const auto two = RenderMergedClouds(shapes, 2, options, 4, 2);
  EXPECT_EQ(calls, 3);
  ASSERT_EQ(one.size(), 3u);
  for (size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i].size(), 2u);
    for (size_t j = 0; j < 2; ++j)
      EXPECT_TRUE(one[i][j].points_normals == two[i][j].points_normals);
  }
  EXPECT_FALSE(one[0][0].points_normals.rows() == one[0][1].points_normals.rows() &&
               one[0][0].points_normals == one[0][1].points_normals);
}

TEST(TrfeRenderedCloud, BadOptionsAndShapesAreClearErrors) {
  TrfeRenderOptions options;
  options.min_range = 0.0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options = {};
  options.max_keyframes = 0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  sim::TrfeShape shape = Shape("random_twofold_9", sim::ShapeCategory::kTwoFold);
  shape.name = "my_mesh";
  try {
    RenderMergedClouds({shape}, 1, {}, 1, 1);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("my_mesh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncslam::trfe
