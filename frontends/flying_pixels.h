// Removal of flying pixels (paper III-A, docs/ARCHITECTURE.md 1.1 "outlier removal"): at a depth
// edge a sensor returns mixed depths between the two surfaces, points that float in the gap. A
// pixel p is flying when, along one of the four lines through it (horizontal, vertical, two
// diagonals), the valid pixels `step` pixels away on both sides differ from its depth by more than
//
//   max_jump_per_pixel * z(p) * step
//
// i.e. it is off both neighbouring surfaces. The threshold is relative to the range because
// the spacing between pixels, and with it any depth step on a slanted surface, grows with z:
// max_jump_per_pixel = 0.01 keeps surfaces up to ~80 degrees from fronto-parallel at 600 px
// focal length (tan 80 deg / 600 px); steeper ones are unreliable anyway. Looking `step` = 2 pixels
// away catches transition bands up to 3 pixels wide; a pixel on either side of a clean edge has at
// most one side of each line across the edge, and is kept. Lines with a missing pixel on either
// side say nothing (sparse lidar rows, silhouettes against empty space). Spikes (single pixels off
// their surface) go as well.
#pragma once

#include <opencv2/core/mat.hpp>

namespace ncslam {

struct FlyingPixelConfig {
  bool enabled = true;
  int step = 2;                      // pixels between p and the neighbours it is compared with
  double max_jump_per_pixel = 0.01;  // times z(p) per pixel of distance (see above)
};

// depth: CV_32FC1 metres, 0 = invalid; flying pixels are set to 0 in place. Returns how many
// were removed. Throws std::invalid_argument for a wrong type or bad config.
int RemoveFlyingPixels(cv::Mat& depth, const FlyingPixelConfig& config);

}  // namespace ncslam
