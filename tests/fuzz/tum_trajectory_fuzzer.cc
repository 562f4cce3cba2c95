// ReadTumTrajectory and TumToPoseMap (io/tum_trajectory.h) on arbitrary bytes: finite poses
// with non-decreasing timestamps, or a runtime_error naming the file (the file's reader) or
// saying "TUM trajectory" (TumToPoseMap, which has no file).
#include <cmath>

#include "ncslam/io/tum_trajectory.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("trajectory_tum.txt", data, size);
  std::vector<io::TumPose> trajectory;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { trajectory = io::ReadTumTrajectory(path); })) {
    return 0;
  }
  for (size_t i = 0; i < trajectory.size(); ++i) {
    if (!std::isfinite(trajectory[i].timestamp) || !trajectory[i].T_obj_cam.Matrix().allFinite() ||
        (i > 0 && trajectory[i].timestamp < trajectory[i - 1].timestamp)) {
      fuzz::Finding("ReadTumTrajectory returned a non-finite pose or decreasing timestamps");
    }
  }
  fuzz::ReadsOrFailsNaming("TUM trajectory", [&] { io::TumToPoseMap(trajectory, 30.0); });
  return 0;
}
