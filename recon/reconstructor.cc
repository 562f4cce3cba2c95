#include "ncslam/recon/reconstructor.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ncslam/core/key.h"
#include "ncslam/recon/field_mesher.h"
#include "ncslam/recon/tsdf_fusion.h"

namespace ncslam::recon {
namespace {

void Require(bool ok, const std::string& name, const std::string& rule) {
  if (!ok) throw std::invalid_argument("config: recon." + name + " must be " + rule);
}

bool Finite(double x) { return std::isfinite(x); }

// The worker runs at the lowest priority: on a machine with few cores the tracker keeps its
// rate and the rounds take the time left over (Linux: nice applies per thread).
void LowerThisThreadsPriority() {
#ifdef __linux__
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
#endif
}

}  // namespace

void ValidateReconConfig(const ReconConfig& c) {
  Require(Finite(c.voxel_size) && c.voxel_size >= 0.0 && c.voxel_size <= 10.0, "voxel_size",
          "in [0, 10] metres (0: chosen from the target's size)");
  Require(
      Finite(c.voxels_per_diagonal) && c.voxels_per_diagonal >= 8 && c.voxels_per_diagonal <= 4096,
      "voxels_per_diagonal", "in [8, 4096]");
  Require(Finite(c.min_voxel_size) && c.min_voxel_size > 0.0 && Finite(c.max_voxel_size) &&
              c.max_voxel_size >= c.min_voxel_size && c.max_voxel_size <= 10.0,
          "min_voxel_size/max_voxel_size", "0 < min_voxel_size <= max_voxel_size <= 10");
  Require(Finite(c.truncation_voxels) && c.truncation_voxels >= 1.5 && c.truncation_voxels <= 50,
          "truncation_voxels", "in [1.5, 50]");
  Require(c.round_keyframes >= 1 && c.round_keyframes <= 1000, "round_keyframes", "in [1, 1000]");
  Require(c.window_keyframes >= 1 && c.window_keyframes <= 1000, "window_keyframes",
          "in [1, 1000]");
  Require(c.context_keyframes >= 0 && c.context_keyframes <= 1000, "context_keyframes",
          "in [0, 1000]");
  Require(c.iterations >= 0 && c.iterations <= 1000, "iterations", "in [0, 1000]");
  Require(c.passes >= 1 && c.passes <= 100, "passes", "in [1, 100]");
  Require(c.coarse_passes >= 0 && c.coarse_passes <= 100, "coarse_passes", "in [0, 100]");
  Require(Finite(c.coarse_factor) && c.coarse_factor >= 1.0 && c.coarse_factor <= 16.0,
          "coarse_factor", "in [1, 16]");
  Require(c.round_samples >= 0 && c.round_samples <= 10000000, "round_samples", "in [0, 1e7]");
  Require(c.samples_per_keyframe >= 0 && c.samples_per_keyframe <= 1000000, "samples_per_keyframe",
          "in [0, 1e6]");
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"surface_sigma_voxels", c.surface_sigma_voxels},
        {"huber_width", c.huber_width},
        {"photometric_sigma", c.photometric_sigma},
        {"prior_sigma_voxels", c.prior_sigma_voxels},
        {"curvature_sigma_voxels", c.curvature_sigma_voxels},
        {"max_pose_update_voxels", c.max_pose_update_voxels}}) {
    Require(Finite(v) && v > 0.0 && v <= 1000.0, name, "in (0, 1000]");
  }
  Require(std::isfinite(c.pose_prior_sigma_voxels) && c.pose_prior_sigma_voxels >= 0.0,
          "pose_prior_sigma_voxels", "finite and >= 0");
  Require(Finite(c.mesh_min_weight) && c.mesh_min_weight >= 0.0 && c.mesh_min_weight <= 1000.0,
          "mesh_min_weight", "in [0, 1000]");
  Require(c.image_stride >= 0 && c.image_stride <= 64, "image_stride", "in [0, 64]");
  Require(c.held_images >= 0 && c.held_images <= 100000, "held_images", "in [0, 100000]");
}

