// Preprocessing of one RGB-D frame (paper III-A, docs/ARCHITECTURE.md 1.1 "Preprocess"), in this
// order:
//
//   1. range gate: depths that are not finite or outside [min_depth, max_depth] are invalid;
//      with a given mask, depth outside it is dropped (it is not the target)
//   2. edge-preserving denoising of the valid depth (depth_denoise.h)
//   3. flying pixels at depth edges removed (flying_pixels.h)
//   4. isolated outliers removed: small surfaces (and, when asked, surfaces far from the target;
//      depth_outliers.h)
//   5. organised cloud and per-pixel normals, towards the camera (normal_map.h)
//   6. target mask: the given mask AND the valid-depth region, else the valid-depth region (in
//      space nothing but the target returns depth); the region is the valid pixels closed by
//      mask_close_pixels so that sparse lidar rows and small holes make one area, with its
//      enclosed holes filled (fill_holes: stereo returns nothing on textureless panels, which
//      are still the target; holes open to the image border are not filled)
//   7. centroid of the target points
//
// Denoising runs before the edge tests so that sensor noise does not pass for edges; its range
// kernel never mixes surfaces across an edge, so flying pixels stay where they are and are
// found by step 3.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ncslam/frontends/depth_denoise.h"
#include "ncslam/frontends/depth_outliers.h"
#include "ncslam/frontends/flying_pixels.h"
#include "ncslam/frontends/normal_map.h"
#include "ncslam/frontends/rgbd_frame.h"

namespace ncslam {

struct PreprocessConfig {
  double min_depth = 0.1;    // metres: nearer returns are invalid
  double max_depth = 200.0;  // metres: farther returns are invalid
  DepthDenoiseConfig denoise;
  FlyingPixelConfig flying_pixels;
  DepthOutlierConfig outliers;
  NormalConfig normals;
  int mask_close_pixels = 2;  // radius of the closing that makes the valid pixels one region
  bool fill_holes = true;     // enclosed holes of the valid region belong to the target mask
};

struct PreprocessStats {
  int input_valid = 0;    // valid depth pixels in the input
  int removed_range = 0;  // not finite, outside [min_depth, max_depth] or outside the mask
  int removed_flying = 0;
  int removed_small = 0;      // small surfaces (depth_outliers.h test 1)
  int removed_far = 0;        // far from the median depth (test 2)
  int valid = 0;              // valid depth pixels in the output
  int with_normal = 0;        // of those, with a valid normal
  double median_depth = 0.0;  // metres
  double depth_noise = 0.0;   // metres, estimated sigma_n of the input depth (0: not estimated)
  // The far part of the target: the 75th percentile of the kept depths, and sigma_n of the input
  // depth over the kept pixels at least that far (0: not estimated). Match thresholds use them:
  // a frame with a wing at 3 m and the body at 10 m has one sigma_n, the wing's (stereo noise
  // grows with z^2), which is too tight for the body's features.
  double far_depth = 0.0;
  double far_depth_noise = 0.0;
  double ms_denoise = 0.0;   // step 2
  double ms_outliers = 0.0;  // steps 3 and 4
  double ms_normals = 0.0;   // step 5
  double ms_total = 0.0;     // steps 1 to 7
};

struct PreprocessedFrame {
  int index = -1;
  cv::Mat depth;    // CV_32FC1 metres, filtered; 0 where invalid or not the target
  cv::Mat points;   // CV_32FC3 p_cam of each valid pixel, (0, 0, 0) elsewhere
  cv::Mat normals;  // CV_32FC3 unit n_cam towards the camera, (0, 0, 0) where invalid
  cv::Mat mask;     // CV_8UC1, 255 = target region (step 6)
  Eigen::Vector3d centroid_cam = Eigen::Vector3d::Zero();  // mean of the valid points
  int num_points = 0;  // valid depth pixels (= stats.valid); 0: no target depth in this frame
  PreprocessStats stats;
};

// Whether a pixel of PreprocessedFrame::normals carries a normal ((0, 0, 0) marks none).
inline bool HasNormal(const cv::Vec3f& n) { return n[0] != 0.0f || n[1] != 0.0f || n[2] != 0.0f; }

// Throws std::invalid_argument for a frame with missing or wrongly typed images (see
// rgbd_frame.h), images of different sizes, or a bad config. A frame without valid depth is
// returned with num_points == 0 and an empty (all-zero) mask.
PreprocessedFrame Preprocess(const RgbdFrame& frame, const PreprocessConfig& config);

// The valid points with a valid normal, every `stride`-th pixel in u and v (for clouds to merge
// or to show).
struct OrientedCloud {
  std::vector<Eigen::Vector3d> p_cam;
  std::vector<Eigen::Vector3d> n_cam;
};
OrientedCloud ExtractCloud(const PreprocessedFrame& frame, int stride = 1);

}  // namespace ncslam
