// The tracked frame's axes drawn over the colour image: the estimated T_cam_obj's X (red),
// Y (green) and Z (blue) axes from its origin, and the tracking state, for a person to check a
// run frame by frame (`ncslam track --draw-axes` writes RUN/overlay/NNNNNN.png).
#pragma once

#include <filesystem>
#include <string>

#include "ncslam/core/se3.h"
#include "ncslam/frontends/rgbd_frame.h"

namespace ncslam {

// axis_length in metres; 0: a tenth of the range. Axes behind the camera are not drawn.
// Throws std::runtime_error naming the file when it cannot be written.
void WriteAxesOverlay(const std::filesystem::path& path, const RgbdFrame& frame,
                      const SE3& T_cam_obj, const std::string& label, double axis_length = 0.0);

}  // namespace ncslam
