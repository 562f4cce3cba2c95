#include "ncslam/frontends/trf_estimation.h"

#include <algorithm>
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

// A sigma that leaves a residual row free (its whitened value is ~0).
constexpr double kFreeSigma = 1e6;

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

TrfFusion::TrfFusion(const TrfeConfig& config, FactorGraph& graph)
    : config_(config), graph_(graph) {}

bool TrfFusion::HasNewKeyframes(const MemoryPool& pool) const {
  return !pool.empty() && pool.keyframes().back()->frame_index > last_keyframe_frame_;
}

bool TrfFusion::Due(const MemoryPool& pool) const {
  if (pool.size() < config_.min_keyframes) return false;
  const int made = static_cast<int>(estimate_.predictions.size());
  // One place is kept for the end-of-sequence prediction.
  if (made >= std::max(1, config_.max_predictions - (config_.run_at_end ? 1 : 0))) return false;
  const double coverage = ViewCoverage(pool, config_.coverage_angle_deg);
  if (made == 0) return coverage >= config_.min_coverage;
  int new_keyframes = 0;
  for (const auto& keyframe : pool.keyframes()) {
    new_keyframes += keyframe->frame_index > last_keyframe_frame_ ? 1 : 0;
  }
  return new_keyframes >= config_.rerun_keyframes ||
         coverage >= estimate_.predictions.back().coverage + config_.rerun_coverage;
}

const TrfEstimate& TrfFusion::Predict(const MemoryPool& pool, const trfe::TrfePredictor& predictor,
                                      int frame_index, const std::string& trigger) {
  TrfPrediction record;
  record.frame_index = frame_index;
  record.trigger = trigger;
  record.coverage = ViewCoverage(pool, config_.coverage_angle_deg);
  record.keyframes = pool.size();
  const trfe::CloudMatrix6f cloud = MergeKeyframeClouds(pool);
  record.cloud_points = static_cast<int>(cloud.rows());
  if (cloud.rows() < 64) {
    throw std::runtime_error("TRFE: the memory pool holds only " + std::to_string(cloud.rows()) +
                             " target points (64 needed)");
  }
  record.prediction = predictor.Predict(cloud);
  if (config_.save_clouds) record.cloud = cloud;
  origin_points_ = AreaUniformPoints(cloud, std::max(1e-6, record.prediction.scale / 20.0));
  origin_learned_ = config_.learned_origin && record.prediction.has_origin;
  record.origin = origin_learned_
                      ? record.prediction.origin
                      : SymmetricOrigin(origin_points_, Eigen::Matrix3d::Identity(), {});
  last_keyframe_frame_ = pool.keyframes().back()->frame_index;
  return Add(std::move(record));
}

const TrfEstimate& TrfFusion::Add(TrfPrediction record) {
  const trfe::TrfePrediction& p = record.prediction;
  record.weight = std::max(record.input_weight, 0.0) *
                  std::clamp(p.confidence * p.direction_confidence, 0.0, 1.0);
  const Eigen::Quaterniond q(p.R_cloud_trf);
  const Key key = kTrfFrameKey;
  if (!graph_.HasVariable(key)) {
    graph_.AddVariable(key, std::make_unique<PoseVariable>(SE3(q, record.origin)));
  }
  // Rotation only: the translation rows are left free (the origin has its own factor). A
  // prediction's rotation sigma grows as its weight falls.
  TrfAlignmentOptions options;
  options.symmetries = trfe::CategorySymmetries(p.category);
  options.axial = trfe::IsAxial(p.category);
  options.sigma_rotation =
      config_.sigma_rotation_deg * M_PI / 180.0 / std::sqrt(std::max(record.weight, 0.01));
  options.sigma_translation = kFreeSigma;
  options.kernel = RobustKernel::Cauchy(config_.kernel_width);
  rotation_factors_.push_back(
      graph_.AddFactor(std::make_unique<TrfAlignmentFactor>(key, q, record.origin, options)));
  estimate_.predictions.push_back(std::move(record));
  if (!origin_set_) {
    const TrfPrediction& latest = estimate_.predictions.back();
    ReplaceOriginFactor(latest.origin,
                        std::max(1e-6, config_.sigma_translation_ratio * latest.prediction.scale));
    estimate_.origin_source = OriginBase();
  }
  Solve();
  if (config_.symmetric_origin && !origin_set_ && !origin_points_.empty()) CentreOrigin();
  return estimate_;
}

const TrfEstimate& TrfFusion::SetOrigin(const Eigen::Vector3d& p_srf, double sigma,
                                        const std::string& source) {
  if (!has_estimate()) throw std::logic_error("TrfFusion::SetOrigin before any prediction");
  if (!p_srf.allFinite() || !(sigma > 0.0)) {
    throw std::invalid_argument("TrfFusion::SetOrigin: the origin must be finite, sigma positive");
  }
  origin_set_ = true;
  ReplaceOriginFactor(p_srf, sigma);
  estimate_.origin_source = source;
  Solve();
  return estimate_;
}

