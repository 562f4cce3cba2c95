// The measurement of the match factors (MatchSetFactor, and the point-to-point, normal-angle and
// point-to-plane factors it stands for): one 3D point with its unit normal seen in frame i and
// the same surface point seen in frame j, each in its own camera frame (metres). Frontends
// produce them (feature matches lifted to 3D, dense associations); factors consume them.
#pragma once

#include <Eigen/Core>

namespace ncslam {

struct PointMatch {
  Eigen::Vector3d p_i;  // point in camera i
  Eigen::Vector3d n_i;  // unit normal in camera i
  Eigen::Vector3d p_j;  // point in camera j
  Eigen::Vector3d n_j;  // unit normal in camera j
};

}  // namespace ncslam
