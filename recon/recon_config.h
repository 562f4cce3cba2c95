// Every parameter of the reconstruction (docs/RECONSTRUCTION.md), part of the tracker's config
// as recon.* (docs/CONFIG.md).
#pragma once

namespace ncslam::recon {

// Evidence a vertex of model.ply needs, by default (ReconConfig::mesh_min_weight, MeshOptions).
inline constexpr double kDefaultMeshMinWeight = 0.05;

struct ReconConfig {
  bool enabled = true;            // build the field and write model.ply (--no-recon: false)
  bool pose_optimisation = true;  // refine keyframe poses with the field (--no-recon-pose-opt)
  // Voxel size, metres; 0 chooses it from the target's size at the first round:
  // h = diagonal of the fused keyframes' bounding box / voxels_per_diagonal, clamped to
  // [min_voxel_size, max_voxel_size].
  double voxel_size = 0.0;
  double voxels_per_diagonal = 160.0;
  double min_voxel_size = 0.005;
  double max_voxel_size = 0.05;
  double truncation_voxels = 2.5;  // half-width of the narrow band, voxels
  int round_keyframes = 4;         // new keyframes that start a round
  int window_keyframes = 8;        // keyframes refined in one round (the newest not yet refined)
  int context_keyframes = 4;       // refined keyframes that join a round as constants
  int passes = 1;  // fuse-and-solve passes per round (later ones fuse with refined poses)
  // Coarse to fine: passes at coarse_factor x the voxel size (and band) before the passes above,
  // over the round's keyframes alone; they refine the free poses first, on a field whose band
  // tolerates larger pose errors, and the fine passes fuse with those poses. 0: none.
  int coarse_passes = 0;
  double coarse_factor = 2.0;
  int iterations = 6;  // Levenberg-Marquardt iterations per pass
  // At most this many over a round's keyframes (fewer per keyframe). 4800 = window_keyframes x
  // samples_per_keyframe: a round that takes more keyframes (the background thread fell
  // behind) keeps the budget, and the memory, of a round of 8.
  int round_samples = 4800;
  int samples_per_keyframe = 600;      // observed pixels per keyframe in a round's factors
  double surface_sigma_voxels = 0.25;  // SdfSurface / SdfDistance noise, voxels
  double huber_width = 2.0;            // on the whitened residuals (sigmas)
  double photometric_sigma = 0.05;     // colour units ([0, 1] RGB)
  double prior_sigma_voxels = 0.25;    // stabilisation towards the fused field, voxels, at weight 1
  double curvature_sigma_voxels = 0.5;  // second differences of the SDF, voxels
  // Prior of a refined keyframe on its tracked pose, voxels (rotation: the same at the target's
  // radius); 0: none.
  double pose_prior_sigma_voxels = 0.25;
  double max_pose_update_voxels = 2.0;  // a refinement that moves the target's surface (as the
                                        // keyframe sees it) more is not written back
  bool distance_terms = true;           // SdfDistanceFactor along the rays
  bool photometric_terms = true;        // PhotometricFactor
  bool curvature_terms = true;          // FieldCurvatureFactor
  int image_stride = 0;                 // kept keyframe pixels: 0 chooses about h / 2 per pixel
  // Evidence a vertex of model.ply needs (keyframes x squared incidence cosine, field_mesher.h):
  // lower keeps surfaces seen by few keyframes or at grazing angles, higher only well-seen ones.
  double mesh_min_weight = kDefaultMeshMinWeight;
  // Bounded memory: after a round, the images of keyframes beyond the newest held_images are
  // fused into the model's base field (with their current poses) and dropped; the last round
  // starts from that field. 0: every image is kept to the end (memory grows with the keyframes).
  // 12 = window_keyframes + context_keyframes: what one round can use.
  int held_images = 12;
  // Rounds in a background thread while tracking goes on (which keyframes a round takes then
  // depends on the machine's speed); false: each round runs in the tracking thread when it is
  // due, which blocks tracking but gives the same result on every run.
  bool background = true;
};

}  // namespace ncslam::recon