void TrfFusion::CentreOrigin() {
  // The body axes centred: those the categories of the supporting predictions centre, by
  // weight (a symmetry one prediction claims is not imposed on a frame others call asymmetric).
  std::array<double, 3> votes{};
  std::string categories;
  for (const TrfPrediction& record : estimate_.predictions) {
    if (!record.supports) continue;
    const std::array<bool, 3> axes = CentredAxes(record.prediction.category);
    for (int k = 0; k < 3; ++k) votes[k] += axes[k] ? record.weight : 0.0;
    if (categories.find(record.prediction.category_name) == std::string::npos) {
      categories += (categories.empty() ? "" : ", ") + record.prediction.category_name;
    }
  }
  std::array<bool, 3> centred{};
  std::string axes;
  for (int k = 0; k < 3; ++k) {
    centred[k] = estimate_.support > 0.0 && votes[k] > 0.5 * estimate_.support;
    if (centred[k]) axes += std::string(axes.empty() ? "" : ", ") + "XYZ"[k];
  }
  if (axes.empty()) return;
  const TrfPrediction& latest = estimate_.predictions.back();
  ReplaceOriginFactor(
      SymmetricOrigin(origin_points_, estimate_.T_srf_trf.rotation().toRotationMatrix(), centred,
                      latest.origin),
      std::max(1e-6, config_.sigma_translation_ratio * latest.prediction.scale));
  Solve();
  estimate_.origin_source = OriginBase() + ", centred along " + axes +
                            " (symmetries of the supporting predictions: " + categories + ")";
}

std::string TrfFusion::OriginBase() const {
  return origin_learned_ ? "learned origin of the merged keyframe cloud (the network's surface "
                           "centroid estimate)"
                         : "area-uniform centroid of the merged keyframe cloud";
}

void TrfFusion::ReplaceOriginFactor(const Eigen::Vector3d& p_srf, double sigma) {
  if (has_origin_factor_) graph_.RemoveFactor(origin_factor_);
  TrfAlignmentOptions options;  // translation only
  options.sigma_translation = sigma;
  options.sigma_rotation = kFreeSigma;
  const Eigen::Quaterniond q = graph_.PoseValue(kTrfFrameKey).rotation();
  origin_factor_ =
      graph_.AddFactor(std::make_unique<TrfAlignmentFactor>(kTrfFrameKey, q, p_srf, options));
  has_origin_factor_ = true;
}

void TrfFusion::Solve() {
  const auto start = std::chrono::steady_clock::now();
  const Key key = kTrfFrameKey;
  std::vector<const TrfAlignmentFactor*> factors;
  for (FactorId id : rotation_factors_) {
    factors.push_back(dynamic_cast<const TrfAlignmentFactor*>(&graph_.factor(id)));
  }
  const double agree = config_.agree_deg * M_PI / 180.0;
  // Support of a rotation: the weights of the predictions with an accepted answer near it.
  auto support = [&](const Eigen::Quaterniond& q, std::vector<TrfAnswer>* answers) {
    double sum = 0.0;
    for (size_t j = 0; j < factors.size(); ++j) {
      TrfAnswer answer = factors[j]->NearestAnswer(q);
      if (answer.angle <= agree) sum += estimate_.predictions[j].weight;
      if (answers) answers->push_back(std::move(answer));
    }
    return sum;
  };
  // Start at the best-supported prediction (ties: the later one, made on a larger pool).
  size_t best = 0;
  double best_support = -1.0;
  for (size_t i = 0; i < factors.size(); ++i) {
    const double s = support(factors[i]->measured_rotation(), nullptr);
    if (s >= best_support) best = i, best_support = s;
  }
  const SE3 current = graph_.PoseValue(key);
  graph_.SetPoseValue(key, SE3(factors[best]->measured_rotation(), current.translation()));
  const SolveReport report = CeresBackend().Solve(graph_, GraphWindow{key});
  if (!report.usable)
    throw std::runtime_error("TRFE: the T_srf_trf solve failed: " + report.message);
  estimate_.T_srf_trf = graph_.PoseValue(key);
  std::vector<TrfAnswer> answers;
  estimate_.support = support(estimate_.T_srf_trf.rotation(), &answers);
  estimate_.total_weight = 0.0;
  estimate_.supporting = 0;
  for (size_t j = 0; j < factors.size(); ++j) {
    TrfPrediction& record = estimate_.predictions[j];
    record.angle_deg = answers[j].angle * 180.0 / M_PI;
    record.answer_srf_trf = answers[j].q_srf_trf;
    record.supports = answers[j].angle <= agree;
    estimate_.total_weight += record.weight;
    estimate_.supporting += record.supports ? 1 : 0;
  }
  estimate_.confident = estimate_.supporting >= 2 && estimate_.support >= config_.min_support &&
                        estimate_.support >= 0.5 * estimate_.total_weight;
  estimate_.alignment_factors = static_cast<int>(graph_.FactorsOf(key).size());
  estimate_.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace ncslam
