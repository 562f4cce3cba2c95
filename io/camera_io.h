// cam_K.txt: the 3x3 pinhole intrinsics of a sequence, row-major,
//   fx  0 cx
//    0 fy cy
//    0  0  1
// in pixels, pixel centres at integer coordinates (docs/DATASET.md).
#pragma once

#include <Eigen/Core>
#include <filesystem>

namespace ncslam::io {

// Throws std::runtime_error naming the file when it is missing, not 9 finite numbers, the last
// row is not [0 0 1], K(1, 0) is not 0, or fx, fy are not positive.
Eigen::Matrix3d ReadCameraIntrinsics(const std::filesystem::path& path);

// Writes K as three lines of three numbers printed exactly.
void WriteCameraIntrinsics(const std::filesystem::path& path, const Eigen::Matrix3d& K);

}  // namespace ncslam::io
