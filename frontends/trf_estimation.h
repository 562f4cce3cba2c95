// Target reference frame estimation in the pipeline (paper section III-C, docs/ARCHITECTURE.md
// 1.3), fused over time: as the memory pool grows, the keyframes' target points are merged in
// the SRF and TRFE-Net predicts the body axes again; each prediction is one TrfAlignmentFactor
// (rotation only, under a Cauchy kernel, its symmetry-aware residual taking the answer nearest
// the current estimate) on the one T_srf_trf variable of the keyframe graph (key
// kTrfFrameKey), and the origin one more factor (translation only). Solving that variable's
// window fuses every prediction made so far: a single bad prediction cannot flip the frame, and
// agreeing ones tighten it. Poses are reported as T_cam_trf = T_cam_srf * T_srf_trf.
//
// Schedule: the first prediction once the pool holds min_keyframes keyframes and covers
// min_coverage of the view sphere; again after rerun_keyframes new keyframes or rerun_coverage
// more coverage (at most max_predictions in all); the pipeline adds one at the end of the
// sequence on the whole pool.
//
// Fusion, per solve: the variable is started at the prediction with the largest support (the
// summed weights of the predictions within agree_deg of it, each up to its own category's
// accepted answers), then solved. A prediction's weight is its classifier confidence times its
// direction confidence. Confidence rule: the fused estimate is confident when at least two
// predictions lie within agree_deg of it and their weights sum to min_support or more and to at
// least half of all weights.
//
// Origin: the surface centroid of the target: with learned_origin and weights that have one,
// the network's learned origin of the latest prediction's cloud (trfe_origin_regressor.h), else
// the centroid of the merged cloud taken area-uniformly (one point per occupied voxel of 1/20
// of the cloud's radius, so that parts seen by many keyframes or from near do not weigh more),
// the latest prediction's, and
// with symmetric_origin centred on that cloud's extent along the fused frame's body axes that
// the supporting predictions' symmetries reverse (trf_origin.h); or,
// with origin_from_model, the reconstruction's mesh's area-weighted surface centroid once it
// exists (SetOrigin). Over the 15 Table III runs the cloud's centroid was the better (TRF E_T
// mean 0.046 against 0.060, better on 10 of 15; docs/TRFE.md).
//
// Coverage: the fraction of kCoverageDirections directions, spread evenly over the sphere
// around the target (SRF), that lie within coverage_angle_deg of the direction from the SRF
// origin to some keyframe's camera. One view covers (1 - cos a) / 2 of the sphere (15% for
// a = 45 deg).
#pragma once

#include <string>
#include <vector>

#include "ncslam/core/factor_graph.h"
#include "ncslam/core/se3.h"
#include "ncslam/frontends/memory_pool.h"
#include "ncslam/frontends/trf_origin.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"

