#include "ncslam/frontends/tracker.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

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
    case TrackingState::kSkipped:
      return "skipped";
  }
  return "unknown";
}

Tracker::Tracker(const TrackerConfig& config)
    : config_(config), pool_(config.pool), graph_(config.graph) {
  ValidateTrackerConfig(config_);
}

std::vector<int> Tracker::FrameWindow::FreeFrames() const {
  std::vector<int> frames{frame};
  for (const WindowEdge& e : edges) {
    if (e.free) frames.push_back(e.match->ref.keyframe->frame_index);
  }
  return frames;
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
  // The noise of the pair's far parts where it is known (the larger of the two), else of the
  // whole frames: a frame's near parts have less stereo noise, and a threshold from them
  // threw out the far parts' features (a wing at 3 m over the body at 10 m).
  const auto noise = [](const Keyframe& k) {
    return k.far_depth_noise > 0.0 ? k.far_depth_noise : k.depth_noise;
  };
  const auto range = [](const Keyframe& k) {
    return k.far_depth > 0.0 ? k.far_depth : k.median_depth;
  };
  const double threshold =
      NoiseMatchThreshold(config_.tracking, std::max(noise(a), noise(b)),
                          std::max(range(a), range(b)), std::max(a.focal, b.focal));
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

void Tracker::EnsureKeyframeEdge(const Keyframe& a, const Keyframe& b) {
  const auto pair = std::minmax(a.frame_index, b.frame_index);
  if (!keyframe_pairs_.insert(pair).second) return;
  std::vector<PointMatch> matches = ToPointMatches(
      a.features, b.features, MatchFeatures(a.features, b.features, config_.matching));
  const Thresholds thresholds = PairThresholds(a, b);
  if (config_.tracking.use_3d_filter && matches.size() >= 3) {
    matches = Select(matches, FilterConsistentMatches(matches, thresholds.filter).kept);
  }
  // Only matches consistent with the two keyframes' current poses: the pool's estimate is the
  // better prior than a fresh RANSAC between two possibly distant views.
  const SE3 T_b_a = b.T_cam_srf * a.T_cam_srf.Inverse();
  const std::vector<PointMatch> inliers =
      Select(matches, RansacInliers(matches, T_b_a, thresholds.ransac));
  if (static_cast<int>(inliers.size()) < config_.tracking.min_inliers) return;
  graph_.AddEdge(a.frame_index, b.frame_index, inliers, {});
}

bool Tracker::IsJump(const SE3& T, const SE3& T_pred) const {
  const double rotation = RotationGeodesicDistance(T.rotation(), T_pred.rotation());
  const double range = std::max(T_pred.translation().norm(), 1e-6);
  const double translation = (T.translation() - T_pred.translation()).norm();
  return rotation > config_.tracking.max_jump_rotation_deg * kDeg ||
         translation > config_.tracking.max_jump_translation_ratio * range;
}

void Tracker::SetFrameEdges(const FrameWindow& window, bool dense) {
  graph_.RemoveEdges(window.frame);
  for (const WindowEdge& e : window.edges) {
    if (dense) {
      graph_.AddEdge(e.ref_frame, window.frame, {}, e.plane);
    } else {
      graph_.AddEdge(e.ref_frame, window.frame, e.inliers, {});
    }
  }
}

int Tracker::AssociateDense(FrameWindow& window, const PreprocessedFrame& pre,
                            const Eigen::Matrix3d& K) const {
  int total = 0;
  const SE3 T_cur = graph_.Pose(window.frame);
  for (WindowEdge& e : window.edges) {
    e.plane.clear();
    const Keyframe& kf = *e.match->ref.keyframe;
    if (!e.match->ref.in_pool || kf.p_cam.empty()) continue;
    const RansacConfig& r = e.match->thresholds.ransac;
    const double threshold = r.inlier_threshold + r.inlier_threshold_per_metre * kf.median_depth;
    const DenseGates gates{config_.dense.distance_gate_factor * threshold,
                           config_.dense.plane_gate_factor * threshold};
    e.plane = AssociateProjective(kf.p_cam, kf.n_cam, T_cur * graph_.Pose(kf.frame_index).Inverse(),
                                  pre, K, gates, config_.dense);
    if (static_cast<int>(e.plane.size()) < config_.dense.min_matches) e.plane.clear();
    total += static_cast<int>(e.plane.size());
  }
  return total;
}

SolveReport Tracker::DenseRounds(FrameWindow& window, const PreprocessedFrame& pre,
                                 const Eigen::Matrix3d& K, FrameResult& result) {
  // Dense refinement (ICP rounds): associate each memory keyframe's cloud with this frame under
  // the current estimate, and solve with the current frame held by those point-to-plane edges
  // alone; the feature matches located the frame and chose the associations, the geometry
  // refines it (feature matches on shading, highlights and silhouettes bias rotations that keep
  // the silhouette, see dense_association.h; with them in the solve the mean E_R on
  // hubble_large_motion seeds 1-3 was 2.20/0.19/13.7 deg, without 0.10/0.06/5.09). Directions
  // the geometry leaves free keep the feature estimate (the solve starts there and has no
  // gradient along them). A round that fails leaves the graph at the last usable one.
  SolveReport best;
  best.usable = false;
  result.dense_matches = 0;
  std::vector<std::vector<PointMatch>> solved_plane(window.edges.size());
  const int rounds = config_.dense.enabled ? config_.dense.iterations : 0;
  for (int round = 0; round < rounds; ++round) {
    const int dense = AssociateDense(window, pre, K);
    if (dense == 0) break;
    SetFrameEdges(window, /*dense=*/true);
    SolveReport solved = graph_.Solve(window.FreeFrames());
    if (!solved.usable) break;
    result.dense_matches = dense;
    for (size_t e = 0; e < window.edges.size(); ++e) solved_plane[e] = window.edges[e].plane;
    best = std::move(solved);
  }
  for (size_t e = 0; e < window.edges.size(); ++e) window.edges[e].plane = solved_plane[e];
  return best;
}

const Tracker::RefMatch* Tracker::BestReference(const std::vector<RefMatch>& matched,
                                                int min_inliers, FrameResult& result) const {
  const RefMatch* best = nullptr;
  for (const RefMatch& m : matched) {
    if (!m.ransac.success) continue;
    if (!best || m.ransac.inliers.size() > best->ransac.inliers.size()) best = &m;
  }
  result.inliers = best ? static_cast<int>(best->ransac.inliers.size()) : 0;
  if (!best || result.inliers < min_inliers) {
    result.note = "too few inliers (" + std::to_string(result.inliers) + ")";
    return nullptr;
  }
  return best;
}

Tracker::FrameWindow Tracker::BuildWindow(const std::vector<RefMatch>& matched, int frame,
                                          const SE3& T_coarse) const {
  // Every reference with enough inliers under the coarse pose joins, and every fixed keyframe
  // with its cloud: at 10 deg of baseline and 40 m, feature matches thin out long before the
  // surfaces stop overlapping, and without such edges the frame is held by the previous frame
  // alone.
  FrameWindow window;
  window.frame = frame;
  for (const RefMatch& m : matched) {
    const SE3 T_cur_ref = T_coarse * m.ref.keyframe->T_cam_srf.Inverse();
    WindowEdge edge;
    edge.match = &m;
    edge.ref_frame = m.ref.keyframe->frame_index;
    edge.in_pool = m.ref.in_pool;
    edge.inliers = Select(m.matches, RansacInliers(m.matches, T_cur_ref, m.thresholds.ransac));
    edge.free = config_.graph.optimize_memory_poses && m.ref.in_pool && !m.ref.keyframe->fixed;
    if (static_cast<int>(edge.inliers.size()) < config_.ransac.min_inliers) {
      const bool dense_only = config_.dense.enabled && config_.dense.iterations > 0 &&
                              m.ref.in_pool && !edge.free && !m.ref.keyframe->p_cam.empty();
      if (!dense_only) continue;
      edge.inliers.clear();
    }
    window.edges.push_back(std::move(edge));
  }
  return window;
}

void Tracker::ChooseGauge(FrameWindow& window) const {
  // The gauge: a fixed reference with feature matches (the anchor, the keyframes), else the
  // reference with the most inliers; dense-only references count only when dense edges exist.
  if (window.edges.empty()) return;
  for (const WindowEdge& e : window.edges) {
    if (!e.free && !e.inliers.empty()) return;
  }
  WindowEdge* best = &window.edges.front();
  for (WindowEdge& e : window.edges) {
    if (e.inliers.size() > best->inliers.size()) best = &e;
  }
  best->free = false;
}

void Tracker::AddMemoryEdges(const FrameWindow& window) {
  if (!config_.graph.KeepsMemoryEdges()) return;
  for (size_t a = 0; a < window.edges.size(); ++a) {
    for (size_t b = a + 1; b < window.edges.size(); ++b) {
      const WindowEdge& ea = window.edges[a];
      const WindowEdge& eb = window.edges[b];
      if (!ea.match->ref.in_pool || !eb.match->ref.in_pool) continue;
      if (!ea.free && !eb.free) continue;  // constrains nothing in this window
      EnsureKeyframeEdge(*ea.match->ref.keyframe, *eb.match->ref.keyframe);
    }
  }
}

SolveReport Tracker::Refine(FrameWindow& window, const PreprocessedFrame& pre,
                            const Eigen::Matrix3d& K, FrameResult& result) {
  SolveReport solved = DenseRounds(window, pre, K, result);
  if (result.dense_matches == 0) {
    SetFrameEdges(window, /*dense=*/false);
    solved = graph_.Solve(window.FreeFrames());
  }
  result.graph_vertices = solved.parameter_blocks / 2;  // a pose is two blocks
  result.graph_edges = solved.residual_blocks;
  return solved;
}

bool Tracker::Localise(const std::vector<RefMatch>& matched, const PreprocessedFrame& pre,
                       const Eigen::Matrix3d& K, int frame, const SE3& T_pred, bool check_jump,
                       int min_inliers, FrameResult& result) {
  const RefMatch* best = BestReference(matched, min_inliers, result);
  if (!best) return false;
  const SE3 T_coarse = best->ransac.T_j_i * best->ref.keyframe->T_cam_srf;
  if (check_jump && IsJump(T_coarse, T_pred)) {
    result.note = "coarse pose jumps from the prediction";
    return false;
  }
  const auto graph_start = std::chrono::steady_clock::now();
  FrameWindow window = BuildWindow(matched, frame, T_coarse);
  ChooseGauge(window);
  AddMemoryEdges(window);
  graph_.SetPose(frame, T_coarse);
  const SolveReport solved = Refine(window, pre, K, result);
  result.timings.graph_ms += MsSince(graph_start);
  const SE3 T_refined = graph_.Pose(frame);
  if (!solved.usable || (check_jump && IsJump(T_refined, T_pred))) {
    result.note = solved.usable ? "refined pose jumps from the prediction"
                                : "pose graph failed: " + solved.message;
    return false;
  }
  for (WindowEdge& e : window.edges) {
    if (e.free) e.match->ref.keyframe->T_cam_srf = graph_.Pose(e.ref_frame);
    e.match = nullptr;  // `matched` ends with the caller; Accept needs the edges alone
  }
  accepted_ = std::move(window);
  result.T_cam_srf = T_refined;
  result.has_pose = true;
  return true;
}

bool Tracker::HoldByDenseTerm(const Keyframe& current, const PreprocessedFrame& pre,
                              const Eigen::Matrix3d& K, const SE3& T_pred, bool check_jump,
                              FrameResult& result) {
  const auto graph_start = std::chrono::steady_clock::now();
  std::vector<RefMatch> refs;
  for (const auto& kf : pool_.Select(T_pred, config_.tracking.memory_frames)) {
    const bool free = config_.graph.optimize_memory_poses && !kf->fixed;
    if (free || kf->p_cam.empty()) continue;
    RefMatch m;
    m.ref = {kf, true};
    m.thresholds = PairThresholds(*kf, current);
    refs.push_back(std::move(m));
  }
  // Enough associations: dense.min_tracking_matches, or half the largest reference cloud where
  // that is smaller (a small target), but never fewer than a dense edge needs.
  size_t largest_cloud = 0;
  for (const RefMatch& m : refs)
    largest_cloud = std::max(largest_cloud, m.ref.keyframe->p_cam.size());
  const int required =
      std::min(config_.dense.min_tracking_matches,
               std::max(config_.dense.min_matches, static_cast<int>(largest_cloud / 2)));
  FrameWindow window;
  window.frame = current.frame_index;
  for (const RefMatch& m : refs) {
    WindowEdge edge;
    edge.match = &m;
    edge.ref_frame = m.ref.keyframe->frame_index;
    edge.in_pool = true;
    window.edges.push_back(std::move(edge));
  }
  graph_.SetPose(current.frame_index, T_pred);
  const SolveReport solved = DenseRounds(window, pre, K, result);
  result.timings.graph_ms += MsSince(graph_start);
  result.graph_vertices = solved.parameter_blocks / 2;
  result.graph_edges = solved.residual_blocks;
  const SE3 T = graph_.Pose(current.frame_index);
  if (result.dense_matches < required || !solved.usable || (check_jump && IsJump(T, T_pred))) {
    return false;
  }
  for (WindowEdge& e : window.edges) e.match = nullptr;  // `refs` ends here
  accepted_ = std::move(window);
  result.T_cam_srf = T;
  result.has_pose = true;
  return true;
}

void Tracker::SyncPoolFromGraph() {
  for (const auto& kf : pool_.keyframes()) {
    kf->T_cam_srf = graph_.Pose(kf->frame_index);
    kf->fixed = graph_.IsFixed(kf->frame_index);
  }
}

std::shared_ptr<Keyframe> Tracker::PrepareFrame(const RgbdFrame& frame,
                                                const PreprocessedFrame& pre,
                                                FrameResult& result) const {
  const auto t = std::chrono::steady_clock::now();
  auto keyframe = std::make_shared<Keyframe>();
  keyframe->frame_index = frame.index;
  keyframe->features = ExtractFeatures(frame, pre, config_.features);
  keyframe->features.index = frame.index;
  keyframe->depth_noise = pre.stats.depth_noise;
  keyframe->median_depth = pre.stats.median_depth;
  keyframe->far_depth = pre.stats.far_depth;
  keyframe->far_depth_noise = pre.stats.far_depth_noise;
  keyframe->focal = frame.K(0, 0);
  result.timings.features_ms = MsSince(t);
  return keyframe;
}

void Tracker::Initialise(std::shared_ptr<Keyframe> keyframe, const PreprocessedFrame& pre,
                         FrameResult& result) {
  if (pre.num_points == 0 || keyframe->features.size() < config_.tracking.min_inliers) {
    result.state = TrackingState::kWaiting;
    result.note = pre.num_points == 0 ? "no target depth" : "too few features";
    return;
  }
  // The SRF: identity rotation, origin at the target's centroid. The anchor is the graph's
  // gauge: fixed for every module.
  keyframe->T_cam_srf = SE3(Eigen::Quaterniond::Identity(), pre.centroid_cam);
  keyframe->fixed = true;
  const OrientedCloud cloud = KeyframeCloud(pre, config_.pool);
  keyframe->p_cam = cloud.p_cam;
  keyframe->n_cam = cloud.n_cam;
  graph_.AddFrame(keyframe->frame_index, keyframe->T_cam_srf);
  graph_.SetFixed(keyframe->frame_index, true);
  pool_.Insert(keyframe);
  previous_ = keyframe;
  previous_in_pool_ = true;
  previous_index_ = keyframe->frame_index;
  result.state = TrackingState::kInitialised;
  result.has_pose = true;
  result.T_cam_srf = keyframe->T_cam_srf;
  result.keyframe = true;
}

bool Tracker::TrackWithFeatures(const Keyframe& current, const PreprocessedFrame& pre,
                                const Eigen::Matrix3d& K, const SE3& T_pred, bool lost_before,
                                FrameResult& result) {
  const std::vector<RefMatch> matched =
      MatchReferences(References(T_pred), current, result.timings);
  result.references = static_cast<int>(matched.size());
  result.state = lost_before ? TrackingState::kRelocalised : TrackingState::kTracking;
  if (Localise(matched, pre, K, current.frame_index, T_pred, velocity_.has_value() && !lost_before,
               config_.tracking.min_inliers, result)) {
    return true;
  }
  // Re-localisation against the whole pool, without the prediction.
  std::vector<Reference> everything;
  for (const auto& kf : pool_.keyframes()) everything.push_back({kf, true});
  const std::vector<RefMatch> all = MatchReferences(everything, current, result.timings);
  const std::string why = result.note;
  const bool ok = Localise(all, pre, K, current.frame_index, T_pred, false,
                           config_.tracking.relocalize_min_inliers, result);
  result.state = TrackingState::kRelocalised;
  result.note = ok ? "relocalised after: " + why : why;
  return ok;
}

void Tracker::MarkLost(int frame, const SE3& T_pred, FrameResult& result) {
  // Nothing is learnt from a lost frame: its variable and edges leave the graph.
  graph_.RemoveFrame(frame);
  result.state = TrackingState::kLost;
  result.has_pose = true;
  result.T_cam_srf = T_pred;
}

void Tracker::Accept(std::shared_ptr<Keyframe> keyframe, const PreprocessedFrame& pre,
                     FrameResult& result) {
  const int frame = keyframe->frame_index;
  velocity_ = frame - previous_index_ == 1
                  ? std::optional<SE3>(result.T_cam_srf * previous_->T_cam_srf.Inverse())
                  : std::nullopt;
  keyframe->T_cam_srf = result.T_cam_srf;
  graph_.RemoveEdges(frame);
  const bool insert = pool_.ShouldInsert(result.T_cam_srf);
  if (insert) {
    const OrientedCloud cloud = KeyframeCloud(pre, config_.pool);
    keyframe->p_cam = cloud.p_cam;
    keyframe->n_cam = cloud.n_cam;
    // The new keyframe's edges to the keyframes it was solved against stay in the graph.
    if (config_.graph.KeepsMemoryEdges()) {
      for (const WindowEdge& e : accepted_.edges) {
        if (e.in_pool && graph_.HasFrame(e.ref_frame)) {
          graph_.AddEdge(e.ref_frame, frame, e.inliers, e.plane);
          keyframe_pairs_.insert({e.ref_frame, frame});
        }
      }
    }
    const int evicted = pool_.Insert(keyframe);
    if (evicted >= 0) {
      graph_.RemoveFrame(evicted);
      for (auto it = keyframe_pairs_.begin(); it != keyframe_pairs_.end();) {
        it = (it->first == evicted || it->second == evicted) ? keyframe_pairs_.erase(it)
                                                             : std::next(it);
      }
    }
    result.keyframe = true;
  }
  // The previous frame stays in the graph only as a keyframe.
  if (!previous_in_pool_ && previous_->frame_index != frame) {
    graph_.RemoveFrame(previous_->frame_index);
  }
  accepted_ = {};
  previous_ = std::move(keyframe);
  previous_in_pool_ = insert;
  previous_index_ = frame;
}

FrameResult Tracker::Track(const RgbdFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  if (previous_ && frame.index <= previous_index_) {
    throw std::invalid_argument("Tracker::Track: frame " + std::to_string(frame.index) +
                                " after frame " + std::to_string(previous_index_) +
                                " (frames must come in increasing index order)");
  }
  FrameResult result;
  result.frame_index = frame.index;
  auto finish = [&]() {
    result.timings.total_ms = MsSince(start);
    return result;
  };
  auto t = std::chrono::steady_clock::now();
  const PreprocessedFrame pre = Preprocess(frame, config_.preprocess);
  last_target_depth_ = pre.depth;
  last_target_normals_ = pre.normals;
  result.timings.preprocess_ms = MsSince(t);
  std::shared_ptr<Keyframe> keyframe = PrepareFrame(frame, pre, result);
  if (!previous_) {
    Initialise(std::move(keyframe), pre, result);
    return finish();
  }

  SyncPoolFromGraph();
  const SE3 T_pred = Predict(frame.index);
  const bool lost_before = frame.index - previous_index_ > 1;
  graph_.AddFrame(frame.index, T_pred);
  bool ok = false;
  if (pre.num_points == 0 || keyframe->features.size() < 3) {
    result.note = pre.num_points == 0 ? "no target depth" : "too few features";
  } else {
    ok = TrackWithFeatures(*keyframe, pre, frame.K, T_pred, lost_before, result);
  }
  // Features failed (too few of them, or too few inliers even against the whole pool): the
  // dense term alone from the prediction (ICP through a feature-poor view, e.g. a CubeSat face
  // seen head-on, a small dark target, or a blinded camera). After lost frames the prediction
  // is the constant-velocity extrapolation over the gap, and every lost frame tries again, so
  // the track comes back as the view changes (the jump test is then off, as for
  // re-localisation by features).
  if (!ok && pre.num_points > 0 &&
      HoldByDenseTerm(*keyframe, pre, frame.K, T_pred, !lost_before, result)) {
    ok = true;
    result.dense_only = true;
    result.state = lost_before ? TrackingState::kRelocalised : TrackingState::kTracking;
    result.note =
        (lost_before ? "relocalised by the dense term (features: " : "dense only (features: ") +
        result.note + ")";
  }
  if (!ok) {
    MarkLost(frame.index, T_pred, result);
    return finish();
  }
  Accept(std::move(keyframe), pre, result);
  return finish();
}

}  // namespace ncslam
