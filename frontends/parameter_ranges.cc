#include "ncslam/frontends/parameter_ranges.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace ncslam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ParameterRange Closed(double min, double max) { return {min, max, false, false}; }
ParameterRange Positive(double max = kInf) { return {0.0, max, true, max == kInf}; }
ParameterRange NonNegative(double max = kInf) { return {0.0, max, false, max == kInf}; }

// The bounds are generous where the method allows (they guard against resources and nonsense,
// not against unusual choices): pixel radii of image filters up to a few tens of pixels, counts
// up to what fits comfortably in memory at 1440x1080.
const std::map<std::string, ParameterRange>& Ranges() {
  static const std::map<std::string, ParameterRange> ranges = {
      {"tracking.memory_frames", Closed(1, 100)},
      {"tracking.min_inliers", Closed(3, 10000)},
      {"tracking.max_jump_rotation_deg", Positive(180)},
      {"tracking.max_jump_translation_ratio", Positive(100)},
      {"tracking.relocalize_min_inliers", Closed(3, 10000)},
      {"tracking.threshold_sigmas", Positive(100)},
      {"tracking.keypoint_sigma_px", NonNegative(100)},
      {"preprocess.min_depth", NonNegative(1e5)},
      {"preprocess.max_depth", Positive(1e5)},
      {"preprocess.mask_close_pixels", Closed(0, 50)},
      {"preprocess.denoise.radius", Closed(1, 15)},
      {"preprocess.denoise.sigma_space", Positive(50)},
      {"preprocess.denoise.sigma_depth", Positive(100)},
      {"preprocess.denoise.sigma_depth_per_metre", NonNegative(10)},
      {"preprocess.denoise.max_sigmas", Positive(10)},
      {"preprocess.denoise.noise_sigmas", Positive(100)},
      {"preprocess.denoise.min_sigma_depth", Positive(100)},
      {"preprocess.denoise.min_noise_samples", Closed(1, 1e7)},
      {"preprocess.denoise.noise_bands", Closed(1, 16)},
      {"preprocess.flying_pixels.step", Closed(1, 20)},
      {"preprocess.flying_pixels.max_jump_per_pixel", Positive(10)},
      {"preprocess.outliers.min_component_pixels", Closed(0, 1e7)},
      {"preprocess.outliers.gap_pixels", Closed(0, 20)},
      {"preprocess.outliers.max_jump_per_pixel", Positive(10)},
      {"preprocess.outliers.max_relative_deviation", Positive(100)},
      {"preprocess.outliers.touch_pixels", Closed(0, 100)},
      {"preprocess.normals.step", Closed(1, 20)},
      {"preprocess.normals.max_jump_per_pixel", Positive(10)},
      {"features.max_features", Closed(1, 100000)},
      {"features.mask_erosion_pixels", Closed(0, 50)},
      {"features.lift_search_radius", Closed(0, 10)},
      {"features.roi_margin", Closed(0, 1000)},
      {"features.orb_fast_threshold", Closed(1, 255)},
      {"features.orb_levels", Closed(1, 16)},
      {"features.orb_scale_factor", {1.0, 2.0, true, false}},
      {"features.akaze_threshold", Positive(1)},
      {"features.sift_contrast_threshold", Positive(1)},
      {"matching.ratio", {0.0, 1.0, true, false}},
      {"matching.max_matches", Closed(1, 100000)},
      {"filter.distance_tolerance", Positive(100)},
      {"filter.distance_tolerance_per_metre", NonNegative(10)},
      {"filter.max_angle_change", Positive(M_PI)},
      {"filter.min_separation_factor", NonNegative(1000)},
      {"filter.max_handedness_change", Positive(10)},
      {"filter.num_anchors", Closed(1, 100)},
      {"filter.max_seeds", Closed(1, 1000)},
      {"ransac.inlier_threshold", Positive(100)},
      {"ransac.inlier_threshold_per_metre", NonNegative(10)},
      {"ransac.max_normal_angle", NonNegative(M_PI)},
      {"ransac.min_sample_spread", NonNegative(1000)},
      {"ransac.confidence", {0.0, 1.0, true, true}},
      {"ransac.max_iterations", Closed(1, 1e6)},
      {"ransac.min_inliers", Closed(3, 10000)},
      {"ransac.refit_iterations", Closed(0, 100)},
      {"ransac.seed", Closed(0, std::numeric_limits<unsigned>::max())},
      {"pool.keyframe_rotation_deg", Positive(180)},
      {"pool.keyframe_displacement_ratio", Positive(100)},
      {"pool.max_keyframes", Closed(2, 10000)},
      {"pool.cloud_stride", Closed(1, 100)},
      {"pool.min_cloud_points", Closed(0, 1e6)},
      {"pool.visibility_cos", Closed(-1, 1)},
      {"pool.min_visible_fraction", Closed(0, 1)},
      {"graph.huber_width", Positive(100)},
      {"graph.normal_weight", NonNegative(100)},
      {"graph.max_iterations", Closed(0, 1000)},
      {"dense.iterations", Closed(0, 100)},
      {"dense.distance_gate_factor", Positive(100)},
      {"dense.plane_gate_factor", Positive(100)},
      {"dense.max_normal_angle_deg", Positive(90)},
      {"dense.search_radius", Closed(0, 10)},
      {"dense.min_matches", Closed(6, 1e7)},
      {"dense.min_tracking_matches", Closed(6, 1e7)},
      {"trfe.min_coverage", Closed(0, 1)},
      {"trfe.min_keyframes", Closed(1, 10000)},
      {"trfe.coverage_angle_deg", Positive(180)},
      {"trfe.sigma_rotation_deg", Positive(180)},
      {"trfe.rerun_keyframes", Closed(1, 10000)},
      {"trfe.rerun_coverage", Closed(0, 1)},
      {"trfe.max_predictions", Closed(1, 1000)},
      {"trfe.kernel_width", Positive(100)},
      {"trfe.agree_deg", Positive(180)},
      {"trfe.min_support", Closed(0, 1000)},
      {"trfe.sigma_translation_ratio", Positive(100)},
      {"trfe.model_weight", NonNegative(100)},
      {"trfe.views", Closed(0, 4)},
      {"recon.voxel_size", Closed(0, 10)},
      {"recon.voxels_per_diagonal", Closed(8, 4096)},
      {"recon.min_voxel_size", Positive(10)},
      {"recon.max_voxel_size", Positive(10)},
      {"recon.truncation_voxels", Closed(1.5, 50)},
      {"recon.round_keyframes", Closed(1, 1000)},
      {"recon.window_keyframes", Closed(1, 1000)},
      {"recon.context_keyframes", Closed(0, 1000)},
      {"recon.passes", Closed(1, 100)},
      {"recon.mesh_min_weight", Closed(0, 1000)},
      {"recon.coarse_passes", Closed(0, 100)},
      {"recon.coarse_factor", Closed(1, 16)},
      {"recon.iterations", Closed(0, 1000)},
      {"recon.round_samples", Closed(0, 1e7)},
      {"recon.samples_per_keyframe", Closed(0, 1e6)},
      {"recon.surface_sigma_voxels", Positive(1000)},
      {"recon.huber_width", Positive(1000)},
      {"recon.photometric_sigma", Positive(1000)},
      {"recon.prior_sigma_voxels", Positive(1000)},
      {"recon.curvature_sigma_voxels", Positive(1000)},
      {"recon.pose_prior_sigma_voxels", NonNegative(1000)},
      {"recon.max_pose_update_voxels", Positive(1000)},
      {"recon.image_stride", Closed(0, 64)},
      {"recon.held_images", Closed(0, 100000)},
  };
  return ranges;
}

