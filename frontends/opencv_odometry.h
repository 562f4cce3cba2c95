// The "peer" tracker: frame-to-frame RGB-D odometry with OpenCV contrib's rgbd module, the
// tracker a CPU user would pick instead of ncslam, run on the same sequences as a baseline.
//
// Methods (cv::rgbd, Odometry::compute between the last frame with depth and the new one):
//   opencv-rgbdicp  RgbdICPOdometry: the photometric and the point-to-plane ICP energies summed
//   opencv-rgbd     RgbdOdometry: photometric (Steinbruecker et al. 2011), depth for the warp
//   opencv-icp      ICPOdometry: point-to-plane ICP on depth alone (KinectFusion)
// Each works on an image pyramid (coarse to fine) from the identity (no motion prediction, as
// OpenCV's own odometry sample does). There is no keyframe, map or relocalisation: errors add
// up from frame to frame, which is what the comparison with ncslam measures.
//
// Poses are T_cam_srf, as ncslam's tracker gives them (tracker.h): the SRF is fixed by the first
// frame with valid target depth (normally frame 0): identity rotation with respect to that
// camera, origin at the centroid of its valid target points. Frame k then gets
// T_cam_srf(k) = T_{cam_k <- cam_ref} * T_cam_srf(ref), ref the last frame with depth.
// OpenCV's Rt of compute(src, dst) maps src points to dst points (p_dst = Rt * p_src, as its
// documentation says; opencv_odometry_test.cc checks it), so src is the reference, dst the
// new frame and Rt = T_{cam_k <- cam_ref}.
//
// The target mask (RgbdFrame::mask) is OpenCV's src/dst mask when the frame has one: the scene
// is the target alone. Valid depth is finite, inside [min_depth_m, max_depth_m] and in the mask.
//
// A frame is lost (ok = false, the last pose held, the note says why) when it has no valid
// depth, when compute() fails (too few correspondences, or a motion beyond the limits below),
// when its images are malformed or its size or intrinsics differ from the reference's. Lost
// frames with depth become the reference (at the held pose, as in OpenCV's sample: the track
// goes on, off by the motion that was missed); frames without depth do not. Track never
// throws for a frame.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/frontends/rgbd_frame.h"

namespace ncslam {

enum class PeerMethod { kRgbdIcp, kRgbd, kIcp };

// "opencv-rgbdicp", "opencv-rgbd", "opencv-icp".
std::string PeerMethodName(PeerMethod method);
// The method of a name given by PeerMethodName; std::nullopt for any other.
std::optional<PeerMethod> ParsePeerMethod(const std::string& name);

// OpenCV's defaults are for a Kinect indoors: depth up to 4 m, 7 cm between corresponding
// depths, 15 cm and 15 degrees per frame at most. Targets here are seen at 0.8-45 m (the CubeSat
// at 0.8-1.6 m, Hubble by lidar at 30-45 m), so the range is widened, and the gates that are
// distances are relative to the target's depth: the median valid depth of the reference frame,
// times the ratio. "Why" per field.
struct PeerOdometryConfig {
  PeerMethod method = PeerMethod::kRgbdIcp;
  // The depth range of ncslam's preprocessing (preprocess.h): OpenCV's [0, 4] m would drop
  // every target but the close CubeSat.
  double min_depth_m = 0.1;
  double max_depth_m = 200.0;
  // A corresponding pair's depths may differ by this times the target depth (OpenCV: 0.07 m
  // flat). Wide gates let in the points that OpenCV's Gaussian depth pyramid blends across the
  // target's silhouette (target depth averaged with the empty background: half the depth at the
  // next level), and those pull the coarse levels off; narrow ones leave the coarse levels too
  // few correspondences to catch the motion along the rays. 0.01 (8 cm at 8 m, 45 cm at 45 m)
  // for the ICP methods: exact on the test's synthetic box at 0.5-3 degrees per frame, where
  // 0.005 sometimes stops 5-10 cm off; on the five presets (seed 1, RgbdICP) mean E_R 20.5 /
  // 23.7 / 41.6 / 67.7 degrees at 0.005 / 0.01 / 0.02 / 0.05. DefaultPeerOdometryConfig gives
  // the photometric method 0.02: without a geometric term its depths agree later, and at 0.01 it
  // fails on some of those synthetic motions by 1-3 degrees.
  double max_depth_diff_ratio = 0.01;
  // compute() fails for a larger motion than these (OpenCV: 0.15 m, 15 degrees): bounds against
  // divergence, not the expected motion. 10 degrees per frame is 300 deg/s at 30 fps (the presets
  // turn at most 1 degree per frame); a turn of theta about the target's centre at depth z moves
  // the camera by 2 z sin(theta / 2) (0.17 z at 10 degrees), so the translation is relative to
  // the target depth.
  double max_translation_ratio = 0.2;
  double max_rotation_deg = 10.0;
  // OpenCV's: the part of the pixels used per level (a random subset of the valid ones beyond
  // it, at least 1000). 0.07 of 640x480 is 21500 points: all of a small target (the CubeSat,
  // Hubble at 45 m), a part of one that fills the view (gaofen_partial: 60000 pixels).
  double max_points_part = 0.07;
  // Iterations per pyramid level, finest level first (OpenCV's order and default); the number
  // of entries is the number of levels.
  std::vector<int> iterations = {7, 7, 7, 10};
  // Photometric methods: pixels whose image gradient is below this (per level, finest first,
  // one per level) are not used. OpenCV's default.
  std::vector<double> min_gradient_magnitudes = {10.0, 10.0, 10.0, 10.0};
};

// The defaults above with the given method (and its depth gate, see max_depth_diff_ratio).
PeerOdometryConfig DefaultPeerOdometryConfig(PeerMethod method);

// Throws std::invalid_argument "PeerOdometryConfig: NAME must be ... (got VALUE)" for the first
// parameter out of its range.
void ValidatePeerOdometryConfig(const PeerOdometryConfig& config);

struct PeerResult {
  int frame_index = -1;
  // The pose is estimated from this frame (or the frame defined the SRF); false: lost.
  bool ok = false;
  // The SRF exists: false only for the frames before the first frame with depth (their pose
  // is the identity and means nothing).
  bool has_pose = false;
  SE3 T_cam_srf;         // this frame's pose; the last pose held when the frame is lost
  double seconds = 0.0;  // time spent in Track (steady clock)
  std::string note;      // why the frame was lost; what defined the SRF
};

class PeerOdometry {
 public:
  // Throws std::invalid_argument for an invalid config (ValidatePeerOdometryConfig).
  explicit PeerOdometry(const PeerOdometryConfig& config);
  ~PeerOdometry();
  PeerOdometry(const PeerOdometry&) = delete;
  PeerOdometry& operator=(const PeerOdometry&) = delete;

  // Tracks one frame (frames in sequence order); see the top of this file.
  PeerResult Track(const RgbdFrame& frame);

  const PeerOdometryConfig& config() const { return config_; }

 private:
  struct State;  // OpenCV's odometry and the reference frame's cache (opencv_odometry.cc)

  PeerOdometryConfig config_;
  std::unique_ptr<State> state_;
};

}  // namespace ncslam
