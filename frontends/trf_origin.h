// The TRF origin (the target's surface centroid, docs/ARCHITECTURE.md section 5) estimated from
// the part of the target that was seen. The centroid of a partial view is pulled towards the
// side seen; where the predicted category is symmetric the origin is a fixed point of its
// symmetries, and along every body axis that a symmetry reverses the origin lies midway
// between the surface's extremes, which a view from one side already measures (both ends of a
// CubeSat's long axis are seen long before its far face is).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "ncslam/frontends/trfe/area_uniform_points.h"
#include "ncslam/frontends/trfe/trfe_predictor.h"

namespace ncslam {

// For each body axis (X, Y, Z): whether the category's symmetries average it to zero (some
// accepted answer reverses it or turns it onto another axis), so that a symmetric target's
// origin is centred along it. nosym: none; twofold and square: all three; axial: Y and Z.
std::array<bool, 3> CentredAxes(int category);

// The centroid of `points` (SRF), except along the body axes (columns of R_srf_trf) marked
// `centred`, where it is the midpoint between the 0.5% and 99.5% quantiles of the points'
// coordinates (the quantiles, not the extremes, so that a few stray returns do not move it).
// Throws std::invalid_argument for no points.
Eigen::Vector3d SymmetricOrigin(const std::vector<Eigen::Vector3d>& points,
                                const Eigen::Matrix3d& R_srf_trf,
                                const std::array<bool, 3>& centred);

// The same with the origin along the axes not centred taken from `uncentred` (SRF; e.g. the
// learned origin of trfe_origin_regressor.h) instead of the points' centroid.
Eigen::Vector3d SymmetricOrigin(const std::vector<Eigen::Vector3d>& points,
                                const Eigen::Matrix3d& R_srf_trf,
                                const std::array<bool, 3>& centred,
                                const Eigen::Vector3d& uncentred);

}  // namespace ncslam
