#include "ncslam/sim/trfe_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "ncslam/sim/trfe_augment.h"

namespace ncslam::sim {
namespace {

// Samples on the plane z = 0 (normal +Z), x and y in [-1, 1], seen from above.
TrfeSamples Plane(int n, std::mt19937_64& rng) {
  TrfeSamples s;
  s.points.resize(n, 3);
  s.normals.resize(n, 3);
  s.wing.assign(n, 0);
  s.part.assign(n, static_cast<std::int8_t>(SpacecraftPart::kBody));
  for (int r = 0; r < n; ++r) {
    s.points.row(r) << TrfeUniform(rng, -1, 1), TrfeUniform(rng, -1, 1), 0.0;
    s.normals.row(r) << 0, 0, 1;
  }
  return s;
}

TrfeSensorOptions Only(bool density, double lidar, double noise, double normal_deg,
                       double outliers) {
  TrfeSensorOptions o;
  o.density = density;
  o.lidar_probability = lidar;
  o.max_range_noise = noise;
  o.max_normal_noise_deg = normal_deg;
  o.max_outliers = outliers;
  return o;
}

// Pixels per area fall with the squared distance: a viewpoint close above x = +1 puts more of
// the kept rows on the +x half than on the -x half.
TEST(TrfeSensor, DensityFavoursTheNearSide) {
  std::mt19937_64 rng(1);
  TrfeSamples s = Plane(4000, rng);
  SenseSamples({Eigen::Vector3d(1.0, 0.0, 0.6)}, Only(true, 0.0, 0.0, 0.0, 0.0), 1.0, rng, &s);
  int near = 0;
  for (int r = 0; r < s.size(); ++r) near += s.points(r, 0) > 0.0;
  EXPECT_GT(near, 0.7 * s.size());
  EXPECT_EQ(s.size(), 4000);  // rows dropped repeat kept ones
}

// Range noise moves each sample along its ray to the viewpoint, nowhere else.
TEST(TrfeSensor, RangeNoiseActsAlongTheRay) {
  std::mt19937_64 rng(2);
  const TrfeSamples clean = Plane(500, rng);
  TrfeSamples s = clean;
  const Eigen::Vector3d view(0.0, 0.0, 3.0);
  SenseSamples({view}, Only(false, 0.0, 0.05, 0.0, 0.0), 1.0, rng, &s);
  double moved = 0.0;
  for (int r = 0; r < s.size(); ++r) {
    const Eigen::Vector3d p0 = clean.points.row(r).transpose(), p = s.points.row(r).transpose();
    const Eigen::Vector3d ray = (view - p0).normalized();
    const Eigen::Vector3d d = p - p0;
    EXPECT_LT((d - d.dot(ray) * ray).norm(), 1e-9);
    moved = std::max(moved, d.norm());
    EXPECT_NEAR(s.normals.row(r).norm(), 1.0, 1e-9);
  }
  EXPECT_GT(moved, 1e-4);  // the per-cloud sigma is uniform in [0, 0.05]: nonzero here
}

// Lidar rows: the kept rows lie in bands; the coordinate across the bands is not uniform.
TEST(TrfeSensor, LidarKeepsBandsOfTheSurface) {
  std::mt19937_64 rng(3);
  TrfeSamples s = Plane(6000, rng);
  SenseSamples({Eigen::Vector3d(0.0, 0.0, 3.0)}, Only(false, 1.0, 0.0, 0.0, 0.0), 1.0, rng, &s);
  // Distinct positions left: the bands keep at most half of the surface.
  std::set<std::pair<double, double>> distinct;
  for (int r = 0; r < s.size(); ++r) distinct.insert({s.points(r, 0), s.points(r, 1)});
  EXPECT_LT(distinct.size(), 0.55 * s.size());
  EXPECT_GT(distinct.size(), 0.15 * s.size());
}

TEST(TrfeSensor, WithoutViewpointsNothingChangesAndBadOptionsAreRefused) {
  std::mt19937_64 rng(4);
  const TrfeSamples clean = Plane(50, rng);
  TrfeSamples s = clean;
  SenseSamples({}, TrfeSensorOptions{}, 1.0, rng, &s);
  EXPECT_EQ(s.points, clean.points);
  TrfeSensorOptions bad;
  bad.probability = 1.5;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = {};
  bad.max_normal_noise_deg = -1;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  EXPECT_NO_THROW(TrfeSensorOptions{}.Validate());
}

}  // namespace
}  // namespace ncslam::sim
