// The sliding-window pose graph of one frame (paper eq. 2-4, docs/ARCHITECTURE.md 1.1 "Refinement"):
// vertices are the current frame and its reference frames (T_cam_srf each), edges the inlier 3D
// matches between pairs of vertices, one MatchSetFactor (point-to-point + normal-angle under
// Huber) per edge and one more in its point-to-plane form for the edge's dense associations,
// solved by CeresBackend. Fixed vertices (the gauge, keyframes refined by the
// reconstruction) stay where they are.
#pragma once

#include <vector>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/se3.h"
#include "ncslam/factors/match_set_factor.h"
#include "ncslam/frontends/tracker_config.h"

namespace ncslam {

struct GraphVertex {
  int frame_index = -1;
  SE3 T_cam_srf;
  bool fixed = false;
};

struct GraphEdge {
  int a = -1;  // vertex indices; matches hold p_i in frame a, p_j in frame b
  int b = -1;
  std::vector<PointMatch> matches;
  // Dense associations (point-to-plane, frontends/dense_association.h), same frames.
  std::vector<PointMatch> plane_matches;
};

struct PoseGraphResult {
  std::vector<SE3> T_cam_srf;  // per vertex, after the solve
  SolveReport report;
};

// Throws std::invalid_argument when an edge names a vertex that does not exist or no vertex is
// fixed (the gauge would be free).
PoseGraphResult OptimizePoseGraph(const std::vector<GraphVertex>& vertices,
                                  const std::vector<GraphEdge>& edges, const GraphConfig& config);

}  // namespace ncslam
