// Closed-form least-squares rigid transform between matched 3D points (Umeyama 1991 without
// scale, i.e. Kabsch; docs/ARCHITECTURE.md 1.1 "the closed-form least-squares (Umeyama/Kabsch)
// solution"):
//
//   T_j_i = argmin_T sum_m |T p_i,m - p_j,m|^2,   T in SE(3) (det R = +1, never a reflection).
#pragma once

#include <optional>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/factors/point_match.h"

namespace ncslam {

// Fits T_j_i to the matches listed in `indices`.
// Returns std::nullopt for fewer than 3 matches or a degenerate configuration (the points of
// frame i collinear or coincident within `min_spread` metres: the rotation about their line is
// then not determined).
std::optional<SE3> FitRigidTransform(const std::vector<PointMatch>& matches,
                                     const std::vector<int>& indices, double min_spread = 1e-6);

// All matches.
std::optional<SE3> FitRigidTransform(const std::vector<PointMatch>& matches,
                                     double min_spread = 1e-6);

}  // namespace ncslam