std::string Number(double v) { return fmt::format("{:g}", v); }

struct RangeChecker {
  void Check(const std::string& name, double value) const {
    const ParameterRange* range = FindParameterRange(name);
    if (range == nullptr) {
      throw std::logic_error("config: numeric parameter " + name + " has no range");
    }
    if (!range->Contains(value)) {
      throw std::invalid_argument("config: " + name + " must be in " + range->ToString() +
                                  " (got " + Number(value) + ")");
    }
  }
  void operator()(const std::string& name, double& v, const char*) const { Check(name, v); }
  void operator()(const std::string& name, int& v, const char*) const { Check(name, v); }
  void operator()(const std::string& name, unsigned& v, const char*) const { Check(name, v); }
  void operator()(const std::string&, bool&, const char*) const {}
  void operator()(const std::string&, FeatureDetector&, const char*) const {}
};

}  // namespace

bool ParameterRange::Contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

std::string ParameterRange::ToString() const {
  return fmt::format("{}{}, {}{}", min_open ? "(" : "[", Number(min),
                     max == kInf ? "inf" : Number(max), max_open ? ")" : "]");
}

const ParameterRange* FindParameterRange(const std::string& name) {
  const auto it = Ranges().find(name);
  return it == Ranges().end() ? nullptr : &it->second;
}

void CheckParameterRanges(const TrackerConfig& config) {
  TrackerConfig copy = config;  // the visitor takes fields by reference
  VisitTrackerConfig(copy, RangeChecker{});
}

}  // namespace ncslam
