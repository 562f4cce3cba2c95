// Per-frame plots a person looks at (the paper's Fig. 16-19): yaw, pitch and roll (Z-Y-X Euler
// angles of R_cam_obj, degrees) of the estimate and of the ground truth against the frame
// index, and the rotation error, written as one PNG.
#pragma once

#include <filesystem>
#include <map>

#include "ncslam/core/se3.h"

namespace ncslam {

// Yaw, pitch, roll in degrees of a rotation R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d EulerZyxDegrees(const Eigen::Quaterniond& q);

// `estimate` already in the ground truth's object frame (e.g. first-frame aligned); `truth` may
// be empty (only the estimate is drawn). Throws std::runtime_error naming the file when it
// cannot be written.
void WriteEulerPlot(const std::filesystem::path& path, const std::map<int, SE3>& estimate,
                    const std::map<int, SE3>& truth, const std::string& title);

}  // namespace ncslam
