// The pose tracker (paper III-A, docs/ARCHITECTURE.md "One frame"): per frame, preprocessing,
// features, matching against the previous frame and up to K memory keyframes, the 3D filter,
// RANSAC for the coarse pose, the refined pose from a window of the keyframe graph
// (keyframe_graph.h: the current frame and its references, eq. 2-4), and the memory pool's
// keyframe rules. Poses are T_cam_srf: the SRF is fixed by frame 0 (identity rotation with
// respect to camera 0, origin at the centroid of frame 0's target points).
//
// States, per frame:
//   initialised   the first frame with enough target features; it defines the SRF
//   tracking      matched and refined (the note says "dense only" when the features failed and
//                 the dense term alone held the frame from the prediction)
//   relocalised   the frame before was lost, or tracking failed (too few inliers, or an
//                 implausible jump from the constant-velocity prediction), and the frame was
//                 found again: by features against the whole memory pool, else by the dense
//                 term alone from the prediction (the note says which)
//   lost          neither: the pose is the constant-velocity prediction, nothing is learnt
//                 from the frame (no keyframe, no velocity update). Frames without target
//                 depth (the target out of view, empty depth) are lost with that reason.
//   waiting       before initialisation (no target seen yet): no pose
//   skipped       the frame's files could not be read (set by the pipeline, which goes on with
//                 the next frame; the note names the file): no pose, nothing learnt
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ncslam/frontends/consistency_filter.h"
#include "ncslam/frontends/keyframe_graph.h"
#include "ncslam/frontends/memory_pool.h"
#include "ncslam/frontends/preprocess.h"
#include "ncslam/frontends/ransac.h"
#include "ncslam/frontends/rgbd_frame.h"
#include "ncslam/frontends/tracker_config.h"

namespace ncslam {

// The adaptive match threshold of tracking.adaptive_thresholds (see tracker_config.h):
// threshold_sigmas * sqrt(depth_noise^2 + (keypoint_sigma_px * z / focal)^2), in metres; 0 when
// off or when the noise, depth or focal length is unknown (the configured rules apply then).
double NoiseMatchThreshold(const TrackingConfig& config, double depth_noise, double z,
                           double focal);

enum class TrackingState { kWaiting, kInitialised, kTracking, kRelocalised, kLost, kSkipped };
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
  bool dense_only = false;  // held (or relocalised) by the dense term alone: the features failed
  std::string note;         // why a frame was lost, etc.
  StageTimings timings;
};

class Tracker {
 public:
  // Throws std::invalid_argument for an invalid config (ValidateTrackerConfig).
  explicit Tracker(const TrackerConfig& config);

  // Frames come in increasing index order (std::invalid_argument otherwise).
  FrameResult Track(const RgbdFrame& frame);

  const MemoryPool& pool() const { return pool_; }
  const TrackerConfig& config() const { return config_; }
  // The keyframe graph: the pool's keyframe poses and their edges. Other modules add their own
  // variables and factors to it and solve their own windows (docs/ARCHITECTURE.md); keyframe
  // poses they commit, and the keyframes they fix, reach the pool at the next frame.
  KeyframeGraph& graph() { return graph_; }
  const KeyframeGraph& graph() const { return graph_; }
  // The last frame's filtered target depth (PreprocessedFrame::depth: metres, 0 where invalid
  // or not the target), what the reconstruction fuses for a new keyframe. Shares the tracker's
  // buffer: valid until the next Track call (clone it to keep it).
  const cv::Mat& last_target_depth() const { return last_target_depth_; }
  // ... and its normals (PreprocessedFrame::normals: CV_32FC3 unit n_cam towards the camera,
  // (0, 0, 0) where there is none), valid likewise.
  const cv::Mat& last_target_normals() const { return last_target_normals_; }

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
  // One reference of the current frame's graph window and its edge to the current frame.
  struct WindowEdge {
    const RefMatch* match = nullptr;  // valid while the frame is localised
    int ref_frame = -1;
    bool in_pool = false;
    bool free = false;                // the reference moves in the solve
    std::vector<PointMatch> inliers;  // feature matches consistent with the coarse pose
    std::vector<PointMatch> plane;    // dense associations of the last usable round
  };
  struct FrameWindow {
    int frame = -1;  // the current frame
    std::vector<WindowEdge> edges;
    std::vector<int> FreeFrames() const;
  };