Reconstructor::Reconstructor(const ReconConfig& config, FactorGraph& graph,
                             std::function<void()> release_memory)
    : config_(config), graph_(graph), release_memory_(std::move(release_memory)) {
  ValidateReconConfig(config_);
  if (config_.background) worker_ = std::thread([this] { Worker(); });
}

Reconstructor::~Reconstructor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void Reconstructor::AddKeyframe(std::shared_ptr<const KeyframeImage> image) {
  if (!image) throw std::invalid_argument("Reconstructor::AddKeyframe: null image");
  // Held without its empty pixels (sparse_keyframe_image.h); validates the image.
  auto held = std::make_shared<const SparseKeyframeImage>(*image);
  image.reset();
  bool run_now = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    images_[held->frame()] = std::move(held);
    ++pending_;
    // Without the background thread the round runs here, in the caller's thread, when it is
    // due: the same rounds at the same keyframes on every run (deterministic, slower).
    if (!config_.background && !finished_ && pending_ >= config_.round_keyframes) {
      pending_ = 0;
      run_now = true;
    }
  }
  if (run_now) {
    RunRound(/*last=*/false);
  } else {
    wake_.notify_all();
  }
}

void Reconstructor::Worker() {
  LowerThisThreadsPriority();
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stop_ || pending_ >= config_.round_keyframes; });
    if (stop_) return;
    pending_ = 0;
    lock.unlock();
    RunRound(/*last=*/false);
    lock.lock();
  }
}

void Reconstructor::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
    finished_ = true;
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (release_memory_) release_memory_();
  RunRound(/*last=*/true);
}

