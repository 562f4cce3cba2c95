// Target reference frame estimation in the pipeline (paper section III-C, docs/ARCHITECTURE.md
// 1.3): once the memory pool covers the target well enough, the keyframes' target points are
// merged in the SRF, TRFE-Net predicts the body axes, and a TrfAlignmentFactor (the predicted
// rotation, nearest accepted answer, and the merged cloud's centroid) joins the one T_srf_trf
// variable of the keyframe graph (key kTrfFrameKey); the window of that variable is solved, so
// every prediction made so far is fused. From then on poses are reported as
// T_cam_trf = T_cam_srf * T_srf_trf.
//
// Coverage: the fraction of kCoverageDirections directions, spread evenly over the sphere
// around the target (SRF), that lie within coverage_angle_deg of the direction from the SRF
// origin to some keyframe's camera. One view covers (1 - cos a) / 2 of the sphere (15% for
// a = 45 deg); the default threshold asks for roughly two distinct sides seen.
#pragma once

#include <string>

#include "ncslam/core/factor_graph.h"
#include "ncslam/core/se3.h"
#include "ncslam/frontends/memory_pool.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"

namespace ncslam {

struct TrfeConfig {
  bool enabled = true;        // needs weights (models/trfe_net.pt, or --trfe-weights)
  double min_coverage = 0.3;  // trigger when the pool's view coverage reaches this ...
  int min_keyframes = 6;      // ... with at least this many keyframes
  double coverage_angle_deg = 45.0;
  bool run_at_end = true;                 // not covered by the last frame: run on what the pool has
  double sigma_rotation_deg = 5.0;        // TrfAlignmentFactor: rotation prior
  double sigma_translation_ratio = 0.02;  // translation prior, times the cloud's radius
};

inline constexpr int kCoverageDirections = 100;

// The pool's view coverage in [0, 1].
double ViewCoverage(const MemoryPool& pool, double coverage_angle_deg);

// Every keyframe's target points and normals, in the SRF.
trfe::CloudMatrix6f MergeKeyframeClouds(const MemoryPool& pool);

struct TrfEstimate {
  int frame_index = -1;  // the last frame tracked when TRFE ran
  std::string trigger;   // "coverage" or "end of sequence"
  double coverage = 0.0;
  int keyframes = 0;
  int cloud_points = 0;             // merged points (before resampling to the network's size)
  trfe::TrfePrediction prediction;  // in the SRF (R_cloud_trf = R_srf_trf as predicted)
  SE3 T_srf_trf;                    // after the factor-graph solve
  int alignment_factors = 0;        // TRF alignment factors in the graph (predictions fused)
  double solve_ms = 0.0;
};

// Adds the prediction to `graph` (the keyframe graph; T_srf_trf is created at the first
// prediction) and solves T_srf_trf's window. Throws std::runtime_error when the pool has too few
// points for the network.
TrfEstimate EstimateTrf(const MemoryPool& pool, const trfe::TrfePredictor& predictor,
                        const TrfeConfig& config, int frame_index, const std::string& trigger,
                        FactorGraph& graph);

}  // namespace ncslam
