#include "ncslam/frontends/trf_estimation.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "ncslam/backends/ceres_backend.h"
#include "ncslam/core/factor_graph.h"
#include "ncslam/core/key.h"
#include "ncslam/core/variable.h"
#include "ncslam/factors/trf_alignment_factor.h"
#include "ncslam/frontends/trfe/trfe_categories.h"

namespace ncslam {
namespace {

// Evenly spread unit directions (Fibonacci sphere).
const std::vector<Eigen::Vector3d>& CoverageDirections() {
  static const std::vector<Eigen::Vector3d> directions = [] {
    std::vector<Eigen::Vector3d> d;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kCoverageDirections; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / kCoverageDirections;
      const double r = std::sqrt(1.0 - z * z);
      d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
    }
    return d;
  }();
  return directions;
}

}  // namespace

double ViewCoverage(const MemoryPool& pool, double coverage_angle_deg) {
  const double cos_limit = std::cos(coverage_angle_deg * M_PI / 180.0);
  std::vector<Eigen::Vector3d> views;
  for (const auto& keyframe : pool.keyframes()) {
    const Eigen::Vector3d c_srf = keyframe->T_cam_srf.Inverse().translation();
    if (c_srf.norm() > 0) views.push_back(c_srf.normalized());
  }
  int covered = 0;
  for (const Eigen::Vector3d& d : CoverageDirections()) {
    for (const Eigen::Vector3d& v : views) {
      if (d.dot(v) >= cos_limit) {
        ++covered;
        break;
      }
    }
  }
  return covered / double(kCoverageDirections);
}

trfe::CloudMatrix6f MergeKeyframeClouds(const MemoryPool& pool) {
  size_t total = 0;
  for (const auto& keyframe : pool.keyframes()) total += keyframe->p_cam.size();
  trfe::CloudMatrix6f cloud(total, 6);
  Eigen::Index row = 0;
  for (const auto& keyframe : pool.keyframes()) {
    const SE3 T_srf_cam = keyframe->T_cam_srf.Inverse();
    const Eigen::Matrix3d R_srf_cam = T_srf_cam.rotation().toRotationMatrix();
    for (size_t i = 0; i < keyframe->p_cam.size(); ++i, ++row) {
      cloud.block<1, 3>(row, 0) = (T_srf_cam * keyframe->p_cam[i]).transpose().cast<float>();
      cloud.block<1, 3>(row, 3) = (R_srf_cam * keyframe->n_cam[i]).transpose().cast<float>();
    }
  }
  return cloud;
}

TrfEstimate EstimateTrf(const MemoryPool& pool, const trfe::TrfePredictor& predictor,
                        const TrfeConfig& config, int frame_index, const std::string& trigger,
                        FactorGraph& graph) {
  TrfEstimate estimate;
  estimate.frame_index = frame_index;
  estimate.trigger = trigger;
  estimate.coverage = ViewCoverage(pool, config.coverage_angle_deg);
  estimate.keyframes = pool.size();
  const trfe::CloudMatrix6f cloud = MergeKeyframeClouds(pool);
  estimate.cloud_points = static_cast<int>(cloud.rows());
  if (cloud.rows() < 64) {
    throw std::runtime_error("TRFE: the memory pool holds only " + std::to_string(cloud.rows()) +
                             " target points (64 needed)");
  }
  estimate.prediction = predictor.Predict(cloud);

  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector3d& centroid = estimate.prediction.centroid;
  const double radius = estimate.prediction.scale;
  const Eigen::Quaterniond q_srf_trf(estimate.prediction.R_cloud_trf);
  TrfAlignmentOptions options;
  options.symmetries = trfe::CategorySymmetries(estimate.prediction.category);
  options.axial = trfe::IsAxial(estimate.prediction.category);
  options.sigma_rotation = config.sigma_rotation_deg * M_PI / 180.0;
  options.sigma_translation = std::max(1e-6, config.sigma_translation_ratio * radius);

  // The TRF variable of the keyframe graph, created at the first prediction; each prediction
  // is one more alignment factor on it. The tracker's factors are relative poses in the SRF and
  // do not constrain T_srf_trf, so its window holds the alignment factors alone.
  const Key key = kTrfFrameKey;
  if (!graph.HasVariable(key)) {
    graph.AddVariable(key, std::make_unique<PoseVariable>(SE3(q_srf_trf, centroid)));
  }
  graph.AddFactor(std::make_unique<TrfAlignmentFactor>(key, q_srf_trf, centroid, options));
  const SolveReport report = CeresBackend().Solve(graph, GraphWindow{key});
  if (!report.usable) {
    throw std::runtime_error("TRFE: the T_srf_trf solve failed: " + report.message);
  }
  estimate.T_srf_trf = graph.PoseValue(key);
  estimate.alignment_factors = static_cast<int>(graph.FactorsOf(key).size());
  estimate.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return estimate;
}

}  // namespace ncslam
