// The reconstruction module (paper III-B, docs/RECONSTRUCTION.md): it receives the tracker's
// keyframes, keeps their images, and in rounds (a background thread, at low priority, so that
// tracking keeps its rate) fuses them into the field with the keyframe graph's current poses
// (tsdf_fusion.h) and refines field and poses jointly (reconstruction_round.h). The keyframes a
// round refines are written back to the keyframe graph and held fixed from then on (xi_nerf):
// the tracker uses the refined poses at its next frame. Finish() runs the last round (see
// Memory below); Mesh() is the field's zero level (field_mesher.h) in the SRF.
//
// Memory: after each round the images beyond the newest recon.held_images are fused into a base
// field with their current poses and dropped; the last round fuses all but the newest
// recon.window_keyframes into it too, starts from that field and refines it over those, so that
// every round, the last one included, has the same budget. Images of keyframes that left the
// keyframe graph (evicted from the memory pool) are dropped at the next round. What is held is
// then bounded by held_images and the target's size, not by the sequence's length or the pool's
// size.
#pragma once

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ncslam/core/factor_graph.h"
#include "ncslam/io/mesh.h"
#include "ncslam/recon/keyframe_image.h"
#include "ncslam/recon/recon_config.h"
#include "ncslam/recon/reconstruction_round.h"
#include "ncslam/recon/sparse_keyframe_image.h"
#include "ncslam/recon/voxel_field.h"

namespace ncslam::recon {

struct ReconSummary {
  double voxel_size = 0.0;  // metres (0: no round ran)
  double truncation = 0.0;
  std::vector<RoundStats> rounds;
  int refined_keyframes = 0;    // written back to the keyframe graph and fixed
  int rejected_updates = 0;     // keyframe updates beyond max_pose_update_voxels, not written
  size_t peak_field_bytes = 0;  // largest field held
  size_t peak_image_bytes = 0;  // largest set of keyframe images held
  int retired_images = 0;       // fused into the base field and dropped (recon.held_images)
  size_t peak_base_field_bytes = 0;
  std::string note;  // why there is no model, when there is none
};

class Reconstructor {
 public:
  // `graph` is the tracker's keyframe graph (PoseKey(frame) = T_cam_srf); it must outlive this.
  // `release_memory`, when given, runs after every round and before the last one: the
  // application's way to hand the memory a round freed back to the system (a round's solve is
  // the largest transient allocation of a run, and the background thread's allocator arena
  // would otherwise keep it beside the last round's, which runs in the caller's thread).
  // Throws std::invalid_argument for an invalid config.
  Reconstructor(const ReconConfig& config, FactorGraph& graph,
                std::function<void()> release_memory = {});
  ~Reconstructor();  // stops the background thread (the round in progress finishes first)
  Reconstructor(const Reconstructor&) = delete;
  Reconstructor& operator=(const Reconstructor&) = delete;

  // A new keyframe (its pose is in the graph under PoseKey(image.frame)). Thread-safe, cheap
  // (with config.background false it runs the round that comes due, and returns after it).
  // Throws std::invalid_argument for an invalid image.
  void AddKeyframe(std::shared_ptr<const KeyframeImage> image);
  // Stops the background rounds and runs the last one: every keyframe still in the graph is in
  // the model, the newest recon.window_keyframes refined with it (the others through the base).
  // Safe to call twice (the second call does nothing).
  void Finish();
  // The mesh of the last round's field, SRF, metres (empty before any round).
  io::Mesh Mesh() const;
  ReconSummary Summary() const;

 private:
  void Worker();
  // One round over the keyframes held now; `last` refines every unrefined keyframe.
  void RunRound(bool last);
  // Fuses the images beyond the newest `keep` into base_ and drops them (keep <= 0: none).
  void RetireImages(double voxel_size, int keep);

  ReconConfig config_;
  FactorGraph& graph_;
  std::function<void()> release_memory_;
  mutable std::mutex mutex_;  // images_, pending_, stop_, summary_, field_
  std::condition_variable wake_;
  std::map<int, std::shared_ptr<const SparseKeyframeImage>> images_;  // held, by frame
  std::vector<int> refined_;  // frames refined by a round (fixed in the graph)
  int pending_ = 0;           // keyframes added since the last round started
  bool stop_ = false;
  bool finished_ = false;
  ReconSummary summary_;
  std::shared_ptr<const VoxelField> field_;
  std::mutex round_mutex_;            // one round at a time
  std::shared_ptr<VoxelField> base_;  // fused retired images (only rounds touch it)
  std::thread worker_;
};

// Throws std::invalid_argument naming the first recon.* parameter out of its range.
void ValidateReconConfig(const ReconConfig& config);

}  // namespace ncslam::recon
