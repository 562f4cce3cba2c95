// The pose tracker (paper III-A, docs/ARCHITECTURE.md 1.1): per frame, preprocessing, features, matching
// against the previous frame and up to K memory keyframes, the 3D filter, RANSAC for the coarse
// pose, the sliding-window pose graph for the refined pose, and the memory pool's keyframe
// rules. Poses are T_cam_srf: the SRF is fixed by frame 0 (identity rotation with respect to
// camera 0, origin at the centroid of frame 0's target points).
//
// States, per frame:
//   initialised   the first frame with enough target features; it defines the SRF
//   tracking      matched and refined
//   relocalised   tracking was lost (too few inliers, or an implausible jump from the
//                 constant-velocity prediction) and the frame was found again against the
//                 whole memory pool
//   lost          neither: the pose is the constant-velocity prediction, nothing is learnt
//                 from the frame (no keyframe, no velocity update). Frames without target
//                 depth (the target out of view, empty depth) are lost with that reason.
//   waiting       before initialisation (no target seen yet): no pose
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ncslam/frontends/memory_pool.h"
#include "ncslam/frontends/pose_graph.h"
#include "ncslam/frontends/rgbd_frame.h"
#include "ncslam/frontends/tracker_config.h"

namespace ncslam {

// The adaptive match threshold of tracking.adaptive_thresholds (see tracker_config.h):
// threshold_sigmas * sqrt(depth_noise^2 + (keypoint_sigma_px * z / focal)^2), in metres; 0 when
// off or when the noise, depth or focal length is unknown (the configured rules apply then).
double NoiseMatchThreshold(const TrackingConfig& config, double depth_noise, double z,
                           double focal);

enum class TrackingState { kWaiting, kInitialised, kTracking, kRelocalised, kLost };
std::string TrackingStateName(TrackingState state);

struct StageTimings {
  double preprocess_ms = 0.0;
  double features_ms = 0.0;
  // The next three are summed over the references, which are matched in parallel on the
  // cores (cv::parallel_for_): with two cores they may add up to more than their wall time.
  double matching_ms = 0.0;  // descriptor matching and lifting, all references
  double filter_ms = 0.0;    // 3D consistency filter
  double ransac_ms = 0.0;
  double graph_ms = 0.0;  // building and solving the pose graph, dense association included
  double total_ms = 0.0;
};

struct FrameResult {
  int frame_index = -1;
  TrackingState state = TrackingState::kWaiting;
  bool has_pose = false;
  SE3 T_cam_srf;
  int references = 0;  // frames matched (previous frame and memory keyframes)
  int inliers = 0;     // RANSAC inliers against the best reference
  int graph_vertices = 0;
  int graph_edges = 0;
  int dense_matches = 0;  // point-to-plane associations in the last graph solve
  bool keyframe = false;
  std::string note;  // why a frame was lost, etc.
  StageTimings timings;
};

class Tracker {
 public:
  // Throws std::invalid_argument for an invalid config (ValidateTrackerConfig).
  explicit Tracker(const TrackerConfig& config);

  FrameResult Track(const RgbdFrame& frame);

  const MemoryPool& pool() const { return pool_; }
  const TrackerConfig& config() const { return config_; }

 private:
  struct Reference {
    std::shared_ptr<Keyframe> keyframe;  // the frame's data (the previous frame: not in the pool)
    bool in_pool = false;
  };
  struct Thresholds {
    RansacConfig ransac;
    ConsistencyFilterConfig filter;
  };
  struct RefMatch {
    Reference ref;
    Thresholds thresholds;
    std::vector<PointMatch> matches;  // p_i in the reference, p_j in the current frame
    RansacResult ransac;
  };

  SE3 Predict(int frame_index) const;
  std::vector<Reference> References(const SE3& T_pred) const;
  // The RANSAC and 3D-filter thresholds for matches between frames a and b.
  Thresholds PairThresholds(const Keyframe& a, const Keyframe& b) const;
  RefMatch MatchReference(const Reference& ref, const Keyframe& current,
                          StageTimings& timings) const;
  // MatchReference for every reference, in parallel; the stage times are summed into timings.
  std::vector<RefMatch> MatchReferences(const std::vector<Reference>& refs, const Keyframe& current,
                                        StageTimings& timings) const;
  // Matches between two memory keyframes (cached): inliers of their RANSAC.
  const std::vector<PointMatch>& KeyframeMatches(const Keyframe& a, const Keyframe& b);
  // Coarse pose from the best reference, then the pose graph. Returns false when too few
  // inliers or the result jumps from the prediction.
  bool Localise(const std::vector<RefMatch>& matched, const FrameFeatures& current,
                const PreprocessedFrame& pre, const Eigen::Matrix3d& K, const SE3& T_pred,
                bool check_jump, int min_inliers, FrameResult& result);
  // The point-to-plane associations of each memory reference's edge (edges[a] belongs to
  // used[a], vertex a + 1) under the vertices' poses; returns their total.
  int AssociateDense(const std::vector<const RefMatch*>& used,
                     const std::vector<GraphVertex>& vertices, const PreprocessedFrame& pre,
                     const Eigen::Matrix3d& K, std::vector<GraphEdge>& edges) const;
  bool IsJump(const SE3& T, const SE3& T_pred) const;
  // ICP rounds (dense_association.h): associate under the vertices' poses, solve with the
  // current frame held by its dense edges alone, move the vertices there. Returns the last
  // usable solve; result.dense_matches is 0 (and the result unusable) when no round succeeded.
  PoseGraphResult DenseRounds(const std::vector<const RefMatch*>& used,
                              std::vector<GraphVertex>& vertices,
                              const std::vector<GraphEdge>& edges, const PreprocessedFrame& pre,
                              const Eigen::Matrix3d& K, FrameResult& result) const;
  // The frame from the prediction and the dense term alone, against the selected fixed
  // keyframes; false when fewer than dense.min_tracking_matches associations or a jump.
  bool LocaliseDense(const Keyframe& current, const PreprocessedFrame& pre,
                     const Eigen::Matrix3d& K, const SE3& T_pred, FrameResult& result);

  TrackerConfig config_;
  MemoryPool pool_;
  std::shared_ptr<Keyframe> previous_;  // last successfully tracked frame
  std::optional<SE3> velocity_;         // T_c(k)_c(k-1) between the last two tracked frames
  int previous_index_ = -1;
  std::map<std::pair<int, int>, std::vector<PointMatch>> keyframe_matches_;
};

}  // namespace ncslam
