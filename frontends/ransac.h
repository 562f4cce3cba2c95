// RANSAC for the coarse pose between two frames (docs/ARCHITECTURE.md 1.1 "RANSAC over 3-point
// samples with the closed-form least-squares (Umeyama/Kabsch) solution; the hypothesis with most
// inliers is the coarse pose").
//
// Each iteration draws 3 distinct matches (seeded, deterministic), skips the sample when its
// pairwise distances differ between the frames by more than twice the inlier threshold (no
// rigid motion can fit it) or when it is degenerate (its points within min_sample_spread
// thresholds of a line), fits T_j_i with rigid_fit.h and counts the inliers:
//
//   |T_j_i p_i - p_j| < inlier_threshold + inlier_threshold_per_metre * z(p_j)
//   and, when max_normal_angle > 0, angle(R_j_i n_i, n_j) < max_normal_angle.
//
// The iteration count adapts to the best inlier ratio w so far, N = log(1 - confidence) /
// log(1 - w^3), capped at max_iterations. The hypothesis with most inliers is then refit on all
// its inliers, the inliers recounted, and so on while they grow (up to refit_iterations).
#pragma once

#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/factors/point_match.h"

namespace ncslam {

struct RansacConfig {
  double inlier_threshold = 0.005;           // metres, at zero range
  double inlier_threshold_per_metre = 0.01;  // added per metre of depth (noise grows with z)
  double max_normal_angle = 0.0;             // radians; 0: normals are not used by RANSAC
  double min_sample_spread = 0.25;  // times the threshold: samples closer to a line are skipped
  double confidence = 0.999;        // of drawing at least one all-inlier sample
  int max_iterations = 2000;        // cap on samples drawn
  int min_inliers = 6;              // fewer: success = false
  int refit_iterations = 3;         // refit on all inliers and recount, while they grow
  unsigned seed = 1;
};

struct RansacResult {
  bool success = false;
  SE3 T_j_i;                 // maps points of frame i into frame j: p_j = T_j_i * p_i
  std::vector<int> inliers;  // indices into the matches, ascending
  int iterations = 0;        // samples drawn
};

// Throws std::invalid_argument for a bad config. Fewer than 3 matches (or min_inliers) give
// success = false.
RansacResult EstimateRigidTransformRansac(const std::vector<PointMatch>& matches,
                                          const RansacConfig& config);

// Indices of the matches that are inliers of T_j_i under the config's thresholds.
std::vector<int> RansacInliers(const std::vector<PointMatch>& matches, const SE3& T_j_i,
                               const RansacConfig& config);

}  // namespace ncslam
