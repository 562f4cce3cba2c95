// Target-reference-frame alignment prior (Han et al., section III-C, TRFE; eq. 14-16).
//
// TRFE-Net predicts the rotation of the target's body frame (TRF) in the scene frame (SRF),
// R_m = R_srf_trf_measured, up to the symmetry of the shape; the translation t_m = t_srf_trf
// is the centroid of the merged keyframe cloud (metres, SRF). The accepted answers are
//
//   R_m * S_k * Rx(theta)     S_k: symmetry rotations R_trf_trfsym, identity first;
//                             theta = 0, or any angle when the shape is axial about body +X
//
// and, like the paper's loss (the minimum over the allowed answers), the residual on
// T = T_srf_trf = (R, t) is taken to the answer nearest (geodesic angle) the current R:
//
//   r = [ t - t_m ; Log(R_near^T R) ]          (6 residuals: metres, then radians; SRF)
//
// Noise model: 6-D on r, by default Diagonal(sigma_t x3, sigma_r x3) with the kernel on the
// whitened residual (TrfAlignmentOptions); any 6-D model through TrfAlignmentOptions::noise.
//
// Nearest theta (axial): with dq = (R_m S_k)^T R = (w, x, y, z), the scalar part of
// Rx(theta)^T dq is cos(theta/2) w + sin(theta/2) x, largest in magnitude at
// theta = 2 atan2(x, w): the twist of dq about X in its swing-twist split dq = twist * swing.
// Then R_near^T R = swing = (n, 0, (w y + x z) / n, (w z - x y) / n), n = |(w, x)|, whose X
// component is zero: residual row 3 is identically 0, the twist about X is left to the other
// factors (the shape cannot tell it). The candidate k is the one with the largest w^2 (+ x^2
// when axial), i.e. the smallest angle.
//
// Ceres cost: AutoDiff. k is chosen from the scalar parts of the jets; it is piecewise constant
// in R, so its derivative is zero away from the boundaries between answers, where the residual
// vector jumps but its norm does not. theta is computed with jets (the closed form above is
// smooth for n > 0), so the Jacobian is the exact derivative of r. Key: one PoseVariable, the
// T_srf_trf of MakeKey(kTrfKey, i).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"

namespace ncslam {

struct TrfAlignmentOptions {
  // Symmetry rotations R_trf_trfsym of the shape (docs/ARCHITECTURE.md section 5), identity first.
  std::vector<Eigen::Quaterniond> symmetries = {Eigen::Quaterniond::Identity()};
  // The shape looks the same under any rotation about its body X axis.
  bool axial = false;
  double sigma_translation = 0.05;             // metres: centroid of a merged, partial cloud
  double sigma_rotation = 0.1;                 // radians (about 6 degrees)
  RobustKernel kernel = RobustKernel::None();  // on the whitened 6-vector (unitless width)
  // A 6-D noise model on r that replaces the three fields above (e.g. a full square-root
  // information from the network's covariance); unset: Noise() builds it from them.
  std::optional<NoiseModel> noise;

  // `noise`, or Diagonal(sigma_translation x3, sigma_rotation x3).Robust(kernel). Throws
  // std::invalid_argument for sigmas that are not positive and finite, a bad kernel width or a
  // model that is not 6-D.
  NoiseModel Noise() const;
};

// The accepted answer nearest a rotation estimate.
struct TrfAnswer {
  int symmetry = 0;              // index into TrfAlignmentOptions::symmetries
  double theta = 0.0;            // about body X, radians in [-pi, pi]; 0 unless axial
  Eigen::Quaterniond q_srf_trf;  // R_m * S_symmetry * Rx(theta)
  double angle = 0.0;            // geodesic distance to the estimate, radians
};

class TrfAlignmentFactor : public Factor {
 public:
  // Throws std::invalid_argument for a zero or non-finite rotation (measured or symmetry), a
  // non-finite centroid, an empty symmetry list or one whose first entry is not the identity,
  // or a noise model that Noise() rejects. The quaternions are normalised.
  TrfAlignmentFactor(Key trf, const Eigen::Quaterniond& q_srf_trf_measured,
                     const Eigen::Vector3d& t_srf_trf_measured,
                     const TrfAlignmentOptions& options = {});

  // The unwhitened residual r above (validates like the constructor).
  static Vector6d Residual(const SE3& T_srf_trf, const Eigen::Quaterniond& q_srf_trf_measured,
                           const Eigen::Vector3d& t_srf_trf_measured,
                           const TrfAlignmentOptions& options);

  // The answer R_near the residual uses at this estimate (for reports: which one was chosen).
  // Throws std::invalid_argument for a zero or non-finite quaternion.
  TrfAnswer NearestAnswer(const Eigen::Quaterniond& q_srf_trf) const;

  std::string TypeName() const override { return "TrfAlignment"; }
  int ResidualSize() const override { return 6; }

  const Eigen::Quaterniond& measured_rotation() const { return q_measured_; }
  const Eigen::Vector3d& measured_translation() const { return t_measured_; }
  const TrfAlignmentOptions& options() const { return options_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;

 private:
  Eigen::Quaterniond q_measured_;
  Eigen::Vector3d t_measured_;
  TrfAlignmentOptions options_;                                     // symmetries normalised
  std::shared_ptr<const std::vector<Eigen::Quaterniond>> answers_;  // R_m * S_k, for the costs
};

}  // namespace ncslam
