// One reconstruction round (paper III-B, eq. 5-8, as an explicit-grid factor graph): the field
// freshly fused from the keyframes held, then the field and the round's free keyframe poses
// refined jointly by the sparse backend (CGNR), in `passes` passes (each fuses again with the
// poses the last one refined), over
//   SdfSurfaceFactor   observed points on the zero level (eq. 6)
//   SdfDistanceFactor  samples along the rays inside the band, with distance labels (eq. 7)
//   PhotometricFactor  the observed colour against the field's appearance, per-keyframe
//                      exposure (eq. 8)
//   FieldPriorFactor   each vertex held near its fused value (by its fusion weight): without
//                      it the joint problem drifts
//   FieldCurvatureFactor  second differences of the SDF along each axis (smoothness)
// The round's graph is its own FactorGraph with copies of the poses: rebuilt every round (so
// points re-associate with cells), and the tracker's graph is never locked for the solve.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/recon/recon_config.h"
#include "ncslam/recon/sparse_keyframe_image.h"
#include "ncslam/recon/voxel_field.h"

namespace ncslam::recon {

struct RoundKeyframe {
  std::shared_ptr<const SparseKeyframeImage> image;
  SE3 T_cam_srf;
  bool free = false;  // refined by this round (else a constant)
};

struct RoundStats {
  int round = 0;
  int keyframes = 0;
  int free_keyframes = 0;
  size_t vertices = 0;       // in the fused field
  size_t free_vertices = 0;  // in the solve
  size_t residuals = 0;      // residual blocks in the solve
  int samples = 0;           // observed pixels sampled (last pass)
  int samples_in_field = 0;  // ... whose cell was observed: they got factors
  size_t field_bytes = 0;
  double fusion_s = 0.0;
  double build_s = 0.0;
  double solve_s = 0.0;
  double coarse_s = 0.0;  // of the three above, the coarse passes' part (recon.coarse_passes)
  double total_s = 0.0;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double max_pose_update_m = 0.0;  // largest move of the target's surface by a keyframe's
                                   // refinement (SurfaceDisplacement)
  std::string termination;
};

struct RoundResult {
  std::shared_ptr<VoxelField> field;  // fused, then refined
  std::map<int, SE3> refined;         // T_cam_srf of the free keyframes after the solve
  double target_radius = 0.0;         // half the observed field's bounding-box diagonal
  RoundStats stats;
};

// Fuses `keyframes` into a field of the given voxel size and refines it (and the free poses).
// With no free keyframe the field alone is refined. With `base` (keyframes fused earlier whose
// images are no longer held, of the same voxel size), the field starts from it: a copy for
// every pass but the last, which takes the base itself over when the caller holds no other
// reference to it (the caller's last use: no copy of the largest object beside it).
RoundResult RunReconstructionRound(const std::vector<RoundKeyframe>& keyframes, double voxel_size,
                                   const ReconConfig& config, int round,
                                   std::shared_ptr<VoxelField> base = nullptr);

// How far a pose change moves the target's surface as that camera sees it: with
// D = T_after^-1 T_before, |t_D| + angle(D) * radius, radius the target's extent about the SRF
// origin. Unlike the camera centre's move, it does not grow with the range (a 0.3 degree change
// at 40 m moves the camera 20 cm but the points of a 3 m target 1 cm).
double SurfaceDisplacement(const SE3& T_cam_srf_before, const SE3& T_cam_srf_after, double radius);

// The voxel size for a target whose fused keyframes span a bounding box of this diagonal
// (ReconConfig: diagonal / voxels_per_diagonal, clamped).
double ChooseVoxelSize(double diagonal, const ReconConfig& config);
// Diagonal of the bounding box of the keyframes' target points in the SRF (metres).
double KeyframeExtent(const std::vector<RoundKeyframe>& keyframes);

}  // namespace ncslam::recon