namespace ncslam {

struct TrfeConfig {
  bool enabled = true;         // needs weights (models/trfe_net.pt, or --trfe-weights)
  double min_coverage = 0.15;  // first prediction when the pool's view coverage reaches this ...
  int min_keyframes = 6;       // ... with at least this many keyframes
  double coverage_angle_deg = 45.0;
  int rerun_keyframes = 8;          // predict again after this many new keyframes ...
  double rerun_coverage = 0.05;     // ... or this much more coverage
  int max_predictions = 16;         // predictions fused at most (the end-of-sequence one included)
  bool run_at_end = true;           // predict on the whole pool after the last frame
  double sigma_rotation_deg = 5.0;  // TrfAlignmentFactor: rotation prior (weight 1)
  double kernel_width = 1.0;        // Cauchy kernel on the whitened rotation residual
  double agree_deg = 10.0;          // predictions this close support each other
  double min_support = 1.0;         // confident: supporting weights sum to this
  double sigma_translation_ratio = 0.02;  // origin prior, times the cloud's radius
  // The origin from the model mesh's surface centroid after the reconstruction (SetOrigin in
  // the pipeline); off by default: measured worse than the cloud's area-uniform centroid.
  bool origin_from_model = false;
  // Along the body axes that the symmetries of the predictions supporting the fused frame
  // reverse (by weight), the origin is the middle of the cloud's extent instead of its centroid
  // (SymmetricOrigin, trf_origin.h).
  bool symmetric_origin = true;
  // The origin from the weights' learned origin (trfe_origin_regressor.h: the whole target's
  // surface centroid regressed from the seen part) where the weights have one, instead of the
  // seen cloud's centroid; symmetric_origin still centres it along the symmetric axes. Off by
  // default: better on rendered test clouds, worse on the presets (docs/TRFE.md).
  bool learned_origin = false;
  // One more prediction after the reconstruction, on area-uniform samples of the model mesh
  // (with its normals): the seen surface without the keyframe clouds' uneven density, holes and
  // rows, closer to the network's training clouds (docs/TRFE.md). Its weight counts
  // model_weight times as much as a prediction on the pool's merged cloud.
  bool predict_on_model = true;
  double model_weight = 4.0;
  // Input views each prediction combines: the principal-axes flips of the network's input frame
  // (trfe_inference.h; 1..4, 0: the weights' own default, 4 for weights trained with flip views,
  // else 1). More views cost that many times the inference and read the target's direction
  // less from the input frame's signs (docs/TRFE.md).
  int views = 0;
  // Keep each prediction's input cloud (TrfPrediction::cloud) for the pipeline to write as
  // trfe_clouds/prediction_NN.ply in the run directory: what the network was given, to run
  // `ncslam trfe predict` on with other weights or --parts-out. Off by default (8192 points,
  // 0.3 MB per prediction).
  bool save_clouds = false;
};

inline constexpr int kCoverageDirections = 100;

// The pool's view coverage in [0, 1].
double ViewCoverage(const MemoryPool& pool, double coverage_angle_deg);

// Every keyframe's target points and normals, in the SRF.
trfe::CloudMatrix6f MergeKeyframeClouds(const MemoryPool& pool);

// One prediction and how it stands against the fused estimate.
struct TrfPrediction {
  int frame_index = -1;  // the last frame tracked when it was made
  std::string trigger;   // "coverage", "new keyframes", "end of sequence", "model mesh"
  double coverage = 0.0;
  int keyframes = 0;
  int cloud_points = 0;             // merged points (before resampling to the network's size)
  trfe::CloudMatrix6f cloud;        // the input cloud (SRF) with trfe.save_clouds, else empty
  trfe::TrfePrediction prediction;  // in the SRF (R_cloud_trf = R_srf_trf as predicted)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // area-uniform centroid of its cloud, SRF
  // How much the input counts, against a prediction on the pool's merged cloud (1): set by the
  // caller (trfe.model_weight for a prediction on the model mesh).
  double input_weight = 1.0;
  double weight = 0.0;     // input_weight x confidence x direction confidence
  double angle_deg = 0.0;  // to the fused estimate (nearest accepted answer)
  // The prediction's accepted answer nearest the fused estimate (its category's symmetric
  // twins, and for an axial one the turn about X): the rotation the fusion took from it; for a
  // nosym prediction the prediction itself. R_srf_trf.
  Eigen::Quaterniond answer_srf_trf = Eigen::Quaterniond::Identity();
  bool supports = false;  // angle_deg <= agree_deg
};

struct TrfEstimate {
  std::vector<TrfPrediction> predictions;  // in the order made
  // The latest prediction (its context: frame, trigger, coverage, cloud). Precondition: at
  // least one prediction (a TrfEstimate is handed out only then).
  const TrfPrediction& latest() const { return predictions.back(); }
  SE3 T_srf_trf;         // after the last solve
  double support = 0.0;  // summed weights of the supporting predictions
  double total_weight = 0.0;
  int supporting = 0;
  bool confident = false;  // the rule above
  std::string origin_source;
  int alignment_factors = 0;  // factors on T_srf_trf (predictions + the origin)
  double solve_ms = 0.0;      // the last solve
};

class TrfFusion {
 public:
  // `graph`: the keyframe graph that holds (and will hold) the T_srf_trf variable.
  TrfFusion(const TrfeConfig& config, FactorGraph& graph);

  // Whether a prediction is due for this pool (the schedule above).
  bool Due(const MemoryPool& pool) const;
  // Whether the pool has keyframes newer than the last prediction's (or no prediction yet).
  bool HasNewKeyframes(const MemoryPool& pool) const;
  // Predicts from the pool, adds the factor, re-solves. Throws std::runtime_error when the pool
  // has too few points for the network or the solve fails.
  const TrfEstimate& Predict(const MemoryPool& pool, const trfe::TrfePredictor& predictor,
                             int frame_index, const std::string& trigger);
  // Fuses a prediction made elsewhere (`record.prediction`, `record.origin` and the context
  // filled in; `weight` is computed). The origin follows the record unless SetOrigin was called.
  const TrfEstimate& Add(TrfPrediction record);
  // The TRF origin from a better source (the model mesh's surface centroid), re-solved.
  // `sigma`: metres.
  const TrfEstimate& SetOrigin(const Eigen::Vector3d& p_srf, double sigma,
                               const std::string& source);

  bool has_estimate() const { return !estimate_.predictions.empty(); }
  const TrfEstimate& estimate() const { return estimate_; }

 private:
  void Solve();
  void ReplaceOriginFactor(const Eigen::Vector3d& p_srf, double sigma);
  // symmetric_origin: the origin centred along the supporting predictions' symmetric axes, from
  // the latest pool cloud and the fused rotation, re-solved.
  void CentreOrigin();
  std::string OriginBase() const;  // where the uncentred origin comes from, for run.yaml

  TrfeConfig config_;
  FactorGraph& graph_;
  TrfEstimate estimate_;
  std::vector<FactorId> rotation_factors_;  // one per prediction, in order
  FactorId origin_factor_ = 0;
  bool has_origin_factor_ = false;
  bool origin_set_ = false;                     // by SetOrigin
  std::vector<Eigen::Vector3d> origin_points_;  // the latest pool cloud, area-uniform (SRF)
  bool origin_learned_ = false;                 // the latest pool prediction's origin is learned
  int last_keyframe_frame_ = -1;
};

}  // namespace ncslam
