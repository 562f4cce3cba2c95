#include "ncslam/sim/trfe_augment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace ncslam::sim {
namespace {

double DegToRad(double degrees) { return degrees * M_PI / 180.0; }

// Two unit vectors completing `d` (unit) to an orthonormal basis.
void Complete(const Eigen::Vector3d& d, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  const Eigen::Vector3d helper =
      std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *u = d.cross(helper).normalized();
  *v = d.cross(*u);
}

}  // namespace

double TrfeUniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double TrfeUniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * TrfeUniform(rng);
}

int TrfeUniformInt(std::mt19937_64& rng, int lo, int hi) {
  const int k = lo + static_cast<int>(TrfeUniform(rng) * (static_cast<double>(hi) - lo + 1.0));
  return std::min(k, hi);
}

double TrfeGaussian(std::mt19937_64& rng) {
  const double u1 = 1.0 - TrfeUniform(rng);  // (0, 1]: the log stays finite
  const double u2 = TrfeUniform(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Eigen::Vector3d TrfeUnitVector(std::mt19937_64& rng) {
  const double z = TrfeUniform(rng, -1.0, 1.0), phi = TrfeUniform(rng, 0.0, 2.0 * M_PI);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Eigen::Matrix3d TrfeUniformRotation(std::mt19937_64& rng) {
  Eigen::Quaterniond q;
  do {
    q.coeffs() << TrfeGaussian(rng), TrfeGaussian(rng), TrfeGaussian(rng), TrfeGaussian(rng);
  } while (q.norm() < 1e-9);
  return q.normalized().toRotationMatrix();
}

std::vector<Eigen::Vector3d> DrawViewpoints(const TrfeVisibilityOptions& options, double radius,
                                            std::mt19937_64& rng) {
  const Eigen::Vector3d main = TrfeUnitVector(rng);
  Eigen::Vector3d u, v;
  Complete(main, &u, &v);
  const int count = TrfeUniformInt(rng, options.min_views, options.max_views);
  const double min_cos = std::cos(DegToRad(options.cone_half_angle_deg));
  std::vector<Eigen::Vector3d> viewpoints;
  for (int k = 0; k < count; ++k) {
    // Uniform on the spherical cap: cos(theta) uniform in [cos(half angle), 1].
    const double c = TrfeUniform(rng, min_cos, 1.0), phi = TrfeUniform(rng, 0.0, 2.0 * M_PI);
    const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
    const Eigen::Vector3d d = c * main + s * (std::cos(phi) * u + std::sin(phi) * v);
    viewpoints.push_back(TrfeUniform(rng, options.min_distance, options.max_distance) * radius * d);
  }
  return viewpoints;
}

bool VisibleFromAny(const TrfeShape& shape, int i, const std::vector<Eigen::Vector3d>& viewpoints,
                    const TrfeVisibilityOptions& options) {
  const Eigen::Vector3d p = shape.samples.points.row(i).transpose();
  const Eigen::Vector3d n = shape.samples.normals.row(i).transpose();
  const Eigen::Vector3d origin = p + options.ray_offset * shape.radius * n;
  for (const Eigen::Vector3d& viewpoint : viewpoints) {
    const Eigen::Vector3d to_view = viewpoint - p;
    if (n.dot(to_view) <= options.min_facing_cosine * to_view.norm()) continue;
    // The viewpoint lies outside the model's bounding ball, so nothing beyond it can be hit and
    // the unbounded ray tests the segment.
    if (!shape.scene->Occluded(origin, viewpoint - origin)) return true;
  }
  return false;
}

bool ReachableFromOutside(const EmbreeScene& scene, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& n, double offset, int rays, std::mt19937_64& rng) {
  const Eigen::Vector3d origin = p + offset * n;
  for (int k = 0; k < rays; ++k) {
    Eigen::Vector3d d = TrfeUnitVector(rng);
    if (d.dot(n) < 0.0) d = -d;
    if (!scene.Occluded(origin, d)) return true;
  }
  return false;
}

bool TrfeCrop::Contains(const Eigen::Vector3d& p) const {
  if (ball) return (p - centre).norm() <= half_size.x();
  return ((p - centre).cwiseAbs().array() <= half_size.array()).all();
}

std::vector<TrfeCrop> DrawCrops(const TrfeShape& shape, const TrfeCropOptions& options,
                                std::mt19937_64& rng) {
  const int count = TrfeUniformInt(rng, options.min_crops, options.max_crops);
  std::vector<TrfeCrop> crops(count);
  for (TrfeCrop& crop : crops) {
    crop.centre = shape.samples.points.row(TrfeUniformInt(rng, 0, shape.samples.size() - 1));
    crop.ball = TrfeUniform(rng) < options.ball_probability;
    for (int a = 0; a < (crop.ball ? 1 : 3); ++a) {
      crop.half_size[a] = TrfeUniform(rng, options.min_size, options.max_size) * shape.radius;
    }
    if (crop.ball) crop.half_size.setConstant(crop.half_size.x());
  }
  // Drawn after the regular crops and only when asked for, so that the default keeps its draws.
  // Only on `nosym` shapes: a symmetric one (two equal wings) that loses a wing looks like a
  // one-winged `nosym` one and would teach the classifier the wrong category.
  if (options.side_share > 0.0 && shape.category == ShapeCategory::kNoSymmetry &&
      TrfeUniform(rng) < options.side_share) {
    const double side = TrfeUniform(rng) < 0.5 ? 1.0 : -1.0;
    const double at = TrfeUniform(rng, options.min_side, options.max_side) * shape.radius;
    // A box along the body axes holding every sample beyond y = side * at (|p| <= radius).
    TrfeCrop beyond;
    beyond.ball = false;
    beyond.half_size.setConstant(2.0 * shape.radius);
    beyond.centre = Eigen::Vector3d(0.0, side * (at + 2.0 * shape.radius), 0.0);
    crops.push_back(beyond);
  }
  return crops;
}

std::vector<int> SelectSamples(const TrfeShape& shape,
                               const std::vector<Eigen::Vector3d>& viewpoints,
                               const TrfeVisibilityOptions& visibility,
                               const std::vector<TrfeCrop>& crops, int wanted,
                               std::mt19937_64& rng) {
  const int n = shape.samples.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> kept;
  kept.reserve(std::max(0, std::min(wanted, n)));
  // A lazy Fisher-Yates shuffle: position k receives a uniform pick of the samples not yet seen.
  for (int k = 0; k < n && static_cast<int>(kept.size()) < wanted; ++k) {
    std::swap(order[k], order[TrfeUniformInt(rng, k, n - 1)]);
    const int i = order[k];
    const Eigen::Vector3d p = shape.samples.points.row(i).transpose();
    if (std::any_of(crops.begin(), crops.end(),
                    [&](const TrfeCrop& crop) { return crop.Contains(p); })) {
      continue;
    }
    if (!viewpoints.empty() && !VisibleFromAny(shape, i, viewpoints, visibility)) continue;
    kept.push_back(i);
  }
  return kept;
}

Eigen::Vector2d DrawPanelAngles(const std::vector<SE3>& symmetries,
                                const TrfeArticulationOptions& options, std::mt19937_64& rng) {
  bool opposite = false;
  for (const SE3& symmetry : symmetries) {
    const Eigen::Vector3d y_image = symmetry.RotationMatrix().col(1);
    if (std::abs(y_image.y()) < 1.0 - 1e-6) return Eigen::Vector2d::Zero();
    opposite |= y_image.y() < 0.0;
  }
  const double max_angle = DegToRad(options.max_angle_deg);
  const double plus = TrfeUniform(rng, -max_angle, max_angle);
  if (opposite) return {plus, -plus};
  const double other = TrfeUniform(rng, -max_angle, max_angle);  // drawn either way
  return {plus, TrfeUniform(rng, 0.0, 1.0) < options.same_angle_share ? plus : other};
}

void ArticulatePanels(const std::array<Eigen::Vector3d, 2>& panel_centroids,
                      const Eigen::Vector2d& angles, TrfeSamples* samples) {
  const Eigen::Matrix3d R[2] = {
      Eigen::AngleAxisd(angles[0], Eigen::Vector3d::UnitY()).toRotationMatrix(),
      Eigen::AngleAxisd(angles[1], Eigen::Vector3d::UnitY()).toRotationMatrix()};
  for (int r = 0; r < samples->size(); ++r) {
    if (samples->wing[r] == 0) continue;
    const int w = samples->wing[r] > 0 ? 0 : 1;
    const Eigen::Vector3d p = samples->points.row(r).transpose() - panel_centroids[w];
    samples->points.row(r) = (panel_centroids[w] + R[w] * p).transpose();
    samples->normals.row(r) = (R[w] * samples->normals.row(r).transpose()).transpose();
  }
}

Eigen::Vector3d DrawScaleFactors(const std::vector<SE3>& symmetries,
                                 const TrfeScalingOptions& options, std::mt19937_64& rng) {
  // Axis a takes the factor of axis group[a]: the lowest axis a symmetry maps it to or from.
  int group[3] = {0, 1, 2};
  for (const SE3& symmetry : symmetries) {
    const Eigen::Matrix3d R = symmetry.RotationMatrix();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == j || std::abs(R(j, i)) < 1e-6) continue;
        const int low = std::min(group[i], group[j]), high = std::max(group[i], group[j]);
        for (int& g : group) g = g == high ? low : g;
      }
    }
  }
  const double lo = std::log(options.min_factor), hi = std::log(options.max_factor);
  Eigen::Vector3d factors;
  for (int a = 0; a < 3; ++a) {
    factors[a] = group[a] == a ? std::exp(TrfeUniform(rng, lo, hi)) : factors[group[a]];
  }
  return factors;
}

void ScaleAnisotropic(const Eigen::Vector3d& factors, TrfeSamples* samples) {
  samples->points.array().rowwise() *= factors.transpose().array();
  samples->normals.array().rowwise() /= factors.transpose().array();
  samples->normals.rowwise().normalize();
}

void Jitter(const TrfeJitterOptions& options, double radius, std::mt19937_64& rng,
            TrfeSamples* samples) {
  const double sigma = options.sigma * radius, limit = options.clip * sigma;
  const double normal_sigma = DegToRad(options.normal_sigma_deg);
  for (int r = 0; r < samples->size(); ++r) {
    for (int a = 0; a < 3; ++a) {
      samples->points(r, a) += std::clamp(sigma * TrfeGaussian(rng), -limit, limit);
    }
    if (normal_sigma <= 0.0) continue;
    const Eigen::Vector3d n = samples->normals.row(r).transpose();
    const Eigen::Vector3d g(TrfeGaussian(rng), TrfeGaussian(rng), TrfeGaussian(rng));
    samples->normals.row(r) = (n + normal_sigma * (g - g.dot(n) * n)).normalized().transpose();
  }
}

}  // namespace ncslam::sim
