// A cloud's points taken one per occupied voxel: the surface seen, whatever its sampling density
// (parts seen by many keyframes or from near are denser in a merged keyframe cloud). Used for
// the TRF origin (trf_origin.h) and for the learned origin's reference point
// (trfe_origin_regressor.h).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ncslam/frontends/trfe/pca_frame.h"

namespace ncslam {

// The mean of the points in each occupied voxel of edge `voxel`. Throws std::invalid_argument
// for an empty cloud or a voxel that is not positive.
std::vector<Eigen::Vector3d> AreaUniformPoints(const trfe::CloudMatrix6f& cloud, double voxel);

// The centroid of AreaUniformPoints (same errors).
Eigen::Vector3d AreaUniformCentroid(const trfe::CloudMatrix6f& cloud, double voxel);

}  // namespace ncslam
