#include "ncslam/sim/trfe_sensor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncslam/sim/trfe_augment.h"

namespace ncslam::sim {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("TrfeSensorOptions: " + what);
}

bool Unit(double v) { return v >= 0.0 && v <= 1.0; }

// Replaces every row whose `keep` is false by a random kept row (nothing when none is kept).
void RepeatKept(const std::vector<char>& keep, std::mt19937_64& rng, TrfeSamples* samples) {
  std::vector<int> kept, all(samples->size());
  for (int r = 0; r < samples->size(); ++r) {
    all[r] = r;
    if (keep[r]) kept.push_back(r);
  }
  if (kept.empty()) return;
  for (int r = 0; r < samples->size(); ++r) {
    if (!keep[r]) all[r] = kept[TrfeUniformInt(rng, 0, static_cast<int>(kept.size()) - 1)];
  }
  *samples = samples->Rows(all);
}

}  // namespace

void TrfeSensorOptions::Validate() const {
  Require(Unit(probability) && Unit(lidar_probability), "probabilities must be in [0, 1]");
  Require(max_range_noise >= 0.0 && max_range_noise <= 0.5, "max_range_noise must be in [0, 0.5]");
  Require(max_normal_noise_deg >= 0.0 && max_normal_noise_deg <= 90.0,
          "max_normal_noise_deg must be in [0, 90]");
  Require(max_outliers >= 0.0 && max_outliers <= 0.5, "max_outliers must be in [0, 0.5]");
  Require(outlier_range >= 0.0 && outlier_range <= 2.0, "outlier_range must be in [0, 2]");
}

void SenseSamples(const std::vector<Eigen::Vector3d>& viewpoints, const TrfeSensorOptions& options,
                  double radius, std::mt19937_64& rng, TrfeSamples* samples) {
  if (viewpoints.empty() || samples->size() == 0) return;
  const int n = samples->size();
  // Per row: the nearest viewpoint and the pixel density over the viewpoints it faces.
  std::vector<int> nearest(n, 0);
  std::vector<double> density(n, 0.0);
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (int r = 0; r < n; ++r) {
    const Eigen::Vector3d p = samples->points.row(r).transpose();
    const Eigen::Vector3d normal = samples->normals.row(r).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (size_t v = 0; v < viewpoints.size(); ++v) {
      const Eigen::Vector3d ray = viewpoints[v] - p;
      const double d = ray.norm();
      if (d < best) best = d, nearest[r] = static_cast<int>(v);
      const double facing = normal.dot(ray) / std::max(d, 1e-12);
      if (facing > 0.0) density[r] += facing / (d * d);
    }
    nearest_distance = std::min(nearest_distance, best);
  }
  if (options.density) {
    const double top = *std::max_element(density.begin(), density.end());
    std::vector<char> keep(n, 1);
    for (int r = 0; r < n && top > 0.0; ++r) keep[r] = TrfeUniform(rng) * top <= density[r];
    RepeatKept(keep, rng, samples);
    // The repeated rows keep the nearest viewpoint of the row they repeat.
    for (int r = 0; r < n; ++r) {
      const Eigen::Vector3d p = samples->points.row(r).transpose();
      double best = std::numeric_limits<double>::infinity();
      for (size_t v = 0; v < viewpoints.size(); ++v) {
        const double d = (viewpoints[v] - p).norm();
        if (d < best) best = d, nearest[r] = static_cast<int>(v);
      }
    }
  }
  Eigen::Vector3d main = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : viewpoints) main += v;
  if (TrfeUniform(rng) < options.lidar_probability && main.norm() > 0.0) {
    // Scan lines: bands of the coordinate along a random direction across the main view.
    main.normalize();
    Eigen::Vector3d across = TrfeUnitVector(rng);
    across = (across - across.dot(main) * main);
    if (across.norm() < 1e-6) across = main.unitOrthogonal();
    across.normalize();
    const double period = TrfeUniform(rng, 0.03, 0.12) * radius;
    const double duty = TrfeUniform(rng, 0.25, 0.5), phase = TrfeUniform(rng);
    std::vector<char> keep(n);
    for (int r = 0; r < n; ++r) {
      const double e = samples->points.row(r).dot(across.transpose()) / period + phase;
      keep[r] = e - std::floor(e) < duty;
    }
    RepeatKept(keep, rng, samples);
  }
  const double range_sigma = TrfeUniform(rng, 0.0, options.max_range_noise) * radius;
  const double normal_sigma = TrfeUniform(rng, 0.0, options.max_normal_noise_deg) * M_PI / 180.0;
  const double outliers = TrfeUniform(rng, 0.0, options.max_outliers);
  for (int r = 0; r < n; ++r) {
    const Eigen::Vector3d p = samples->points.row(r).transpose();
    const Eigen::Vector3d ray = viewpoints[nearest[r]] - p;
    const double d = ray.norm();
    if (d <= 0.0) continue;
    const Eigen::Vector3d dir = ray / d;
    const double ratio = d / nearest_distance;
    double shift = range_sigma * ratio * ratio * std::clamp(TrfeGaussian(rng), -3.0, 3.0);
    if (TrfeUniform(rng) < outliers) {
      shift = TrfeUniform(rng, -options.outlier_range, options.outlier_range) * radius;
      samples->part[r] = -1;  // off the surface: no part
    }
    samples->points.row(r) = (p + shift * dir).transpose();
    if (normal_sigma <= 0.0) continue;
    const Eigen::Vector3d normal = samples->normals.row(r).transpose();
    const Eigen::Vector3d g(TrfeGaussian(rng), TrfeGaussian(rng), TrfeGaussian(rng));
    samples->normals.row(r) =
        (normal + normal_sigma * (g - g.dot(normal) * normal)).normalized().transpose();
  }
}

}  // namespace ncslam::sim
