#include "ncslam/frontends/memory_pool.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ncslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The camera centre in the SRF.
Eigen::Vector3d CameraCentre(const SE3& T_cam_srf) { return T_cam_srf.Inverse().translation(); }

}  // namespace

OrientedCloud KeyframeCloud(const PreprocessedFrame& pre, const MemoryPoolConfig& pool) {
  int stride = pool.cloud_stride;
  while (stride > 1 &&
         pre.stats.with_normal < static_cast<double>(pool.min_cloud_points) * stride * stride) {
    --stride;
  }
  return ExtractCloud(pre, stride);
}

MemoryPool::MemoryPool(const MemoryPoolConfig& config) : config_(config) {
  if (config.max_keyframes < 2) throw std::invalid_argument("memory pool: max_keyframes >= 2");
  if (config.cloud_stride < 1) throw std::invalid_argument("memory pool: cloud_stride >= 1");
}

bool MemoryPool::ShouldInsert(const SE3& T_cam_srf) const {
  if (keyframes_.empty()) return true;
  const SE3& T_last = last_->T_cam_srf;
  if (RotationGeodesicDistance(T_cam_srf.rotation(), T_last.rotation()) >
      config_.keyframe_rotation_deg * kDeg) {
    return true;
  }
  const double range = std::max(T_cam_srf.translation().norm(), 1e-6);
  const double moved = (CameraCentre(T_cam_srf) - CameraCentre(T_last)).norm();
  return moved > config_.keyframe_displacement_ratio * range;
}

int MemoryPool::Insert(std::shared_ptr<Keyframe> keyframe) {
  if (!keyframe) throw std::invalid_argument("memory pool: null keyframe");
  keyframes_.push_back(keyframe);
  last_ = keyframe;
  if (static_cast<int>(keyframes_.size()) <= config_.max_keyframes) return -1;
  // Evict the non-anchor, non-last keyframe nearest in rotation to any other keyframe.
  size_t victim = 0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t a = 1; a + 1 < keyframes_.size(); ++a) {
    for (size_t b = 0; b < keyframes_.size(); ++b) {
      if (a == b) continue;
      const double d = RotationGeodesicDistance(keyframes_[a]->T_cam_srf.rotation(),
                                                keyframes_[b]->T_cam_srf.rotation());
      if (d < best) {
        best = d;
        victim = a;
      }
    }
  }
  const int evicted = keyframes_[victim]->frame_index;
  keyframes_.erase(keyframes_.begin() + static_cast<long>(victim));
  return evicted;
}

double MemoryPool::VisibleFraction(const Keyframe& keyframe, const SE3& T_cam_srf) const {
  if (keyframe.p_cam.empty()) return 0.0;
  // Points of the keyframe, moved into the new camera: T_new_kf = T_new_srf * T_kf_srf^-1.
  const SE3 T_new_kf = T_cam_srf * keyframe.T_cam_srf.Inverse();
  int facing = 0;
  for (size_t i = 0; i < keyframe.p_cam.size(); ++i) {
    const Eigen::Vector3d p_new = T_new_kf * keyframe.p_cam[i];
    const Eigen::Vector3d n_new = T_new_kf.rotation() * keyframe.n_cam[i];
    const double dist = p_new.norm();
    if (dist <= 0.0 || p_new.z() <= 0.0) continue;
    if (n_new.dot(-p_new) / dist > config_.visibility_cos) ++facing;
  }
  return static_cast<double>(facing) / static_cast<double>(keyframe.p_cam.size());
}

std::vector<std::shared_ptr<Keyframe>> MemoryPool::Select(const SE3& T_cam_srf, int k) const {
  std::vector<std::pair<double, std::shared_ptr<Keyframe>>> candidates;
  for (const auto& kf : keyframes_) {
    if (VisibleFraction(*kf, T_cam_srf) < config_.min_visible_fraction) continue;
    candidates.emplace_back(
        RotationGeodesicDistance(kf->T_cam_srf.rotation(), T_cam_srf.rotation()), kf);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::shared_ptr<Keyframe>> selected;
  for (const auto& [distance, kf] : candidates) {
    if (static_cast<int>(selected.size()) >= k) break;
    selected.push_back(kf);
  }
  return selected;
}

}  // namespace ncslam
