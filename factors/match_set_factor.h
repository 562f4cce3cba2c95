// All 3D matches between two frames in one factor: the point-to-point (eq. 2) and normal-angle
// (eq. 3) residuals of every match, each under its own kernel, so that the total (eq. 4)
//
//   E = sum_m  rho_p(|L (T_j T_i^-1 p_i - p_j)|^2) + rho_n(|w r_angle(R_j R_i^-1 n_i, n_j)|^2)
//
// is the same as with one PointToPointFactor per match under the noise model
// MatchSetOptions::PointNoise() (square-root information L, kernel rho_p) and one
// NormalAngleFactor per match with its residual scaled by the weight w, under the kernel
// rho_n = MatchSetOptions::NormalKernel() (see those headers for the residuals, frames and
// units). With MatchSetOptions::point_to_plane it is the same as one PointToPlaneFactor per
// match, E = sum_m rho_p((n_j . (T_j T_i^-1 p_i - p_j))^2 / sigma_m^2), the point noise projected
// on the normal: sigma_m^2 = n_j^T (L^T L)^-1 n_j (1 for a unit model). By default both kernels
// are Huber(huber_width) on unit models, a width in metres (both terms are in metres, eq. 3).
//
// Why one factor: it is one small Ceres residual block per pair of frames. A window of 11 frames
// with 150 matches per pair is 16,500 per-match residual blocks, and Ceres' per-block overhead
// and its sparse J^T J on thousands of rows exceed the 10 ms budget of a 30 Hz tracker
// (bench/backend_bench.cc measures both forms).
//
// How: each evaluation accumulates the pair's reweighted normal equations over all matches, with
// analytic Jacobians in the 6-dimensional tangent space of the relative pose T_j T_i^-1 (the
// residuals depend on nothing else), H = sum rho' J^T J, g = sum rho' J^T r, and hands Ceres
// their square root: 6 rows R (R^T R = H, mapped to the two poses' blocks) with residuals r_c
// (R^T r_c = g), plus one row that carries the rest of the cost so that |r|^2 = sum rho exactly.
// Ceres therefore sees the same cost, the same gradient and the same Gauss-Newton model (the one
// its Corrector builds for per-block Huber losses) as with per-match factors, from 7 rows
// instead of thousands. The 7 residuals are this square root, not per-match errors (and when
// Ceres asks for residuals without Jacobians, to price a step, the whole cost is in the last
// row); read per-match residuals from PointToPointFactor::Residual / NormalAngleFactor::Residual.
// The noise model is therefore applied per match inside the cost (AppliesNoiseInternally):
// noise() is the per-match point noise, the cost is not whitened again and has no Ceres loss.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"
#include "ncslam/factors/point_match.h"

namespace ncslam {

struct MatchSetOptions {
  // Metres: the Huber width of both terms unless point_noise / normal_kernel replace it (both
  // terms are in metres, see eq. 3).
  double huber_width = 0.01;
  bool use_normals = true;  // false: point-to-point only
  // Weight w of the normal-angle term: its residual is w * r_angle before the kernel. The
  // paper's lambda scaling makes the term a range times an angle, so normal noise of a few
  // degrees at 10 m weighs metres against the centimetres of the point term; w < 1 keeps it a
  // regulariser (docs/CONFIG.md, graph.normal_weight).
  double normal_weight = 1.0;
  // The dense geometric form instead: one point-to-plane residual n_j . (T_ji p_i - p_j) per
  // match (PointToPlaneFactor), no point-to-point and no normal-angle term; n_i is unused.
  // For ICP associations (frontends/dense_association.h), which are not point identities.
  bool point_to_plane = false;
  // Per-match noise of the point term: 3-D on T_ji p_i - p_j (metres, camera j); projected on
  // n_j for point_to_plane. Unset: Unit(3).Robust(Huber(huber_width)).
  std::optional<NoiseModel> point_noise;
  // Kernel of the weighted normal term w * r_angle (metres). Unset: Huber(huber_width).
  std::optional<RobustKernel> normal_kernel;

  NoiseModel PointNoise() const;
  RobustKernel NormalKernel() const;
};

class MatchSetFactor : public Factor {
 public:
  // Throws std::invalid_argument for no matches, non-finite values, zero normals (when used), a
  // non-positive Huber width or normal weight < 0, a point noise that is not 3-D, or a kernel
  // width that is not positive and finite.
  MatchSetFactor(Key pose_i, Key pose_j, std::vector<PointMatch> matches,
                 const MatchSetOptions& options);

  // 0.5 * E at the given poses, without Ceres (the value Ceres reports as the cost).
  double Cost(const SE3& T_i, const SE3& T_j) const;

  std::string TypeName() const override { return "MatchSet"; }
  int ResidualSize() const override;

  const std::vector<PointMatch>& matches() const { return *matches_; }
  const MatchSetOptions& options() const { return options_; }

 protected:
  std::unique_ptr<ceres::CostFunction> CreateResidualCost() const override;
  bool AppliesNoiseInternally() const override { return true; }

 private:
  std::shared_ptr<const std::vector<PointMatch>> matches_;  // shared with the Ceres costs
  // 1 / sigma_m of each match's point-to-plane residual; empty for a unit point noise.
  std::shared_ptr<const std::vector<double>> plane_weights_;
  MatchSetOptions options_;
};

}  // namespace ncslam
