// The ESA Kelvins pose estimation challenge score (KPEC), paper eq. 17-19, per frame:
//   E_T = ||t - t_gt|| / ||t_gt||            (eq. 17; t = translation of T_cam_obj)
//   E_R = 2 acos(|<q, q_gt>|)                 (eq. 18; radians, q and -q score the same)
//   E_P = mean over frames of (E_R + E_T)     (eq. 19)
// under one of two alignments of the estimate's frame to the true object frame (docs/METRICS.md):
//   first-frame: the estimate is in its own frame (e.g. the SRF); the constant offset
//     T_srf_obj = T_cam_srf(f0)^-1 * T_cam_obj_gt(f0) is fixed at the first ground-truth frame
//     f0 that has an estimate, and frame k is scored as T_cam_srf(k) * T_srf_obj vs ground truth.
//   trf: the estimate is in the target reference frame and is scored directly, taking per frame
//     the symmetry candidate S of the true model (gt' = T_cam_obj_gt * S) with the least E_R.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/io/pose_io.h"

namespace ncslam::eval {

enum class Alignment { kFirstFrame, kTrf };

// "first-frame" / "trf", the names used on the command line and in reports.
std::string AlignmentName(Alignment alignment);
// Throws std::invalid_argument for any other name.
Alignment ParseAlignment(const std::string& name);

struct KpecOptions {
  Alignment alignment = Alignment::kFirstFrame;
  // Symmetry candidates T_obj_objsym of the true model, used by kTrf only; identity is always
  // tried (added if absent).
  std::vector<SE3> symmetries = {SE3::Identity()};
};

struct FrameScore {
  int frame = 0;
  double e_t = 0.0;  // relative translation error, eq. 17
  double e_r = 0.0;  // rotation error in radians, eq. 18
  // The candidate that gave e_r (kTrf): 0 is identity, k > 0 the k-th non-identity entry of
  // KpecOptions::symmetries (the order of model/symmetries.txt). Always 0 for kFirstFrame.
  int symmetry = 0;
};

struct KpecResult {
  Alignment alignment = Alignment::kFirstFrame;
  std::vector<FrameScore> frames;   // the scored frames, by frame index
  std::vector<int> missing_frames;  // ground-truth frames without an estimate
  int num_ignored_estimates = 0;    // estimates of frames without ground truth
  int reference_frame = -1;         // f0 of the first-frame alignment; -1 for kTrf
  // The estimate's frame relative to the true object frame: T_srf_obj for kFirstFrame,
  // identity for kTrf. The estimated mesh is brought to the true frame with its inverse.
  SE3 T_est_obj;
  double e_t = 0.0;  // mean E_T over scored frames
  double e_r = 0.0;  // mean E_R, radians
  double e_p = 0.0;  // eq. 19: mean of (E_R + E_T)
};

// Eq. 17. Throws std::invalid_argument when t_gt is zero (the score is undefined).
double TranslationError(const Eigen::Vector3d& t, const Eigen::Vector3d& t_gt);
// Eq. 18, computed as 2 atan2(|v|, |w|) of q_gt^-1 q, which is exact near 0 where acos is not.
double RotationError(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_gt);

// Scores estimates T_cam_est (est = SRF or TRF) against ground truth T_cam_obj_gt, frame by frame.
// Throws std::runtime_error when there is no ground truth, no ground-truth frame has an estimate,
// or a ground-truth translation is zero.
KpecResult ScoreKpec(const io::PoseMap& T_cam_obj_gt, const io::PoseMap& T_cam_est,
                     const KpecOptions& options);

}  // namespace ncslam::eval
