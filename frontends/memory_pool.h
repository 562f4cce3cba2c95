// The memory pool of keyframes (paper III-A.1, docs/ARCHITECTURE.md 1.1 "Memory pool").
//
// Frame 0 is always a keyframe and anchors the SRF. A tracked frame becomes a keyframe when its
// rotation geodesic distance to the last keyframe exceeds keyframe_rotation_deg, or when the
// camera moved, relative to the target, by more than keyframe_displacement_ratio times the
// range (relative measures, so the rule works from 40 m to 3 m; no time-interval rule).
//
// For a new frame the pool offers up to K keyframes: those that see the same side of the
// target (visibility: the fraction of a keyframe's target points whose normals face the new
// camera, n . (c - p) / |c - p| > visibility_cos, is at least min_visible_fraction), with the
// smallest rotation geodesic distance to the new frame's predicted pose.
//
// Bounded memory: beyond max_keyframes the most redundant keyframe (the one whose viewpoint is
// closest in rotation to another keyframe's) is dropped; the anchor never is.
#pragma once

#include <memory>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/frontends/feature_extraction.h"
#include "ncslam/frontends/preprocess.h"

namespace ncslam {

struct MemoryPoolConfig {
  double keyframe_rotation_deg = 10.0;       // new keyframe beyond this rotation ...
  double keyframe_displacement_ratio = 0.1;  // ... or this camera displacement / range
  int max_keyframes = 120;                   // bound on the pool (memory)
  int cloud_stride = 8;         // pixels between the target points kept per keyframe, at most ...
  int min_cloud_points = 100;   // ... and less where the stride would keep fewer points than this
  double visibility_cos = 0.1;  // a point faces the camera when n . view > this
  double min_visible_fraction = 0.3;  // of a keyframe's points, to be selectable
};

struct Keyframe {
  int frame_index = -1;
  SE3 T_cam_srf;           // current estimate (tracking, or refined)
  bool fixed = false;      // refined by the reconstruction (xi_nerf): held fixed from then on
  FrameFeatures features;  // camera frame of this keyframe
  std::vector<Eigen::Vector3d> p_cam;  // sparse target cloud with normals, for visibility
  std::vector<Eigen::Vector3d> n_cam;
  double depth_noise = 0.0;   // metres, estimated sigma of the frame's depth (0: unknown)
  double median_depth = 0.0;  // metres, of the target
  double far_depth = 0.0;     // metres, and the noise there (PreprocessStats::far_depth*)
  double far_depth_noise = 0.0;
  double focal = 0.0;  // pixels, fx of the frame's camera
};

// A keyframe's target cloud for visibility and the dense term: every cloud_stride-th pixel, or
// denser where that would keep fewer than min_cloud_points (why: a 1U CubeSat at 3 m covers
// about 900 pixels, and at stride 8 its keyframes kept 13 points, too few for the dense term
// to hold a frame whose features fail). The tracker keeps it in Keyframe::p_cam / n_cam; the
// TRFE training data makes its rendered keyframes' clouds the same way.
OrientedCloud KeyframeCloud(const PreprocessedFrame& pre, const MemoryPoolConfig& pool);

class MemoryPool {
 public:
  explicit MemoryPool(const MemoryPoolConfig& config);

  bool empty() const { return keyframes_.empty(); }
  int size() const { return static_cast<int>(keyframes_.size()); }
  const std::vector<std::shared_ptr<Keyframe>>& keyframes() const { return keyframes_; }
  const Keyframe& anchor() const { return *keyframes_.front(); }
  const Keyframe& last() const { return *last_; }

  // Whether a frame at T_cam_srf should become a keyframe (always, for an empty pool).
  bool ShouldInsert(const SE3& T_cam_srf) const;
  // Adds a keyframe (the first one is the anchor); evicts the most redundant one beyond
  // max_keyframes. Returns the frame index evicted, or -1.
  int Insert(std::shared_ptr<Keyframe> keyframe);
  // Up to k keyframes for a frame predicted at T_cam_srf, by the visibility test and then the
  // smallest rotation geodesic distance (closest first).
  std::vector<std::shared_ptr<Keyframe>> Select(const SE3& T_cam_srf, int k) const;
  // Fraction of the keyframe's target points that face a camera at T_cam_srf.
  double VisibleFraction(const Keyframe& keyframe, const SE3& T_cam_srf) const;

  const MemoryPoolConfig& config() const { return config_; }

 private:
  MemoryPoolConfig config_;
  std::vector<std::shared_ptr<Keyframe>> keyframes_;  // insertion order, anchor first
  std::shared_ptr<Keyframe> last_;
};

}  // namespace ncslam
