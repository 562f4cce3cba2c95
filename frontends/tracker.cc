#include "ncslam/frontends/tracker.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ncslam/frontends/pose_graph.h"

namespace ncslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

std::vector<PointMatch> Select(const std::vector<PointMatch>& matches,
                               const std::vector<int>& indices) {
  std::vector<PointMatch> out;
  out.reserve(indices.size());
  for (int i : indices) out.push_back(matches[i]);
  return out;
}

}  // namespace

std::string TrackingStateName(TrackingState state) {
  switch (state) {
    case TrackingState::kWaiting:
      return "waiting";
    case TrackingState::kInitialised:
      return "initialised";
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kRelocalised:
      return "relocalised";
    case TrackingState::kLost:
      return "lost";
  }
  return "unknown";
}

Tracker::Tracker(const TrackerConfig& config) : config_(config), pool_(config.pool) {
  ValidateTrackerConfig(config_);
}

SE3 Tracker::Predict(int frame_index) const {
  const SE3& T_prev = previous_->T_cam_srf;
  if (!velocity_) return T_prev;
  const double gap = std::max(1, frame_index - previous_index_);
  return SE3::Exp(gap * velocity_->Log()) * T_prev;
}

std::vector<Tracker::Reference> Tracker::References(const SE3& T_pred) const {
  std::vector<Reference> refs;
  refs.push_back({previous_, false});
  if (!config_.tracking.temporal) return refs;
  for (const auto& kf : pool_.Select(T_pred, config_.tracking.memory_frames)) {
    if (kf->frame_index == previous_->frame_index) {
      refs.front().in_pool = true;  // the previous frame is itself a keyframe
      refs.front().keyframe = kf;
      continue;
    }
    refs.push_back({kf, true});
  }
  return refs;
}

double NoiseMatchThreshold(const TrackingConfig& c, double depth_noise, double z, double focal) {
  if (!c.adaptive_thresholds || !(depth_noise > 0.0) || !(z > 0.0) || !(focal > 0.0)) return 0.0;
  const double pixel = c.keypoint_sigma_px * z / focal;
  return c.threshold_sigmas * std::sqrt(depth_noise * depth_noise + pixel * pixel);
}

Tracker::Thresholds Tracker::PairThresholds(const Keyframe& a, const Keyframe& b) const {
  Thresholds t{config_.ransac, config_.filter};
  const double threshold =
      NoiseMatchThreshold(config_.tracking, std::max(a.depth_noise, b.depth_noise),
                          std::max(a.median_depth, b.median_depth), std::max(a.focal, b.focal));
  if (threshold <= 0.0) return t;
  t.ransac.inlier_threshold = std::max(t.ransac.inlier_threshold, threshold);
  t.ransac.inlier_threshold_per_metre = 0.0;
  t.filter.distance_tolerance = std::max(t.filter.distance_tolerance, threshold);
  t.filter.distance_tolerance_per_metre = 0.0;
  return t;
}

Tracker::RefMatch Tracker::MatchReference(const Reference& ref, const Keyframe& current_frame,
                                          StageTimings& timings) const {
  const FrameFeatures& current = current_frame.features;
  RefMatch out;
  out.ref = ref;
  out.thresholds = PairThresholds(*ref.keyframe, current_frame);
  auto start = std::chrono::steady_clock::now();
  const std::vector<DescriptorMatch> dm =
      MatchFeatures(ref.keyframe->features, current, config_.matching);
  out.matches = ToPointMatches(ref.keyframe->features, current, dm);
  timings.matching_ms += MsSince(start);
  if (config_.tracking.use_3d_filter && out.matches.size() >= 3) {
    start = std::chrono::steady_clock::now();
    out.matches =
        Select(out.matches, FilterConsistentMatches(out.matches, out.thresholds.filter).kept);
    timings.filter_ms += MsSince(start);
  }
  start = std::chrono::steady_clock::now();
  out.ransac = EstimateRigidTransformRansac(out.matches, out.thresholds.ransac);
  timings.ransac_ms += MsSince(start);
  return out;
}

