// Every parameter of the tracker in one struct with defaults (docs/CONFIG.md lists them), and
// its YAML form: a YAML file sets any subset, nested by section, e.g.
//
//   tracker:
//     memory_frames: 8
//   features:
//     detector: akaze
//   ransac:
//     max_iterations: 1000
//
// VisitTrackerConfig enumerates the parameters (dotted name, field, description) so that the
// YAML reader, the writer of run.yaml, --print-config and the docs test share one list.
#pragma once

#include <filesystem>
#include <string>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/factors/match_set_factor.h"
#include "ncslam/frontends/consistency_filter.h"
#include "ncslam/frontends/dense_association.h"
#include "ncslam/frontends/descriptor_matching.h"
#include "ncslam/frontends/feature_extraction.h"
#include "ncslam/frontends/memory_pool.h"
#include "ncslam/frontends/preprocess.h"
#include "ncslam/frontends/ransac.h"
#include "ncslam/frontends/trf_estimation.h"
#include "ncslam/recon/recon_config.h"

namespace ncslam {

struct TrackingConfig {
  int memory_frames = 10;                   // K: memory keyframes matched and put in the pose graph
  bool temporal = true;                     // false: frame-to-frame only ("w/o temporal context")
  bool use_3d_filter = true;                // false: RGB-only matches ("w/o 3D feature match")
  int min_inliers = 12;                     // fewer RANSAC inliers against every reference: lost
  double max_jump_rotation_deg = 30.0;      // a refined pose farther than this from the
  double max_jump_translation_ratio = 0.3;  // prediction (or this times the range) is a jump
  int relocalize_min_inliers = 20;          // inliers needed to re-localise against the pool
  // Match thresholds from the sensor's noise: per frame pair, RANSAC's inlier threshold and the
  // 3D filter's distance tolerance become threshold_sigmas * sqrt(sigma_d^2 + (sigma_px z/f)^2)
  // (sigma_d the larger estimated depth noise of the two frames, z the larger median depth,
  // sigma_px the keypoint localisation error), never below the configured ones at zero range.
  // A stereo frame at 9 m (sigma_d ~ 6 cm) and a lidar frame at 40 m (2 cm, but 6 cm per pixel)
  // need different thresholds than one linear-in-z rule gives. Off: the configured rules.
  bool adaptive_thresholds = true;
  double threshold_sigmas = 3.0;
  double keypoint_sigma_px = 1.0;
};

struct GraphConfig {
  double huber_width = 0.01;    // metres, both terms of eq. 2-3
  bool use_normals = true;      // the normal-angle term (eq. 3)
  double normal_weight = 0.05;  // its weight (factors/match_set_factor.h): the lambda-scaled
                                // angle of noisy normals outweighs the points at w = 1
  int max_iterations = 10;      // Ceres iterations per frame
  // Free the current frame's memory references in its window of the keyframe graph (else only
  // the current frame moves, against fixed references). Off by default. Measured with the
  // persistent keyframe graph (docs/TRACKING.md, five presets x seeds 1-3): freeing them lowers
  // the mean E_R on seeds 1 and 2 (0.46 -> 0.30, 0.24 -> 0.16 deg) but not on seed 3 (0.245 ->
  // 0.283), is worse on 7 of the 15 sequences (cubesat_symmetric seed 3: 0.22 -> 0.75 deg) and
  // loses 5 frames of cubesat_symmetric seed 1 where the fixed pool loses none. Keyframes refined
  // by the reconstruction (xi_nerf) and the anchor are held fixed either way.
  bool optimize_memory_poses = false;
  // Keep the edges between memory keyframes in the keyframe graph (a new keyframe's edges to its
  // references, and those between the references of a window), not only the current frame's.
  // Only a window with free references (optimize_memory_poses, which keeps them whatever this
  // says) or a module of the caller's own reads them; otherwise they cost memory and nothing
  // else (about 20 MB over a 3000-frame run), so they are off by default.
  bool memory_edges = false;
  bool KeepsMemoryEdges() const { return memory_edges || optimize_memory_poses; }
};

struct TrackerConfig {
  TrackingConfig tracking;
  PreprocessConfig preprocess;
  FeatureConfig features;
  MatchConfig matching;
  ConsistencyFilterConfig filter;
  RansacConfig ransac;
  MemoryPoolConfig pool;
  GraphConfig graph;
  DenseConfig dense;
  TrfeConfig trfe;
  recon::ReconConfig recon;
};

// Calls visit(name, field, description) for every parameter, in a fixed order.
template <class Visitor>
void VisitTrackerConfig(TrackerConfig& c, Visitor&& visit) {
  auto& t = c.tracking;
  visit("tracking.memory_frames", t.memory_frames, "K: memory keyframes in the pose graph");
  visit("tracking.temporal", t.temporal, "use the memory pool (false: frame-to-frame only)");
  visit("tracking.use_3d_filter", t.use_3d_filter, "3D consistency filter of the matches");
  visit("tracking.min_inliers", t.min_inliers, "fewer RANSAC inliers: the frame is lost");
  visit("tracking.max_jump_rotation_deg", t.max_jump_rotation_deg,
        "refined minus predicted rotation above this (deg): a jump, re-localise");
  visit("tracking.max_jump_translation_ratio", t.max_jump_translation_ratio,
        "refined minus predicted translation above this times the range: a jump");
  visit("tracking.relocalize_min_inliers", t.relocalize_min_inliers,
        "inliers needed to re-localise against the whole pool");
  visit("tracking.adaptive_thresholds", t.adaptive_thresholds,
        "RANSAC and 3D-filter thresholds from the estimated sensor noise");
  visit("tracking.threshold_sigmas", t.threshold_sigmas, "adaptive thresholds: times sigma");
  visit("tracking.keypoint_sigma_px", t.keypoint_sigma_px,
        "adaptive thresholds: keypoint localisation error, pixels");
  auto& p = c.preprocess;
  visit("preprocess.min_depth", p.min_depth, "metres: nearer returns are invalid");
  visit("preprocess.max_depth", p.max_depth, "metres: farther returns are invalid");
  visit("preprocess.mask_close_pixels", p.mask_close_pixels, "closing radius of the target mask");
  visit("preprocess.fill_holes", p.fill_holes, "enclosed holes belong to the target mask");
  visit("preprocess.denoise.enabled", p.denoise.enabled, "edge-preserving depth denoising");
  visit("preprocess.denoise.radius", p.denoise.radius, "pixels");
  visit("preprocess.denoise.sigma_space", p.denoise.sigma_space, "pixels");
  visit("preprocess.denoise.sigma_depth", p.denoise.sigma_depth, "metres at z = 0");
  visit("preprocess.denoise.sigma_depth_per_metre", p.denoise.sigma_depth_per_metre,
        "added per metre of depth");
  visit("preprocess.denoise.max_sigmas", p.denoise.max_sigmas, "range kernel cut-off");
  visit("preprocess.denoise.estimate_noise", p.denoise.estimate_noise,
        "range sigma from the frame's own noise");
  visit("preprocess.denoise.noise_sigmas", p.denoise.noise_sigmas, "range sigma / noise sigma");
  visit("preprocess.denoise.min_sigma_depth", p.denoise.min_sigma_depth,
        "metres, floor of the range sigma");
  visit("preprocess.denoise.min_noise_samples", p.denoise.min_noise_samples,
        "fewer: the fixed noise model is used");
  visit("preprocess.denoise.noise_bands", p.denoise.noise_bands,
        "noise estimated per depth band (quantiles); 1: one value per frame");
  visit("preprocess.flying_pixels.enabled", p.flying_pixels.enabled, "remove flying pixels");
  visit("preprocess.flying_pixels.step", p.flying_pixels.step, "pixels to the neighbours");
  visit("preprocess.flying_pixels.max_jump_per_pixel", p.flying_pixels.max_jump_per_pixel,
        "times z per pixel");
  visit("preprocess.outliers.enabled", p.outliers.enabled, "remove small or far surfaces");
  visit("preprocess.outliers.min_component_pixels", p.outliers.min_component_pixels,
        "smaller surfaces are removed");
  visit("preprocess.outliers.gap_pixels", p.outliers.gap_pixels, "gaps bridged");
  visit("preprocess.outliers.max_jump_per_pixel", p.outliers.max_jump_per_pixel,
        "times z per pixel");
  visit("preprocess.outliers.remove_far_surfaces", p.outliers.remove_far_surfaces,
        "remove surfaces far from the largest one (other objects in range)");
  visit("preprocess.outliers.max_relative_deviation", p.outliers.max_relative_deviation,
        "surfaces farther than this times the median depth are far");
  visit("preprocess.outliers.touch_pixels", p.outliers.touch_pixels,
        "surfaces this close to the target in the image are not far");
  visit("preprocess.normals.step", p.normals.step, "pixels of the central differences");
  visit("preprocess.normals.max_jump_per_pixel", p.normals.max_jump_per_pixel, "times z per pixel");
  auto& f = c.features;
  visit("features.detector", f.detector, "orb, akaze or sift");
  visit("features.max_features", f.max_features, "strongest keypoints kept");
  visit("features.mask_erosion_pixels", f.mask_erosion_pixels, "mask erosion before detection");
  visit("features.lift_search_radius", f.lift_search_radius, "pixels searched for depth");
  visit("features.roi_margin", f.roi_margin, "pixels around the mask's bounding box");
  visit("features.orb_fast_threshold", f.orb_fast_threshold, "ORB FAST threshold");
  visit("features.orb_levels", f.orb_levels, "ORB pyramid levels");
  visit("features.orb_scale_factor", f.orb_scale_factor, "ORB pyramid scale step");
  visit("features.akaze_threshold", f.akaze_threshold, "AKAZE detector threshold");
  visit("features.sift_contrast_threshold", f.sift_contrast_threshold, "SIFT contrast threshold");
  auto& m = c.matching;
  visit("matching.ratio", m.ratio, "Lowe's ratio test");
  visit("matching.mutual_check", m.mutual_check, "keep mutual best matches only");
  visit("matching.max_matches", m.max_matches, "lowest-distance matches kept");
  auto& q = c.filter;
  visit("filter.distance_tolerance", q.distance_tolerance, "metres at zero range");
  visit("filter.distance_tolerance_per_metre", q.distance_tolerance_per_metre,
        "added per metre of depth");
  visit("filter.use_normals", q.use_normals, "normal-angle tests");
  visit("filter.max_angle_change", q.max_angle_change, "radians");
  visit("filter.min_separation_factor", q.min_separation_factor, "times the distance tolerance");
  visit("filter.check_handedness", q.check_handedness, "reject mirrored configurations");
  visit("filter.max_handedness_change", q.max_handedness_change, "of the triple product");
  visit("filter.num_anchors", q.num_anchors, "clique members new members are tested with");
  visit("filter.max_seeds", q.max_seeds, "cliques grown");
  auto& r = c.ransac;
  visit("ransac.inlier_threshold", r.inlier_threshold, "metres at zero range");
  visit("ransac.inlier_threshold_per_metre", r.inlier_threshold_per_metre,
        "added per metre of depth");
  visit("ransac.max_normal_angle", r.max_normal_angle, "radians; 0: normals unused");
  visit("ransac.min_sample_spread", r.min_sample_spread,
        "times the threshold: samples closer to a line are skipped");
  visit("ransac.confidence", r.confidence, "of one all-inlier sample");
  visit("ransac.max_iterations", r.max_iterations, "samples drawn at most");
  visit("ransac.min_inliers", r.min_inliers, "fewer: RANSAC fails");
  visit("ransac.refit_iterations", r.refit_iterations, "refits on all inliers");
  visit("ransac.seed", r.seed, "random seed");
  auto& k = c.pool;
  visit("pool.keyframe_rotation_deg", k.keyframe_rotation_deg, "new keyframe beyond this");
  visit("pool.keyframe_displacement_ratio", k.keyframe_displacement_ratio,
        "or beyond this camera displacement / range");
  visit("pool.max_keyframes", k.max_keyframes, "bound on the pool");
  visit("pool.cloud_stride", k.cloud_stride, "pixels between kept target points (at most)");
  visit("pool.min_cloud_points", k.min_cloud_points,
        "a denser cloud where the stride would keep fewer points (small targets)");
  visit("pool.visibility_cos", k.visibility_cos, "a point faces the camera above this");
  visit("pool.min_visible_fraction", k.min_visible_fraction, "to be selectable");
  auto& g = c.graph;
  visit("graph.huber_width", g.huber_width, "metres");
  visit("graph.use_normals", g.use_normals, "normal-angle term (eq. 3)");
  visit("graph.normal_weight", g.normal_weight, "weight of the normal-angle term");
  visit("graph.max_iterations", g.max_iterations, "Ceres iterations per frame");
  visit("graph.optimize_memory_poses", g.optimize_memory_poses,
        "free the current frame's keyframe references in its window (docs/TRACKING.md)");
  visit("graph.memory_edges", g.memory_edges,
        "keep edges between keyframes in the keyframe graph (always with optimize_memory_poses)");
  auto& d = c.dense;
  visit("dense.enabled", d.enabled, "point-to-plane (ICP) term against the memory keyframes");
  visit("dense.iterations", d.iterations, "association + solve rounds per frame");
  visit("dense.distance_gate_factor", d.distance_gate_factor,
        "associations farther than this times the RANSAC threshold are dropped");
  visit("dense.plane_gate_factor", d.plane_gate_factor,
        "or farther from the surface than this times the RANSAC threshold");
  visit("dense.max_normal_angle_deg", d.max_normal_angle_deg, "or with normals differing more");
  visit("dense.search_radius", d.search_radius, "pixels searched around the projection");
  visit("dense.min_matches", d.min_matches, "fewer associations: no dense edge to that keyframe");
  visit("dense.min_tracking_matches", d.min_tracking_matches,
        "features failed: track by the dense term alone with this many associations");
  auto& trfe = c.trfe;
  visit("trfe.enabled", trfe.enabled,
        "estimate the body frame (TRF) once the pool covers the target");
  visit("trfe.min_coverage", trfe.min_coverage,
        "view coverage of the pool for the first prediction");
  visit("trfe.min_keyframes", trfe.min_keyframes, "keyframes needed as well");
  visit("trfe.coverage_angle_deg", trfe.coverage_angle_deg,
        "a keyframe covers the view directions within this angle");
  visit("trfe.rerun_keyframes", trfe.rerun_keyframes,
        "predict again after this many new keyframes ...");
  visit("trfe.rerun_coverage", trfe.rerun_coverage, "... or this much more view coverage");
  visit("trfe.max_predictions", trfe.max_predictions, "predictions fused at most");
  visit("trfe.run_at_end", trfe.run_at_end, "predict once more on the whole pool at the end");
  visit("trfe.sigma_rotation_deg", trfe.sigma_rotation_deg,
        "TRF alignment factor, rotation sigma of a prediction of weight 1");
  visit("trfe.kernel_width", trfe.kernel_width,
        "Cauchy kernel width on the whitened rotation residual");
  visit("trfe.agree_deg", trfe.agree_deg, "predictions this close support each other");
  visit("trfe.min_support", trfe.min_support,
        "confident when supporting predictions' weights sum to this");
  visit("trfe.sigma_translation_ratio", trfe.sigma_translation_ratio,
        "TRF origin prior, sigma / cloud radius");
  visit("trfe.origin_from_model", trfe.origin_from_model,
        "TRF origin from the model mesh's centroid, not the cloud's");
  visit(
      "trfe.symmetric_origin", trfe.symmetric_origin,
      "TRF origin centred on the cloud's extent along the axes the category's symmetries reverse");
  visit("trfe.learned_origin", trfe.learned_origin,
        "TRF origin from the weights' learned origin (whole-target centroid) where they have one "
        "(off: measured worse on the presets)");
  visit("trfe.predict_on_model", trfe.predict_on_model,
        "one more prediction on samples of the model mesh after the reconstruction");
  visit("trfe.model_weight", trfe.model_weight,
        "weight of that prediction against one on the pool's merged cloud");
  visit("trfe.views", trfe.views,
        "input views (principal-axes flips, 1..4) each prediction combines; 0: the weights' "
        "default");
  visit("trfe.save_clouds", trfe.save_clouds,
        "write each prediction's input cloud as trfe_clouds/prediction_NN.ply (for `trfe "
        "predict`)");
  auto& rc = c.recon;
  visit("recon.enabled", rc.enabled, "build the model (model.ply) in a background thread");
  visit("recon.pose_optimisation", rc.pose_optimisation,
        "refine keyframe poses with the model (written back, then fixed)");
  visit("recon.voxel_size", rc.voxel_size, "metres; 0: target diagonal / voxels_per_diagonal");
  visit("recon.voxels_per_diagonal", rc.voxels_per_diagonal, "voxel size rule");
  visit("recon.min_voxel_size", rc.min_voxel_size, "voxel size rule: lower clamp, metres");
  visit("recon.max_voxel_size", rc.max_voxel_size, "voxel size rule: upper clamp, metres");
  visit("recon.truncation_voxels", rc.truncation_voxels, "half-width of the SDF band, voxels");
  visit("recon.round_keyframes", rc.round_keyframes, "new keyframes that start a round");
  visit("recon.window_keyframes", rc.window_keyframes, "keyframes a round refines (newest)");
  visit("recon.context_keyframes", rc.context_keyframes,
        "refined keyframes that join a round as constants");
  visit("recon.passes", rc.passes, "fuse-and-solve passes per round");
  visit("recon.mesh_min_weight", rc.mesh_min_weight,
        "evidence (keyframes x incidence cos^2) a model.ply vertex needs");
  visit("recon.coarse_passes", rc.coarse_passes,
        "passes at coarse_factor x the voxel size before those (coarse to fine; 0: none)");
  visit("recon.coarse_factor", rc.coarse_factor, "voxel size of the coarse passes, in voxels");
  visit("recon.iterations", rc.iterations, "solver iterations per pass (0: fusion only)");
  visit("recon.round_samples", rc.round_samples,
        "observed pixels in a round's factors, over all its keyframes");
  visit("recon.samples_per_keyframe", rc.samples_per_keyframe,
        "observed pixels per keyframe in a round's factors");
  visit("recon.surface_sigma_voxels", rc.surface_sigma_voxels,
        "SDF surface and distance factors, voxels");
  visit("recon.huber_width", rc.huber_width, "field factors, on whitened residuals (sigmas)");
  visit("recon.photometric_sigma", rc.photometric_sigma, "colour, [0, 1] RGB units");
  visit("recon.prior_sigma_voxels", rc.prior_sigma_voxels,
        "each vertex held near its fused value (at weight 1), voxels");
  visit("recon.curvature_sigma_voxels", rc.curvature_sigma_voxels,
        "second differences of the SDF, voxels");
  visit("recon.pose_prior_sigma_voxels", rc.pose_prior_sigma_voxels,
        "refined keyframes' prior on their tracked pose, voxels; 0: none");
  visit("recon.max_pose_update_voxels", rc.max_pose_update_voxels,
        "a refined keyframe that moved more is not written back, voxels");
  visit("recon.distance_terms", rc.distance_terms, "SDF samples along the rays (eq. 7)");
  visit("recon.photometric_terms", rc.photometric_terms, "colour terms (eq. 8)");
  visit("recon.curvature_terms", rc.curvature_terms, "SDF smoothness terms");
  visit("recon.image_stride", rc.image_stride,
        "pixels between kept keyframe pixels; 0: about half a voxel apart");
  visit("recon.held_images", rc.held_images,
        "keyframe images held; older ones are fused into the model and dropped (0: all)");
  visit("recon.background", rc.background,
        "rounds in a background thread (false: in the tracking thread, deterministic)");
}

// Reads a YAML file over the defaults. Throws std::runtime_error naming the file and the key
// for a missing or malformed file, an unknown key, or a value of the wrong type; then
// ValidateTrackerConfig.
TrackerConfig LoadTrackerConfig(const std::filesystem::path& path);
// Throws std::invalid_argument naming the parameter for a value out of its range.
void ValidateTrackerConfig(const TrackerConfig& config);
// The whole config as nested YAML (for run.yaml and --print-config), with descriptions as
// comments when `comments`.
std::string TrackerConfigYaml(const TrackerConfig& config, bool comments);

}  // namespace ncslam
