#include "ncslam/frontends/pose_graph.h"

#include <stdexcept>

namespace ncslam {

PoseGraphResult OptimizePoseGraph(const std::vector<GraphVertex>& vertices,
                                  const std::vector<GraphEdge>& edges, const GraphConfig& config) {
  FactorGraph graph;
  bool any_fixed = false;
  for (size_t v = 0; v < vertices.size(); ++v) {
    graph.AddPose(PoseKey(v), vertices[v].T_cam_srf);
    if (vertices[v].fixed) graph.SetFixed(PoseKey(v));
    any_fixed |= vertices[v].fixed;
  }
  if (!any_fixed) throw std::invalid_argument("pose graph: no fixed vertex (free gauge)");
  MatchSetOptions options;
  options.huber_width = config.huber_width;
  options.use_normals = config.use_normals;
  options.normal_weight = config.normal_weight;
  MatchSetOptions plane_options = options;
  plane_options.point_to_plane = true;
  for (const GraphEdge& e : edges) {
    if (e.a < 0 || e.b < 0 || e.a >= static_cast<int>(vertices.size()) ||
        e.b >= static_cast<int>(vertices.size()) || e.a == e.b) {
      throw std::invalid_argument("pose graph: edge between missing vertices");
    }
    if (!e.matches.empty()) {
      graph.AddFactor(
          std::make_unique<MatchSetFactor>(PoseKey(e.a), PoseKey(e.b), e.matches, options));
    }
    if (!e.plane_matches.empty()) {
      graph.AddFactor(std::make_unique<MatchSetFactor>(PoseKey(e.a), PoseKey(e.b), e.plane_matches,
                                                       plane_options));
    }
  }
  CeresBackendOptions solver;
  solver.max_iterations = config.max_iterations;
  PoseGraphResult result;
  result.report = CeresBackend(solver).Solve(graph);
  for (size_t v = 0; v < vertices.size(); ++v) {
    result.T_cam_srf.push_back(graph.Get<PoseVariable>(PoseKey(v)).value());
  }
  return result;
}

}  // namespace ncslam
