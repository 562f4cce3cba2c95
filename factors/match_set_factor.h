// All 3D matches between two frames in one factor: the point-to-point (eq. 2) and normal-angle
// (eq. 3) residuals of every match, each under its own Huber kernel, so that the total (eq. 4)
//
//   E = sum_m  rho(|T_j T_i^-1 p_i - p_j|^2) + rho(|r_angle(R_j R_i^-1 n_i, n_j)|^2)
//
// is the same as with one PointToPointFactor and one NormalAngleFactor per match (see those
// headers for the residuals, frames and units) -- or, with MatchSetOptions::point_to_plane, as
// with one PointToPlaneFactor per match, E = sum_m rho((n_j . (T_j T_i^-1 p_i - p_j))^2) --, but as
// one small Ceres residual block per pair of frames. Why: a window of 11 frames with 150 matches
// per pair is 16,500 per-match residual blocks, and Ceres' per-block overhead and its sparse J^T J
// on thousands of rows exceed the 10 ms budget of a 30 Hz tracker (bench/backend_bench.cc measures
// both forms).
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
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "ncslam/core/factor.h"
#include "ncslam/core/se3.h"
#include "ncslam/factors/point_match.h"

namespace ncslam {

struct MatchSetOptions {
  double huber_width = 0.01;  // metres, for both terms (both are in metres, see eq. 3)
  bool use_normals = true;    // false: point-to-point only
  // Weight w of the normal-angle term: its residual is w * r_angle before the kernel. The
  // paper's lambda scaling makes the term a range times an angle, so normal noise of a few
  // degrees at 10 m weighs metres against the centimetres of the point term; w < 1 keeps it a
  // regulariser (docs/CONFIG.md, graph.normal_weight).
  double normal_weight = 1.0;
  // The dense geometric form instead: one point-to-plane residual n_j . (T_ji p_i - p_j) per
  // match (PointToPlaneFactor), no point-to-point and no normal-angle term; n_i is unused.
  // For ICP associations (frontends/dense_association.h), which are not point identities.
  bool point_to_plane = false;
};

class MatchSetFactor : public Factor {
 public:
  // Throws std::invalid_argument for no matches, non-finite values, zero normals (when used) or
  // a non-positive Huber width.
  MatchSetFactor(Key pose_i, Key pose_j, std::vector<PointMatch> matches,
                 const MatchSetOptions& options);

  // 0.5 * E at the given poses, without Ceres (the value Ceres reports as the cost).
  double Cost(const SE3& T_i, const SE3& T_j) const;

  std::string TypeName() const override { return "MatchSet"; }
  int ResidualSize() const override;
  std::unique_ptr<ceres::CostFunction> CreateCost() const override;

  const std::vector<PointMatch>& matches() const { return *matches_; }
  const MatchSetOptions& options() const { return options_; }

 private:
  std::shared_ptr<const std::vector<PointMatch>> matches_;  // shared with the Ceres costs
  MatchSetOptions options_;
};

}  // namespace ncslam