std::vector<Tracker::RefMatch> Tracker::MatchReferences(const std::vector<Reference>& refs,
                                                        const Keyframe& current,
                                                        StageTimings& timings) const {
  std::vector<RefMatch> matched(refs.size());
  std::vector<StageTimings> ref_timings(refs.size());
  // Each reference is independent (MatchReference is const and seeds its own RANSAC).
  cv::parallel_for_(cv::Range(0, static_cast<int>(refs.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      matched[i] = MatchReference(refs[i], current, ref_timings[i]);
    }
  });
  for (const StageTimings& t : ref_timings) {
    timings.matching_ms += t.matching_ms;
    timings.filter_ms += t.filter_ms;
    timings.ransac_ms += t.ransac_ms;
  }
  return matched;
}

const std::vector<PointMatch>& Tracker::KeyframeMatches(const Keyframe& a, const Keyframe& b) {
  const auto key = std::make_pair(a.frame_index, b.frame_index);
  auto it = keyframe_matches_.find(key);
  if (it != keyframe_matches_.end()) return it->second;
  std::vector<PointMatch> matches = ToPointMatches(
      a.features, b.features, MatchFeatures(a.features, b.features, config_.matching));
  const Thresholds thresholds = PairThresholds(a, b);
  if (config_.tracking.use_3d_filter && matches.size() >= 3) {
    matches = Select(matches, FilterConsistentMatches(matches, thresholds.filter).kept);
  }
  // Only matches consistent with the two keyframes' current poses: the pool's estimate is the
  // better prior than a fresh RANSAC between two possibly distant views.
  const SE3 T_b_a = b.T_cam_srf * a.T_cam_srf.Inverse();
  std::vector<PointMatch> inliers =
      Select(matches, RansacInliers(matches, T_b_a, thresholds.ransac));
  if (static_cast<int>(inliers.size()) < config_.tracking.min_inliers) inliers.clear();
  return keyframe_matches_.emplace(key, std::move(inliers)).first->second;
}

bool Tracker::IsJump(const SE3& T, const SE3& T_pred) const {
  const double rotation = RotationGeodesicDistance(T.rotation(), T_pred.rotation());
  const double range = std::max(T_pred.translation().norm(), 1e-6);
  const double translation = (T.translation() - T_pred.translation()).norm();
  return rotation > config_.tracking.max_jump_rotation_deg * kDeg ||
         translation > config_.tracking.max_jump_translation_ratio * range;
}

int Tracker::AssociateDense(const std::vector<const RefMatch*>& used,
                            const std::vector<GraphVertex>& vertices, const PreprocessedFrame& pre,
                            const Eigen::Matrix3d& K, std::vector<GraphEdge>& edges) const {
  int total = 0;
  for (size_t a = 0; a < used.size(); ++a) {
    std::vector<PointMatch>& plane = edges[a].plane_matches;
    plane.clear();
    const Keyframe& kf = *used[a]->ref.keyframe;
    if (!used[a]->ref.in_pool || kf.p_cam.empty()) continue;
    const RansacConfig& r = used[a]->thresholds.ransac;
    const double threshold = r.inlier_threshold + r.inlier_threshold_per_metre * kf.median_depth;
    const DenseGates gates{config_.dense.distance_gate_factor * threshold,
                           config_.dense.plane_gate_factor * threshold};
    plane = AssociateProjective(kf.p_cam, kf.n_cam,
                                vertices[0].T_cam_srf * vertices[a + 1].T_cam_srf.Inverse(), pre, K,
                                gates, config_.dense);
    if (static_cast<int>(plane.size()) < config_.dense.min_matches) plane.clear();
    total += static_cast<int>(plane.size());
  }
  return total;
}

