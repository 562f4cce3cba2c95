#include "ncslam/frontends/keyframe_graph.h"

#include <memory>

#include "ncslam/core/graph_window.h"
#include "ncslam/factors/match_set_factor.h"

namespace ncslam {
namespace {

CeresBackendOptions SolverOptions(const GraphConfig& config) {
  CeresBackendOptions options;
  options.max_iterations = config.max_iterations;
  return options;
}

}  // namespace

KeyframeGraph::KeyframeGraph(const GraphConfig& config)
    : config_(config), backend_(SolverOptions(config)) {}

void KeyframeGraph::AddFrame(int frame, const SE3& T_cam_srf) {
  graph_.AddPose(PoseKey(frame), T_cam_srf);
}

size_t KeyframeGraph::RemoveFrame(int frame) { return graph_.RemoveVariable(PoseKey(frame)); }

bool KeyframeGraph::HasFrame(int frame) const { return graph_.HasVariable(PoseKey(frame)); }

SE3 KeyframeGraph::Pose(int frame) const { return graph_.PoseValue(PoseKey(frame)); }

void KeyframeGraph::SetPose(int frame, const SE3& T_cam_srf) {
  graph_.SetPoseValue(PoseKey(frame), T_cam_srf);
}

bool KeyframeGraph::IsFixed(int frame) const { return graph_.IsFixed(PoseKey(frame)); }

void KeyframeGraph::SetFixed(int frame, bool fixed) { graph_.SetFixed(PoseKey(frame), fixed); }

int KeyframeGraph::AddEdge(int frame_i, int frame_j, const std::vector<PointMatch>& matches,
                           const std::vector<PointMatch>& plane_matches) {
  MatchSetOptions options;
  options.huber_width = config_.huber_width;
  options.use_normals = config_.use_normals;
  options.normal_weight = config_.normal_weight;
  int added = 0;
  if (!matches.empty()) {
    graph_.AddFactor(
        std::make_unique<MatchSetFactor>(PoseKey(frame_i), PoseKey(frame_j), matches, options));
    ++added;
  }
  if (!plane_matches.empty()) {
    options.point_to_plane = true;
    graph_.AddFactor(std::make_unique<MatchSetFactor>(PoseKey(frame_i), PoseKey(frame_j),
                                                      plane_matches, options));
    ++added;
  }
  return added;
}

size_t KeyframeGraph::RemoveEdges(int frame) {
  const std::vector<FactorId> ids = graph_.FactorsOf(PoseKey(frame));
  for (FactorId id : ids) graph_.RemoveFactor(id);
  return ids.size();
}

bool KeyframeGraph::HasEdge(int frame_a, int frame_b) const {
  return !graph_.FactorsBetween(PoseKey(frame_a), PoseKey(frame_b)).empty();
}

SolveReport KeyframeGraph::Solve(const std::vector<int>& free_frames) {
  GraphWindow window;
  for (int frame : free_frames) window.Free(PoseKey(frame));
  return backend_.Solve(graph_, window);
}

}  // namespace ncslam
