// Removal of isolated outliers (paper III-A, docs/ARCHITECTURE.md 1.1 "outlier removal"): pixels
// that do not belong to any sizeable surface. Two tests, in this order:
//
// 1. Small pieces: valid pixels are grouped into connected surfaces, two pixels being connected
//    when they are neighbours in the image (4-neighbours, plus the nearest valid pixel up to
//    1 + gap_pixels away to the right and below, which bridges sparse lidar rows and small
//    holes) and their depths differ by at most max_jump_per_pixel * z * distance. Surfaces of
//    fewer than min_component_pixels pixels are removed (stereo mismatches, specks of noise,
//    debris).
// 2. Far from the target (only with remove_far_surfaces, off by default), decided per surface:
//    the target is the largest surface that test 1 keeps, joined by every other kept surface
//    whose depth interval comes within max_relative_deviation * (the largest surface's median
//    depth) of the target's interval, and by every surface that comes within touch_pixels of it
//    in the image (a part in front of the target, whatever its depth), grown until nothing more
//    joins; the other surfaces are removed. A surface is never cut.
//    Why off: in space only the target returns depth, and an extended target is not one
//    compact depth interval. On the 1000-frame demo sequence a solar wing 2-6 m away occludes
//    the body at 9.5-11.7 m, separated in the image by the stereo occlusion band; the earlier
//    per-pixel form of this test (|z - median| > 0.5 median) removed half of the target there
//    (the median jumped from the body to the wing at frame 883) and the track was lost for
//    good, and on gaofen_approach it removed up to 7000 target pixels per frame as the wing
//    came closer. Turn it on for scenes with other objects in range and no masks/.
#pragma once

#include <opencv2/core/mat.hpp>

namespace ncslam {

struct DepthOutlierConfig {
  bool enabled = true;
  int min_component_pixels = 50;        // surfaces with fewer valid pixels are removed
  int gap_pixels = 1;                   // missing pixels bridged between connected neighbours
  double max_jump_per_pixel = 0.01;     // times z per pixel of distance (as flying_pixels.h)
  bool remove_far_surfaces = false;     // test 2
  double max_relative_deviation = 0.5;  // surfaces farther than this times the median depth
  int touch_pixels = 8;                 // surfaces this close to the target in the image join it
};

struct DepthOutlierStats {
  int removed_small = 0;      // pixels of surfaces below min_component_pixels
  int removed_far = 0;        // pixels of surfaces far from the target
  double median_depth = 0.0;  // metres, of the pixels kept (0 when none)
};

// depth: CV_32FC1 metres, 0 = invalid; outliers are set to 0 in place. Throws
// std::invalid_argument for a wrong type or bad config.
DepthOutlierStats RemoveDepthOutliers(cv::Mat& depth, const DepthOutlierConfig& config);

}  // namespace ncslam
