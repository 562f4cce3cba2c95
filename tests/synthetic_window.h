// A synthetic sliding window for tests and benchmarks: views of a box-shaped target, matched
// 3D points with normals between pairs of views, point-to-point and normal-angle factors.
// Pose 0 is fixed at the truth (the gauge); the others start perturbed.
#pragma once

#include <random>
#include <vector>

#include "ncslam/core/factor_graph.h"
#include "ncslam/factors/match_set_factor.h"
#include "ncslam/factors/normal_angle_factor.h"
#include "ncslam/factors/point_to_point_factor.h"
#include "tests/test_util.h"

namespace ncslam::test {

struct WindowSpec {
  int num_poses = 6;
  int matches_per_pair = 60;
  bool all_pairs = true;       // false: only pairs (last pose, k), as current-to-memory
  double outlier_ratio = 0.2;  // gross outliers, displaced up to 0.4 m
  double point_noise = 0.001;  // metres, per axis
  double normal_noise = 0.5 * M_PI / 180.0;
  double start_angle = 0.14;        // perturbation of the start, radians (up to)
  double start_translation = 0.06;  // metres (up to, per axis)
  double huber_width = 0.005;
  bool match_sets = false;  // one MatchSetFactor per pair instead of per-match factors
  unsigned seed = 1;
};

struct Window {
  FactorGraph graph;
  std::vector<SE3> truth;
};

inline void AddMatches(const WindowSpec& spec, int i, int j, std::mt19937& rng, Window& w) {
  std::normal_distribution<double> noise(0.0, spec.point_noise), n_noise(0.0, spec.normal_noise);
  std::bernoulli_distribution is_outlier(spec.outlier_ratio);
  std::uniform_real_distribution<double> gross(-0.4, 0.4);
  std::vector<PointMatch> matches;
  for (int m = 0; m < spec.matches_per_pair; ++m) {
    const SurfacePoint s = RandomBoxSurfacePoint(rng, {0.8, 0.5, 0.4});
    Eigen::Vector3d p_i = w.truth[i] * s.p, p_j = w.truth[j] * s.p;
    p_i += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    p_j += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const Eigen::Vector3d n_i = w.truth[i].rotation() * s.n;
    const Eigen::Vector3d n_j =
        SO3Exp(Eigen::Vector3d(n_noise(rng), n_noise(rng), 0.0)) * (w.truth[j].rotation() * s.n);
    if (is_outlier(rng)) p_j += Eigen::Vector3d(gross(rng), gross(rng), gross(rng));
    if (spec.match_sets) {
      matches.push_back({p_i, n_i, p_j, n_j});
      continue;
    }
    w.graph.AddFactor(
        std::make_unique<PointToPointFactor>(PoseKey(i), PoseKey(j), p_i, p_j, spec.huber_width));
    w.graph.AddFactor(std::make_unique<NormalAngleFactor>(
        PoseKey(i), PoseKey(j), p_i, n_i, p_j, n_j,
        NoiseModel::Unit(3).Robust(RobustKernel::Huber(spec.huber_width))));
  }
  if (spec.match_sets) {
    MatchSetOptions options;
    options.huber_width = spec.huber_width;
    w.graph.AddFactor(
        std::make_unique<MatchSetFactor>(PoseKey(i), PoseKey(j), std::move(matches), options));
  }
}

inline Window MakeWindow(const WindowSpec& spec) {
  std::mt19937 rng(spec.seed);
  Window w;
  for (int k = 0; k < spec.num_poses; ++k) {
    const SE3 T(SO3Exp(Eigen::Vector3d(0.0, 0.25 * k, 0.05 * k)),
                Eigen::Vector3d(0.1 * k, -0.05 * k, 5.0 - 0.2 * k));
    w.truth.push_back(T);
    const SE3 start = k == 0 ? T : T * RandomPose(rng, spec.start_angle, spec.start_translation);
    w.graph.AddPose(PoseKey(k), start);
  }
  w.graph.SetFixed(PoseKey(0));
  const int last = spec.num_poses - 1;
  for (int i = 0; i < spec.num_poses; ++i) {
    for (int j = i + 1; j < spec.num_poses; ++j) {
      if (spec.all_pairs || j == last) AddMatches(spec, i, j, rng, w);
    }
  }
  return w;
}

}  // namespace ncslam::test