PoseGraphResult Tracker::DenseRounds(const std::vector<const RefMatch*>& used,
                                     std::vector<GraphVertex>& vertices,
                                     const std::vector<GraphEdge>& edges_in,
                                     const PreprocessedFrame& pre, const Eigen::Matrix3d& K,
                                     FrameResult& result) const {
  std::vector<GraphEdge> edges = edges_in;
  // Dense refinement (ICP rounds): associate each memory keyframe's cloud with this frame under
  // the current estimate, and solve with the current frame held by those point-to-plane edges
  // alone; the feature matches located the frame and chose the associations, the geometry
  // refines it (feature matches on shading, highlights and silhouettes bias rotations that keep
  // the silhouette, see dense_association.h; with them in the solve the mean E_R on
  // hubble_large_motion seeds 1-3 was 2.20/0.19/13.7 deg, without 0.10/0.06/5.09). Directions
  // the geometry leaves free keep the feature estimate (the solve starts there and has no
  // gradient along them). Without any dense edge: the feature graph.
  for (size_t a = 0; a < used.size(); ++a) edges[a].matches.clear();
  PoseGraphResult best;
  best.report.usable = false;
  result.dense_matches = 0;
  const int rounds = config_.dense.enabled ? config_.dense.iterations : 0;
  for (int round = 0; round < rounds; ++round) {
    const int dense = AssociateDense(used, vertices, pre, K, edges);
    if (dense == 0) break;
    PoseGraphResult solved = OptimizePoseGraph(vertices, edges, config_.graph);
    if (!solved.report.usable) break;
    for (size_t v = 0; v < vertices.size(); ++v) vertices[v].T_cam_srf = solved.T_cam_srf[v];
    result.dense_matches = dense;
    best = std::move(solved);
  }
  return best;
}

bool Tracker::LocaliseDense(const Keyframe& current_frame, const PreprocessedFrame& pre,
                            const Eigen::Matrix3d& K, const SE3& T_pred, FrameResult& result) {
  const auto graph_start = std::chrono::steady_clock::now();
  std::vector<RefMatch> refs;
  for (const auto& kf : pool_.Select(T_pred, config_.tracking.memory_frames)) {
    const bool free =
        config_.graph.optimize_memory_poses && !kf->fixed && kf.get() != &pool_.anchor();
    if (free || kf->p_cam.empty()) continue;
    RefMatch m;
    m.ref = {kf, true};
    m.thresholds = PairThresholds(*kf, current_frame);
    refs.push_back(std::move(m));
  }
  std::vector<GraphVertex> vertices{{current_frame.frame_index, T_pred, false}};
  std::vector<GraphEdge> edges;
  std::vector<const RefMatch*> used;
  for (const RefMatch& m : refs) {
    edges.push_back({static_cast<int>(vertices.size()), 0, {}, {}});
    vertices.push_back({m.ref.keyframe->frame_index, m.ref.keyframe->T_cam_srf, true});
    used.push_back(&m);
  }
  const PoseGraphResult solved = DenseRounds(used, vertices, edges, pre, K, result);
  result.timings.graph_ms += MsSince(graph_start);
  result.graph_vertices = static_cast<int>(vertices.size());
  result.graph_edges = static_cast<int>(edges.size());
  if (result.dense_matches < config_.dense.min_tracking_matches || !solved.report.usable ||
      IsJump(solved.T_cam_srf[0], T_pred)) {
    return false;
  }
  result.T_cam_srf = solved.T_cam_srf[0];
  result.has_pose = true;
  return true;
}

