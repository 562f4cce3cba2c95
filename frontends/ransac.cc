#include "ncslam/frontends/ransac.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "ncslam/frontends/rigid_fit.h"

namespace ncslam {
namespace {

double Threshold(const RansacConfig& config, const Eigen::Vector3d& p_j) {
  return config.inlier_threshold + config.inlier_threshold_per_metre * std::abs(p_j.z());
}

// Samples needed to draw one all-inlier 3-sample with the given confidence.
int RequiredIterations(double inlier_ratio, double confidence, int cap) {
  const double w3 = inlier_ratio * inlier_ratio * inlier_ratio;
  if (w3 >= 1.0) return 1;
  if (w3 <= 0.0) return cap;
  const double n = std::log(1.0 - confidence) / std::log(1.0 - w3);
  return n >= cap ? cap : std::max(1, static_cast<int>(std::ceil(n)));
}

// No rigid motion maps the sample when one of its distances changes by more than twice the
// threshold.
bool DistancesPreserved(const std::vector<PointMatch>& matches, const int sample[3],
                        const RansacConfig& config) {
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const PointMatch& ma = matches[sample[a]];
      const PointMatch& mb = matches[sample[b]];
      const double d_i = (ma.p_i - mb.p_i).norm();
      const double d_j = (ma.p_j - mb.p_j).norm();
      const double tolerance = Threshold(config, ma.p_j) + Threshold(config, mb.p_j);
      if (std::abs(d_i - d_j) > tolerance) return false;
    }
  }
  return true;
}

}  // namespace

std::vector<int> RansacInliers(const std::vector<PointMatch>& matches, const SE3& T_j_i,
                               const RansacConfig& config) {
  const Eigen::Matrix3d R = T_j_i.RotationMatrix();
  const Eigen::Vector3d& t = T_j_i.translation();
  const bool use_normals = config.max_normal_angle > 0.0;
  const double min_cos = std::cos(config.max_normal_angle);
  std::vector<int> inliers;
  for (int m = 0; m < static_cast<int>(matches.size()); ++m) {
    const PointMatch& match = matches[m];
    const double threshold = Threshold(config, match.p_j);
    if ((R * match.p_i + t - match.p_j).squaredNorm() >= threshold * threshold) continue;
    if (use_normals && (R * match.n_i).dot(match.n_j) < min_cos) continue;
    inliers.push_back(m);
  }
  return inliers;
}

RansacResult EstimateRigidTransformRansac(const std::vector<PointMatch>& matches,
                                          const RansacConfig& config) {
  if (!(config.inlier_threshold > 0.0) || !(config.inlier_threshold_per_metre >= 0.0) ||
      !(config.max_normal_angle >= 0.0) || !(config.min_sample_spread >= 0.0) ||
      !(config.confidence > 0.0 && config.confidence < 1.0) || config.max_iterations < 1 ||
      config.min_inliers < 3 || config.refit_iterations < 0) {
    throw std::invalid_argument(
        "EstimateRigidTransformRansac: need inlier_threshold > 0, inlier_threshold_per_metre >= "
        "0, max_normal_angle >= 0, min_sample_spread >= 0, confidence in (0, 1), max_iterations >= "
        "1, min_inliers >= 3, "
        "refit_iterations >= 0");
  }
  RansacResult result;
  const int n = static_cast<int>(matches.size());
  if (n < 3 || n < config.min_inliers) return result;

  std::mt19937 rng(config.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int needed = config.max_iterations;
  SE3 best_T;
  int best_count = 0;
  while (result.iterations < needed) {
    ++result.iterations;
    int sample[3];
    sample[0] = pick(rng);
    do sample[1] = pick(rng);
    while (sample[1] == sample[0]);
    do sample[2] = pick(rng);
    while (sample[2] == sample[0] || sample[2] == sample[1]);
    if (!DistancesPreserved(matches, sample, config)) continue;
    const Eigen::Vector3d mean_p_j =
        (matches[sample[0]].p_j + matches[sample[1]].p_j + matches[sample[2]].p_j) / 3.0;
    const std::optional<SE3> T =
        FitRigidTransform(matches, {sample[0], sample[1], sample[2]},
                          config.min_sample_spread * Threshold(config, mean_p_j));
    if (!T) continue;
    const int count = static_cast<int>(RansacInliers(matches, *T, config).size());
    if (count > best_count) {
      best_count = count;
      best_T = *T;
      needed = RequiredIterations(static_cast<double>(count) / n, config.confidence,
                                  config.max_iterations);
    }
  }
  if (best_count < 3) return result;

  // Refit on all inliers while they grow.
  std::vector<int> inliers = RansacInliers(matches, best_T, config);
  for (int k = 0; k < config.refit_iterations; ++k) {
    const std::optional<SE3> T = FitRigidTransform(matches, inliers);
    if (!T) break;
    std::vector<int> refit_inliers = RansacInliers(matches, *T, config);
    if (refit_inliers.size() < inliers.size()) break;
    const bool grew = refit_inliers.size() > inliers.size();
    best_T = *T;
    inliers = std::move(refit_inliers);
    if (!grew) break;
  }
  result.T_j_i = best_T;
  result.inliers = std::move(inliers);
  result.success = static_cast<int>(result.inliers.size()) >= config.min_inliers;
  return result;
}

}  // namespace ncslam
