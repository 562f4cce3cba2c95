// Descriptor matching between two frames' features (docs/ARCHITECTURE.md 1.1 "2D features matched
// between the new frame and memory frames"): brute force with the descriptor's norm (Hamming for
// binary ORB/AKAZE descriptors, L2 for SIFT), Lowe's ratio test (the best match must be clearly
// better than the second best) and a mutual check (i's best match in j has i as its best match
// in i). The matches are then lifted to 3D pairs (PointMatch) for the 3D filter and RANSAC.
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

#include "ncslam/factors/point_match.h"
#include "ncslam/frontends/feature_extraction.h"

namespace ncslam {

struct MatchConfig {
  double ratio = 0.8;        // keep when best distance < ratio * second-best distance
  bool mutual_check = true;  // keep only mutual best matches
  int max_matches = 500;     // the lowest-distance ones are kept (bounds the 3D filter's cost)
};

struct DescriptorMatch {
  int i = -1;             // feature index in frame i
  int j = -1;             // feature index in frame j
  float distance = 0.0f;  // descriptor distance
};

// descriptors: one row per feature, CV_8U (binary, Hamming) or CV_32F (L2), the same type and
// width in both. Returns matches ordered by increasing distance. Throws std::invalid_argument
// for mismatched descriptor types or a bad config.
std::vector<DescriptorMatch> MatchDescriptors(const cv::Mat& descriptors_i,
                                              const cv::Mat& descriptors_j,
                                              const MatchConfig& config);

inline std::vector<DescriptorMatch> MatchFeatures(const FrameFeatures& features_i,
                                                  const FrameFeatures& features_j,
                                                  const MatchConfig& config) {
  return MatchDescriptors(features_i.descriptors, features_j.descriptors, config);
}

// The 3D pairs (p_i, n_i, p_j, n_j) of the matches, in the same order.
std::vector<PointMatch> ToPointMatches(const FrameFeatures& features_i,
                                       const FrameFeatures& features_j,
                                       const std::vector<DescriptorMatch>& matches);

}  // namespace ncslam