bool Tracker::Localise(const std::vector<RefMatch>& matched, const FrameFeatures& current,
                       const PreprocessedFrame& pre, const Eigen::Matrix3d& K, const SE3& T_pred,
                       bool check_jump, int min_inliers, FrameResult& result) {
  const RefMatch* best = nullptr;
  for (const RefMatch& m : matched) {
    if (!m.ransac.success) continue;
    if (!best || m.ransac.inliers.size() > best->ransac.inliers.size()) best = &m;
  }
  result.inliers = best ? static_cast<int>(best->ransac.inliers.size()) : 0;
  if (!best || result.inliers < min_inliers) {
    result.note = "too few inliers (" + std::to_string(result.inliers) + ")";
    return false;
  }
  const SE3 T_coarse = best->ransac.T_j_i * best->ref.keyframe->T_cam_srf;
  if (check_jump && IsJump(T_coarse, T_pred)) {
    result.note = "coarse pose jumps from the prediction";
    return false;
  }

  // Vertices: the current frame (0) and every reference with enough inliers under the coarse
  // pose; edges to the current frame, and between memory keyframes.
  const auto graph_start = std::chrono::steady_clock::now();
  std::vector<GraphVertex> vertices{{current.index, T_coarse, false}};
  std::vector<GraphEdge> edges;
  std::vector<const RefMatch*> used;
  for (const RefMatch& m : matched) {
    const SE3 T_cur_ref = T_coarse * m.ref.keyframe->T_cam_srf.Inverse();
    std::vector<PointMatch> inliers =
        Select(m.matches, RansacInliers(m.matches, T_cur_ref, m.thresholds.ransac));
    const bool free = config_.graph.optimize_memory_poses && m.ref.in_pool &&
                      !m.ref.keyframe->fixed && m.ref.keyframe.get() != &pool_.anchor();
    if (static_cast<int>(inliers.size()) < config_.ransac.min_inliers) {
      // A fixed keyframe with its cloud can still hold the frame by the dense term: at 10 deg
      // of baseline and 40 m, feature matches thin out long before the surfaces stop
      // overlapping, and without such edges the frame is held by the previous frame alone.
      const bool dense_only = config_.dense.enabled && config_.dense.iterations > 0 &&
                              m.ref.in_pool && !free && !m.ref.keyframe->p_cam.empty();
      if (!dense_only) continue;
      inliers.clear();
    }
    const int v = static_cast<int>(vertices.size());
    vertices.push_back({m.ref.keyframe->frame_index, m.ref.keyframe->T_cam_srf, !free});
    edges.push_back({v, 0, std::move(inliers)});
    used.push_back(&m);
  }
  // The gauge: a fixed reference with feature matches (the anchor, the keyframes), else the
  // reference with the most inliers; dense-only references count only when dense edges exist.
  bool gauge = false;
  for (size_t v = 1; v < vertices.size(); ++v) {
    gauge |= vertices[v].fixed && !edges[v - 1].matches.empty();
  }
  if (!gauge) {
    size_t best_v = 1;
    for (size_t v = 1; v < vertices.size(); ++v) {
      if (edges[v - 1].matches.size() > edges[best_v - 1].matches.size()) best_v = v;
    }
    vertices[best_v].fixed = true;
  }
  if (config_.graph.memory_edges) {
    for (size_t a = 0; a < used.size(); ++a) {
      for (size_t b = a + 1; b < used.size(); ++b) {
        if (!used[a]->ref.in_pool || !used[b]->ref.in_pool) continue;
        if (vertices[a + 1].fixed && vertices[b + 1].fixed) continue;  // constrains nothing
        const auto& matches = KeyframeMatches(*used[a]->ref.keyframe, *used[b]->ref.keyframe);
        if (!matches.empty()) {
          edges.push_back({static_cast<int>(a) + 1, static_cast<int>(b) + 1, matches});
        }
      }
    }
  }
  PoseGraphResult solved = DenseRounds(used, vertices, edges, pre, K, result);
  if (result.dense_matches == 0) solved = OptimizePoseGraph(vertices, edges, config_.graph);
  result.timings.graph_ms += MsSince(graph_start);
  result.graph_vertices = static_cast<int>(vertices.size());
  result.graph_edges = static_cast<int>(edges.size());
  const SE3& T_refined = solved.T_cam_srf[0];
  if (!solved.report.usable || (check_jump && IsJump(T_refined, T_pred))) {
    result.note = solved.report.usable ? "refined pose jumps from the prediction"
                                       : "pose graph failed: " + solved.report.message;
    return false;
  }
  for (size_t v = 1; v < vertices.size(); ++v) {
    if (!vertices[v].fixed) used[v - 1]->ref.keyframe->T_cam_srf = solved.T_cam_srf[v];
  }
  result.T_cam_srf = T_refined;
  result.has_pose = true;
  return true;
}

