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

#include "ncslam/frontends/trfe/trfe_predictor.h"

namespace ncslam {

// The cloud's points taken one per occupied voxel of edge `voxel` (the mean of the points in
// it): the surface seen, whatever its sampling density. Throws std::invalid_argument for an
// empty cloud or a voxel that is not positive.
std::vector<Eigen::Vector3d> AreaUniformPoints(const trfe::CloudMatrix6f& cloud, double voxel);

// The centroid of AreaUniformPoints (same errors).
Eigen::Vector3d AreaUniformCentroid(const trfe::CloudMatrix6f& cloud, double voxel);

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

}  // namespace ncslam