  // The stages of Track, in the order of the method.
  std::shared_ptr<Keyframe> PrepareFrame(const RgbdFrame& frame, const PreprocessedFrame& pre,
                                         FrameResult& result) const;
  void Initialise(std::shared_ptr<Keyframe> keyframe, const PreprocessedFrame& pre,
                  FrameResult& result);
  // Features against the predicted references, then against the whole pool (re-localisation).
  bool TrackWithFeatures(const Keyframe& current, const PreprocessedFrame& pre,
                         const Eigen::Matrix3d& K, const SE3& T_pred, bool lost_before,
                         FrameResult& result);
  // The dense term alone from the prediction, against the selected fixed keyframes; false when
  // too few associations (dense.min_tracking_matches, or half the largest reference cloud where
  // that is smaller) or, with check_jump, a jump from the prediction.
  bool HoldByDenseTerm(const Keyframe& current, const PreprocessedFrame& pre,
                       const Eigen::Matrix3d& K, const SE3& T_pred, bool check_jump,
                       FrameResult& result);
  void MarkLost(int frame, const SE3& T_pred, FrameResult& result);
  // Velocity, keyframe decision, the graph's bookkeeping (edges kept between keyframes, the
  // previous frame's variable released, the evicted keyframe removed).
  void Accept(std::shared_ptr<Keyframe> keyframe, const PreprocessedFrame& pre,
              FrameResult& result);

  // The steps of Localise: coarse pose from the best reference, the graph window, its gauge,
  // the memory edges, the refinement, the checks.
  bool Localise(const std::vector<RefMatch>& matched, const PreprocessedFrame& pre,
                const Eigen::Matrix3d& K, int frame, const SE3& T_pred, bool check_jump,
                int min_inliers, FrameResult& result);
  const RefMatch* BestReference(const std::vector<RefMatch>& matched, int min_inliers,
                                FrameResult& result) const;
  FrameWindow BuildWindow(const std::vector<RefMatch>& matched, int frame,
                          const SE3& T_coarse) const;
  void ChooseGauge(FrameWindow& window) const;
  void AddMemoryEdges(const FrameWindow& window);
  // Dense rounds, or the feature graph when no round had associations.
  SolveReport Refine(FrameWindow& window, const PreprocessedFrame& pre, const Eigen::Matrix3d& K,
                     FrameResult& result);

  SE3 Predict(int frame_index) const;
  std::vector<Reference> References(const SE3& T_pred) const;
  // The RANSAC and 3D-filter thresholds for matches between frames a and b.
  Thresholds PairThresholds(const Keyframe& a, const Keyframe& b) const;
  RefMatch MatchReference(const Reference& ref, const Keyframe& current,
                          StageTimings& timings) const;
  // MatchReference for every reference, in parallel; the stage times are summed into timings.
  std::vector<RefMatch> MatchReferences(const std::vector<Reference>& refs, const Keyframe& current,
                                        StageTimings& timings) const;
  // The feature edge between two memory keyframes, added to the graph once per pair: the
  // matches consistent with their current poses.
  void EnsureKeyframeEdge(const Keyframe& a, const Keyframe& b);
  // The current frame's edges in the graph: the feature inliers, or the dense associations.
  void SetFrameEdges(const FrameWindow& window, bool dense);
  // The point-to-plane associations of each memory reference under the graph's poses; returns
  // their total.
  int AssociateDense(FrameWindow& window, const PreprocessedFrame& pre,
                     const Eigen::Matrix3d& K) const;
  // ICP rounds (dense_association.h): associate, solve with the current frame held by its
  // dense edges alone, repeat. Returns the last usable solve; result.dense_matches is 0 (and the
  // report unusable) when no round succeeded.
  SolveReport DenseRounds(FrameWindow& window, const PreprocessedFrame& pre,
                          const Eigen::Matrix3d& K, FrameResult& result);
  bool IsJump(const SE3& T, const SE3& T_pred) const;
  // The pool's cached poses and fixed flags from the graph (other modules may have moved them).
  void SyncPoolFromGraph();

  TrackerConfig config_;
  MemoryPool pool_;
  KeyframeGraph graph_;
  cv::Mat last_target_depth_;
  cv::Mat last_target_normals_;
  std::shared_ptr<Keyframe> previous_;  // last successfully tracked frame
  bool previous_in_pool_ = false;
  std::optional<SE3> velocity_;  // T_c(k)_c(k-1) between the last two tracked frames
  int previous_index_ = -1;
  std::set<std::pair<int, int>> keyframe_pairs_;  // keyframe pairs whose edge is settled
  FrameWindow accepted_;  // the window of the frame just localised, for Accept
};

}  // namespace ncslam