void Reconstructor::RunRound(bool last) {
  std::lock_guard<std::mutex> round_lock(round_mutex_);
  // The keyframes still in the graph, with their current poses; the others left the pool.
  std::vector<RoundKeyframe> keyframes;
  std::vector<int> refined;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = images_.begin(); it != images_.end();) {
      if (!graph_.HasVariable(PoseKey(it->first))) {
        it = images_.erase(it);
        continue;
      }
      ++it;
    }
    size_t bytes = 0;
    for (const auto& [frame, image] : images_) bytes += image->MemoryBytes();
    summary_.peak_image_bytes = std::max(summary_.peak_image_bytes, bytes);
    refined = refined_;
    for (const auto& [frame, image] : images_) {
      RoundKeyframe k;
      k.image = image;
      try {
        k.T_cam_srf = graph_.PoseValue(PoseKey(frame));
      } catch (const std::invalid_argument&) {
        continue;  // removed between the two calls
      }
      keyframes.push_back(k);
    }
  }
  if (keyframes.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (summary_.rounds.empty()) summary_.note = "no keyframe reached the reconstruction";
    return;
  }
  if (last) {
    // The last round rebuilds the field from the base and every image held: the previous
    // round's field would only sit beside it until it is replaced.
    std::lock_guard<std::mutex> lock(mutex_);
    field_.reset();
  }

  // Free: the newest keyframes not refined yet (every one in the last round), never the anchor
  // or a keyframe the graph holds fixed; context: the newest others, as constants.
  const auto can_move = [&](int frame) {
    return config_.pose_optimisation &&
           std::find(refined.begin(), refined.end(), frame) == refined.end() &&
           !graph_.IsFixed(PoseKey(frame));
  };
  std::vector<RoundKeyframe> round;
  if (last) {
    // The last round builds the model from every keyframe held. Its poses stay: the outputs
    // that use them are written already, so refining them now would change nothing a user
    // sees, and the field alone is refined.
    round = keyframes;
  } else {
    int free = 0, context = 0;
    for (auto it = keyframes.rbegin(); it != keyframes.rend(); ++it) {
      const bool movable = can_move(it->image->frame());
      if (movable && free < config_.window_keyframes) {
        it->free = true;
        ++free;
        round.push_back(*it);
      } else if (!movable && context < config_.context_keyframes) {
        ++context;
        round.push_back(*it);
      }
    }
    std::reverse(round.begin(), round.end());
  }

  double voxel_size = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (summary_.voxel_size <= 0.0) {
      summary_.voxel_size = config_.voxel_size > 0.0
                                ? config_.voxel_size
                                : ChooseVoxelSize(KeyframeExtent(keyframes), config_);
      summary_.truncation = config_.truncation_voxels * summary_.voxel_size;
    }
    voxel_size = summary_.voxel_size;
  }
  if (last && static_cast<int>(round.size()) > config_.window_keyframes) {
    // The last round keeps to the budget of the others (its solve is the largest allocation
    // of a run): it refines the newest window_keyframes images on top of the base field, into
    // which the older ones are fused first. The run's peak memory is then the same at 300
    // frames as at 3000.
    RetireImages(voxel_size, config_.window_keyframes);
    std::lock_guard<std::mutex> lock(mutex_);
    round.erase(std::remove_if(
                    round.begin(), round.end(),
                    [&](const RoundKeyframe& k) { return images_.count(k.image->frame()) == 0; }),
                round.end());
  }
  int round_number = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    round_number = static_cast<int>(summary_.rounds.size()) + 1;
  }
  // The last round takes the base field over (nothing needs it after): no copy beside it.
  RoundResult result = RunReconstructionRound(round, voxel_size, config_, round_number,
                                              last ? std::move(base_) : nullptr);

  // Write the refined poses back and fix them (xi_nerf), unless a keyframe moved further than
  // the field can justify (then the round's estimate is not trusted for it).
  int written = 0, rejected = 0;
  std::vector<int> written_frames;
  for (const auto& [frame, T] : result.refined) {
    try {
      const SE3 before = graph_.PoseValue(PoseKey(frame));
      const double moved = SurfaceDisplacement(before, T, result.target_radius);
      if (moved > config_.max_pose_update_voxels * voxel_size) {
        ++rejected;
        continue;
      }
      graph_.SetPoseValue(PoseKey(frame), T);
      graph_.SetFixed(PoseKey(frame), true);
    } catch (const std::invalid_argument&) {
      continue;  // the keyframe left the pool during the round
    }
    written_frames.push_back(frame);
    ++written;
  }
  if (!last) RetireImages(voxel_size, config_.held_images);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    refined_.insert(refined_.end(), written_frames.begin(), written_frames.end());
    summary_.refined_keyframes += written;
    summary_.rejected_updates += rejected;
    summary_.peak_field_bytes = std::max(summary_.peak_field_bytes, result.stats.field_bytes);
    summary_.rounds.push_back(result.stats);
    field_ = result.field;
  }
  if (release_memory_ && !last) release_memory_();
}

void Reconstructor::RetireImages(double voxel_size, int keep) {
  if (keep <= 0) return;
  std::vector<std::shared_ptr<const SparseKeyframeImage>> retired;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    while (static_cast<int>(images_.size()) > keep) {
      retired.push_back(images_.begin()->second);  // the oldest
      images_.erase(images_.begin());
    }
  }
  for (const auto& image : retired) {
    SE3 T_cam_srf;
    try {
      T_cam_srf = graph_.PoseValue(PoseKey(image->frame()));
    } catch (const std::invalid_argument&) {
      continue;  // it left the pool: its pose is gone with it
    }
    if (!base_) {
      base_ = std::make_shared<VoxelField>(voxel_size, config_.truncation_voxels * voxel_size);
    }
    FuseKeyframe(image->Unpack(), T_cam_srf, *base_);
  }
  if (base_) {
    std::lock_guard<std::mutex> lock(mutex_);
    summary_.retired_images += static_cast<int>(retired.size());
    summary_.peak_base_field_bytes = std::max(summary_.peak_base_field_bytes, base_->MemoryBytes());
  }
}

io::Mesh Reconstructor::Mesh() const {
  std::shared_ptr<const VoxelField> field;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    field = field_;
  }
  MeshOptions options;
  options.min_weight = config_.mesh_min_weight;
  return field ? ExtractMesh(*field, options) : io::Mesh();
}

ReconSummary Reconstructor::Summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return summary_;
}

}  // namespace ncslam::recon