FrameResult Tracker::Track(const RgbdFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  FrameResult result;
  result.frame_index = frame.index;

  auto t = std::chrono::steady_clock::now();
  const PreprocessedFrame pre = Preprocess(frame, config_.preprocess);
  result.timings.preprocess_ms = MsSince(t);
  t = std::chrono::steady_clock::now();
  auto keyframe = std::make_shared<Keyframe>();
  keyframe->frame_index = frame.index;
  keyframe->features = ExtractFeatures(frame, pre, config_.features);
  keyframe->features.index = frame.index;
  keyframe->depth_noise = pre.stats.depth_noise;
  keyframe->median_depth = pre.stats.median_depth;
  keyframe->focal = frame.K(0, 0);
  result.timings.features_ms = MsSince(t);
  auto finish = [&]() {
    result.timings.total_ms = MsSince(start);
    return result;
  };

  if (!previous_) {
    // Initialisation: the SRF (identity rotation, origin at the target's centroid).
    if (pre.num_points == 0 || keyframe->features.size() < config_.tracking.min_inliers) {
      result.state = TrackingState::kWaiting;
      result.note = pre.num_points == 0 ? "no target depth" : "too few features";
      return finish();
    }
    keyframe->T_cam_srf = SE3(Eigen::Quaterniond::Identity(), pre.centroid_cam);
    const OrientedCloud cloud = ExtractCloud(pre, config_.pool.cloud_stride);
    keyframe->p_cam = cloud.p_cam;
    keyframe->n_cam = cloud.n_cam;
    pool_.Insert(keyframe);
    previous_ = keyframe;
    previous_index_ = frame.index;
    result.state = TrackingState::kInitialised;
    result.has_pose = true;
    result.T_cam_srf = keyframe->T_cam_srf;
    result.keyframe = true;
    return finish();
  }

  const SE3 T_pred = Predict(frame.index);
  const bool lost_before = frame.index - previous_index_ > 1;
  bool ok = false;
  if (pre.num_points == 0 || keyframe->features.size() < 3) {
    result.note = pre.num_points == 0 ? "no target depth" : "too few features";
  } else {
    const std::vector<RefMatch> matched =
        MatchReferences(References(T_pred), *keyframe, result.timings);
    result.references = static_cast<int>(matched.size());
    ok = Localise(matched, keyframe->features, pre, frame.K, T_pred,
                  velocity_.has_value() && !lost_before, config_.tracking.min_inliers, result);
    result.state = lost_before ? TrackingState::kRelocalised : TrackingState::kTracking;
    if (!ok) {
      // Re-localisation against the whole pool, without the prediction.
      std::vector<Reference> everything;
      for (const auto& kf : pool_.keyframes()) everything.push_back({kf, true});
      const std::vector<RefMatch> all = MatchReferences(everything, *keyframe, result.timings);
      const std::string why = result.note;
      ok = Localise(all, keyframe->features, pre, frame.K, T_pred, false,
                    config_.tracking.relocalize_min_inliers, result);
      result.state = TrackingState::kRelocalised;
      if (ok) result.note = "relocalised after: " + why;
      if (!ok) result.note = why;
    }
  }
  // Features failed (too few of them, or too few inliers even against the whole pool): the
  // dense term alone from the prediction, while the track is fresh (ICP through a feature-poor
  // view, e.g. a CubeSat face seen head-on, or a blinded camera).
  if (!ok && pre.num_points > 0 && velocity_.has_value() && !lost_before &&
      LocaliseDense(*keyframe, pre, frame.K, T_pred, result)) {
    ok = true;
    result.state = TrackingState::kTracking;
    result.note = "dense only (features: " + result.note + ")";
  }
  if (!ok) {
    result.state = TrackingState::kLost;
    result.has_pose = true;
    result.T_cam_srf = T_pred;
    return finish();
  }

  velocity_ = frame.index - previous_index_ == 1
                  ? std::optional<SE3>(result.T_cam_srf * previous_->T_cam_srf.Inverse())
                  : std::nullopt;
  keyframe->T_cam_srf = result.T_cam_srf;
  if (pool_.ShouldInsert(result.T_cam_srf)) {
    const OrientedCloud cloud = ExtractCloud(pre, config_.pool.cloud_stride);
    keyframe->p_cam = cloud.p_cam;
    keyframe->n_cam = cloud.n_cam;
    const int evicted = pool_.Insert(keyframe);
    if (evicted >= 0) {
      for (auto it = keyframe_matches_.begin(); it != keyframe_matches_.end();) {
        it = (it->first.first == evicted || it->first.second == evicted)
                 ? keyframe_matches_.erase(it)
                 : std::next(it);
      }
    }
    result.keyframe = true;
  }
  previous_ = keyframe;
  previous_index_ = frame.index;
  return finish();
}

}  // namespace ncslam
