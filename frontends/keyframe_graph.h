// The keyframe graph, the tracker's side (docs/ARCHITECTURE.md, "The keyframe graph"): one
// persistent FactorGraph that holds the pose T_cam_srf of every memory-pool keyframe under
// PoseKey(frame_index), the previous frame and the current one, and MatchSetFactor edges
// between them (paper eq. 2-4): feature matches as point-to-point + normal-angle under Huber,
// dense associations (frontends/dense_association.h) as point-to-plane. Edges between two
// keyframes stay as long as both keyframes do; removing a frame removes its edges. The current
// frame's edges are replaced at every solve and go with it unless it becomes a keyframe.
//
// Each per-frame solve is a window (core/graph_window.h): the current frame, and the references
// free to move (graph.optimize_memory_poses); every other frame an edge reaches holds still.
// Later modules add their own variables and factors to graph() (T_srf_trf and the TRF
// alignment factors, the reconstruction's field) and solve their own windows of it.
#pragma once

#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/factor_graph.h"
#include "ncslam/core/se3.h"
#include "ncslam/factors/point_match.h"
#include "ncslam/frontends/tracker_config.h"

namespace ncslam {

class KeyframeGraph {
 public:
  explicit KeyframeGraph(const GraphConfig& config);

  // The whole graph, shared with the other modules (its methods are thread-safe).
  FactorGraph& graph() { return graph_; }
  const FactorGraph& graph() const { return graph_; }

  // Frames are pose variables PoseKey(frame). AddFrame throws std::invalid_argument when the
  // frame is already there; RemoveFrame removes its edges too and returns how many went.
  void AddFrame(int frame, const SE3& T_cam_srf);
  size_t RemoveFrame(int frame);
  bool HasFrame(int frame) const;
  SE3 Pose(int frame) const;
  void SetPose(int frame, const SE3& T_cam_srf);
  bool IsFixed(int frame) const;
  void SetFixed(int frame, bool fixed);

  // Edges from frame i to frame j (p_i in camera i, p_j in camera j): one MatchSetFactor for
  // the feature matches and one in point-to-plane form for the dense associations (none for an
  // empty list). Returns how many factors were added.
  int AddEdge(int frame_i, int frame_j, const std::vector<PointMatch>& matches,
              const std::vector<PointMatch>& plane_matches);
  // Removes every edge of the frame (it stays); returns how many went.
  size_t RemoveEdges(int frame);
  bool HasEdge(int frame_a, int frame_b) const;
  size_t NumFrames() const { return graph_.NumVariables(); }
  size_t NumEdges() const { return graph_.NumFactors(); }

  // Optimises the window of the given frames (fixed frames among them stay); the frames their
  // edges reach hold them in place. Throws std::invalid_argument for a frame not in the graph.
  SolveReport Solve(const std::vector<int>& free_frames);

 private:
  GraphConfig config_;
  FactorGraph graph_;
  CeresBackend backend_;
};

}  // namespace ncslam
