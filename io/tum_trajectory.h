// trajectory_tum.txt of a run: the camera in the target frame, one line per frame in the TUM
// RGB-D format read by the usual trajectory tools (evo, rpg_trajectory_evaluation):
//   timestamp tx ty tz qx qy qz qw
// with (t, q) = T_obj_cam = T_cam_obj^-1 and timestamp = frame / fps, in seconds.
#pragma once

#include <filesystem>
#include <vector>

#include "ncslam/core/se3.h"
#include "ncslam/io/pose_io.h"

namespace ncslam::io {

struct TumPose {
  double timestamp = 0.0;  // seconds
  SE3 T_obj_cam;           // the camera in the target frame
};

// Writes one line per frame of T_cam_obj (ordered by frame) after a '#' header line.
// Throws std::runtime_error naming the file when fps is not positive or it cannot be written.
void WriteTumTrajectory(const std::filesystem::path& path, const PoseMap& T_cam_obj, double fps);

// Reads a TUM file: 8 numbers per non-empty, non-'#' line; the quaternion is normalised and must
// have norm within 1e-3 of 1. Throws std::runtime_error naming the file and line when a line is
// malformed (count, non-numeric, NaN/inf, bad quaternion) or timestamps decrease.
std::vector<TumPose> ReadTumTrajectory(const std::filesystem::path& path);

// Back to frame index -> T_cam_obj with frame = round(timestamp * fps). Throws
// std::runtime_error when a timestamp is more than 1% of a frame period from a frame time, or
// two poses fall on the same frame.
PoseMap TumToPoseMap(const std::vector<TumPose>& trajectory, double fps);

}  // namespace ncslam::io
