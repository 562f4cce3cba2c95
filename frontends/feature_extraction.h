// 2D features of the target lifted to 3D (docs/ARCHITECTURE.md 1.1 "Coarse pose": "2D features ...
// lifted to 3D with the depth"). Keypoints are detected in the grey image inside the target mask,
// eroded by mask_erosion_pixels so that no descriptor straddles the silhouette (the background
// is black or stars, different in every frame); each keypoint gets the point
// p_cam on its sub-pixel ray K^-1 [u v 1]^T where the ray meets the tangent plane (point and
// normal n_cam) of the nearest pixel within lift_search_radius that has a valid depth and
// normal (that pixel's z on the ray when the plane is grazing). Keypoints without one are
// dropped.
//
// Detector choice (tools/frontend_eval.cc, defaults, frames k and k + 5 of generated sequences,
// RANSAC on the 3D-filtered matches; rotation error median / 90th percentile in degrees, then
// ms per frame of detection + description + lifting on the 2-core machine):
//
//   sequence (range, depth)             ORB (800 max)      AKAZE              SIFT
//   demo (9 m, stereo)                  0.30 / 0.56, 3.3   0.20 / 0.45, 11    0.16 / 0.42, 14
//   gaofen_specular (12-6 m)            0.23 / 0.60, 3.7   0.20 / 0.44, 14    0.24 / 0.89, 21
//   cubesat_symmetric (1.5 m)           0.31 / 1.4, 1.0    0.24 / 1.0, 3.7    72% fail, 3.8
//   hubble_large_motion (42 m, lidar)   0.47 / 1.0, 2.4    0.74 / 2.1, 6.6    41% fail, 5.3
//
// ORB is the default: within ~0.1 degree of the best near the target, the most robust far from
// it (sparse lidar depth, small target), and 3-5 times faster, which a 30 Hz tracker matching
// against several memory frames needs. The coarse pose is refined by the pose graph anyway.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

#include "ncslam/frontends/preprocess.h"
#include "ncslam/frontends/rgbd_frame.h"

namespace ncslam {

enum class FeatureDetector { kOrb, kAkaze, kSift };

// "orb", "akaze", "sift"; ParseFeatureDetector throws std::invalid_argument naming the valid ones.
std::string FeatureDetectorName(FeatureDetector detector);
FeatureDetector ParseFeatureDetector(const std::string& name);

struct FeatureConfig {
  FeatureDetector detector = FeatureDetector::kOrb;
  int max_features = 800;       // the strongest responses are kept (before lifting)
  int mask_erosion_pixels = 3;  // the target mask is eroded by this before detection
  int lift_search_radius = 1;   // pixels searched for a valid depth and normal (sparse rows)
  int roi_margin = 32;          // pixels around the mask's bounding box given to the detector
  // Lifting on the tangent plane of the depth pixel (see feature_extraction.cc): used when the
  // ray meets the plane at more than this cosine and moves z by at most this fraction.
  double min_plane_cos = 0.2;
  double max_plane_correction = 0.05;
  // ORB (cv::ORB)
  int orb_fast_threshold = 10;    // FAST intensity threshold, 8-bit grey levels
  int orb_levels = 8;             // pyramid levels
  double orb_scale_factor = 1.2;  // pyramid scale step
  // AKAZE (cv::AKAZE, MLDB binary descriptors)
  double akaze_threshold = 0.0003;  // detector response threshold (OpenCV default 0.001)
  // SIFT (cv::SIFT)
  double sift_contrast_threshold = 0.02;  // OpenCV default 0.04
};

struct FrameFeatures {
  int index = -1;                       // frame index
  std::vector<cv::KeyPoint> keypoints;  // pixels, in the full image
  cv::Mat descriptors;                  // one row per keypoint (CV_8U binary or CV_32F)
  std::vector<Eigen::Vector3d> p_cam;   // metres, camera frame
  std::vector<Eigen::Vector3d> n_cam;   // unit, towards the camera
  int detected = 0;                     // keypoints found before lifting

  int size() const { return static_cast<int>(keypoints.size()); }
};

// Throws std::invalid_argument for a bad config or a frame and preprocessed frame that do not
// belong together (sizes). A frame without target gives no features.
FrameFeatures ExtractFeatures(const RgbdFrame& frame, const PreprocessedFrame& preprocessed,
                              const FeatureConfig& config);

}  // namespace ncslam
