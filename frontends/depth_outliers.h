// Removal of isolated outliers (paper III-A, docs/ARCHITECTURE.md 1.1 "outlier removal"): pixels
// that do not belong to any sizeable surface. Two tests, in this order:
//
// 1. Small pieces: valid pixels are grouped into connected surfaces, two pixels being connected
//    when they are neighbours in the image (4-neighbours, plus the nearest valid pixel up to
//    1 + gap_pixels away to the right and below, which bridges sparse lidar rows and small
//    holes) and their depths differ by at most max_jump_per_pixel * z * distance. Surfaces of
//    fewer than min_component_pixels pixels are removed (stereo mismatches, specks of noise,
//    debris).
// 2. Far from the target: pixels whose depth differs from the median depth of what is left by
//    more than max_relative_deviation * median (in space only the target returns depth, so
//    the median is the target's range).
#pragma once

#include <opencv2/core/mat.hpp>

namespace ncslam {

struct DepthOutlierConfig {
  bool enabled = true;
  int min_component_pixels = 50;        // surfaces with fewer valid pixels are removed
  int gap_pixels = 1;                   // missing pixels bridged between connected neighbours
  double max_jump_per_pixel = 0.01;     // times z per pixel of distance (as flying_pixels.h)
  double max_relative_deviation = 0.5;  // |z - median| above this times the median is removed
};

struct DepthOutlierStats {
  int removed_small = 0;      // pixels of surfaces below min_component_pixels
  int removed_far = 0;        // pixels far from the median depth
  double median_depth = 0.0;  // metres, of the pixels kept by test 1 (0 when none)
};

// depth: CV_32FC1 metres, 0 = invalid; outliers are set to 0 in place. Throws
// std::invalid_argument for a wrong type or bad config.
DepthOutlierStats RemoveDepthOutliers(cv::Mat& depth, const DepthOutlierConfig& config);

}  // namespace ncslam
