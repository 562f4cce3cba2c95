// Measures the first half of the tracking frontend on a sequence with ground truth: per-stage
// timings of preprocessing, and per feature detector the features, matches, 3D-filtered
// matches, RANSAC inliers and the error of the RANSAC pose between frames k and k + gap
// against the ground truth T_j_i = T_cam_obj(j) * T_cam_obj(i)^-1.
//
//   ncslam_frontend_eval SEQ_DIR [--gap 5] [--stride 1] [--detectors orb,akaze,sift]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "ncslam/frontends/consistency_filter.h"
#include "ncslam/frontends/descriptor_matching.h"
#include "ncslam/frontends/feature_extraction.h"
#include "ncslam/frontends/preprocess.h"
#include "ncslam/frontends/ransac.h"
#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/pipeline/heap_tuning.h"

namespace {

using namespace ncslam;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double Mean(const std::vector<double>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / x.size();
}
double Percentile(std::vector<double> x, double q) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  return x[std::min(x.size() - 1, static_cast<size_t>(q * (x.size() - 1) + 0.5))];
}

struct PairStats {
  std::vector<double> features, matches, kept, inliers, inlier_ratio, rot_deg, trans_m,
      rot_unfiltered_deg;
  std::vector<double> ms_features, ms_match, ms_filter, ms_ransac;
  int pairs = 0, failures = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Frontend evaluation: preprocessing timings and, per detector, RANSAC poses "
      "between frames k and k + gap against the ground truth"};
  std::string sequence;
  int gap = 5, stride = 1, max_frames = 0;
  std::string detectors = "orb,akaze,sift";
  bool default_heap = false;
  FeatureConfig base_features;
  PreprocessConfig preprocess_config;
  ConsistencyFilterConfig filter_config;
  RansacConfig ransac_config;
  bool no_filter = false;
  app.add_option("sequence", sequence, "sequence directory with ob_in_cam/")->required();
  app.add_option("--gap", gap, "frame gap between the two frames of a pair");
  app.add_option("--stride", stride, "step between the first frames of successive pairs");
  app.add_option("--frames", max_frames, "use only the first N frames (0: all)");
  app.add_option("--detectors", detectors, "comma-separated: orb, akaze, sift");
  app.add_flag("--default-heap", default_heap,
               "leave glibc's allocator as it is (see frontends/heap_tuning.h)");
  app.add_option("--max-features", base_features.max_features, "FeatureConfig::max_features");
  app.add_option("--orb-fast", base_features.orb_fast_threshold,
                 "FeatureConfig::orb_fast_threshold");
  app.add_option("--akaze-threshold", base_features.akaze_threshold,
                 "FeatureConfig::akaze_threshold");
  app.add_option("--sift-contrast", base_features.sift_contrast_threshold,
                 "FeatureConfig::sift_contrast_threshold");
  app.add_option("--normal-step", preprocess_config.normals.step, "NormalConfig::step");
  app.add_option("--noise-sigmas", preprocess_config.denoise.noise_sigmas,
                 "DepthDenoiseConfig::noise_sigmas");
  app.add_option("--filter-tolerance-per-metre", filter_config.distance_tolerance_per_metre,
                 "ConsistencyFilterConfig::distance_tolerance_per_metre");
  app.add_option("--filter-angle", filter_config.max_angle_change,
                 "ConsistencyFilterConfig::max_angle_change (radians)");
  app.add_option("--filter-handedness", filter_config.max_handedness_change,
                 "ConsistencyFilterConfig::max_handedness_change");
  app.add_option("--ransac-threshold-per-metre", ransac_config.inlier_threshold_per_metre,
                 "RansacConfig::inlier_threshold_per_metre");
  app.add_option("--ransac-normal-angle", ransac_config.max_normal_angle,
                 "RansacConfig::max_normal_angle (radians, 0: off)");
  app.add_flag("--no-filter", no_filter, "RANSAC on all matches (no 3D consistency filter)");
  CLI11_PARSE(app, argc, argv);
  if (!default_heap) KeepLargeBlocksInHeap();

  try {
    const SequenceReader reader(sequence);
    const io::PoseMap truth = io::ReadPoseDirectory(std::filesystem::path(sequence) / io::kPoseDir);
    const int frames =
        max_frames > 0 ? std::min(max_frames, reader.NumFrames()) : reader.NumFrames();
    std::vector<RgbdFrame> raw(frames);
    std::vector<PreprocessedFrame> pre(frames);
    std::vector<double> ms_read, ms_denoise, ms_outliers, ms_normals, ms_total, noise, valid;
    // Timing pass as in a tracker, which keeps few frames: each result is dropped.
    for (int k = 0; k < frames; ++k) {
      auto t = Clock::now();
      const RgbdFrame frame = reader.Read(k);
      ms_read.push_back(MsSince(t));
      const PreprocessedFrame p = Preprocess(frame, preprocess_config);
      ms_denoise.push_back(p.stats.ms_denoise);
      ms_outliers.push_back(p.stats.ms_outliers);
      ms_normals.push_back(p.stats.ms_normals);
      ms_total.push_back(p.stats.ms_total);
      noise.push_back(p.stats.depth_noise);
      valid.push_back(p.num_points);
    }
    for (int k = 0; k < frames; ++k) {
      raw[k] = reader.Read(k);
      pre[k] = Preprocess(raw[k], preprocess_config);
    }
    fmt::print("{}: {} frames {}x{}, median depth of frame 0 {:.2f} m\n", sequence, frames,
               raw[0].width(), raw[0].height(), pre[0].stats.median_depth);
    fmt::print(
        "preprocess ms/frame: read {:.1f}, denoise {:.1f}, flying+outliers {:.1f}, normals {:.1f}, "
        "total {:.1f} (max {:.1f}); target pixels {:.0f}; depth noise sigma {:.1f} mm (min {:.1f}, "
        "max {:.1f})\n",
        Mean(ms_read), Mean(ms_denoise), Mean(ms_outliers), Mean(ms_normals), Mean(ms_total),
        Percentile(ms_total, 1.0), Mean(valid), 1e3 * Mean(noise), 1e3 * Percentile(noise, 0.0),
        1e3 * Percentile(noise, 1.0));

    fmt::print(
        "{:<6} {:>5} {:>6} {:>6} {:>6} {:>6} {:>7} | {:>7} {:>7} {:>7} {:>6} {:>7} | {:>6} "
        "{:>6} {:>6} {:>6}\n",
        "det", "pairs", "feat", "match", "kept", "inl", "inl/mt", "rot50", "rot90", "rotmax",
        "fail", "unf90", "msFeat", "msMtch", "msFilt", "msRans");
    std::stringstream list(detectors);
    std::string name;
    while (std::getline(list, name, ',')) {
      FeatureConfig feature_config = base_features;
      feature_config.detector = ParseFeatureDetector(name);
      std::vector<FrameFeatures> features(frames);
      PairStats s;
      for (int k = 0; k < frames; ++k) {
        const auto t = Clock::now();
        features[k] = ExtractFeatures(raw[k], pre[k], feature_config);
        s.ms_features.push_back(MsSince(t));
        s.features.push_back(features[k].size());
      }
      for (int i = 0; i + gap < frames; i += stride) {
        const int j = i + gap;
        const auto gt_i = truth.find(reader.FrameIndex(i));
        const auto gt_j = truth.find(reader.FrameIndex(j));
        if (gt_i == truth.end() || gt_j == truth.end()) continue;
        const SE3 T_j_i_true = gt_j->second * gt_i->second.Inverse();
        ++s.pairs;
        auto t = Clock::now();
        const std::vector<DescriptorMatch> matches =
            MatchFeatures(features[i], features[j], MatchConfig{});
        s.ms_match.push_back(MsSince(t));
        const std::vector<PointMatch> pairs = ToPointMatches(features[i], features[j], matches);
        t = Clock::now();
        ConsistencyFilterResult filtered;
        if (no_filter) {
          filtered.kept.resize(pairs.size());
          std::iota(filtered.kept.begin(), filtered.kept.end(), 0);
        } else {
          filtered = FilterConsistentMatches(pairs, filter_config);
        }
        s.ms_filter.push_back(MsSince(t));
        std::vector<PointMatch> kept;
        for (int m : filtered.kept) kept.push_back(pairs[m]);
        t = Clock::now();
        const RansacResult ransac = EstimateRigidTransformRansac(kept, ransac_config);
        s.ms_ransac.push_back(MsSince(t));
        const RansacResult unfiltered = EstimateRigidTransformRansac(pairs, ransac_config);
        s.matches.push_back(pairs.size());
        s.kept.push_back(kept.size());
        s.rot_unfiltered_deg.push_back(
            unfiltered.success
                ? RotationGeodesicDistance(unfiltered.T_j_i.rotation(), T_j_i_true.rotation()) *
                      180.0 / M_PI
                : 180.0);
        if (!ransac.success) {
          ++s.failures;
          s.rot_deg.push_back(180.0);
          continue;
        }
        s.inliers.push_back(ransac.inliers.size());
        s.inlier_ratio.push_back(
            pairs.empty() ? 0.0 : static_cast<double>(ransac.inliers.size()) / pairs.size());
        s.rot_deg.push_back(
            RotationGeodesicDistance(ransac.T_j_i.rotation(), T_j_i_true.rotation()) * 180.0 /
            M_PI);
        s.trans_m.push_back((ransac.T_j_i.translation() - T_j_i_true.translation()).norm());
      }
      fmt::print(
          "{:<6} {:>5} {:>6.0f} {:>6.0f} {:>6.0f} {:>6.0f} {:>7.2f} | {:>7.2f} {:>7.2f} {:>7.2f} "
          "{:>6} {:>7.2f} | {:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f}\n",
          name, s.pairs, Mean(s.features), Mean(s.matches), Mean(s.kept), Mean(s.inliers),
          Mean(s.inlier_ratio), Percentile(s.rot_deg, 0.5), Percentile(s.rot_deg, 0.9),
          Percentile(s.rot_deg, 1.0), s.failures, Percentile(s.rot_unfiltered_deg, 0.9),
          Mean(s.ms_features), Mean(s.ms_match), Mean(s.ms_filter), Mean(s.ms_ransac));
      fmt::print("       translation error median {:.3f} m, 90% {:.3f} m\n",
                 Percentile(s.trans_m, 0.5), Percentile(s.trans_m, 0.9));
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "ncslam_frontend_eval: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
