// The TRF estimate of a run, read back from RUN/run.yaml (its `trfe:` section, written by
// `ncslam track`, docs/DATASET.md): the fused T_srf_trf and every prediction made with its own
// rotation, so that `eval` can score each prediction against the ground truth and not only the
// fused frame.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ncslam/core/se3.h"

namespace ncslam::io {

struct RunTrfPrediction {
  int after_frame = -1;
  std::string trigger;   // "coverage", "new keyframes", "end of sequence", "model mesh"
  std::string category;  // "nosym", "twofold", ...
  double weight = 0.0;
  bool supports = false;  // within trfe.agree_deg of the fused frame
  // The rotation the fusion took from it: its accepted answer nearest the fused frame (for a
  // nosym prediction, the prediction itself).
  Eigen::Quaterniond q_srf_trf = Eigen::Quaterniond::Identity();
};

struct RunTrf {
  SE3 T_srf_trf;  // the fused frame (the run's poses are T_cam_srf * T_srf_trf)
  std::vector<RunTrfPrediction> predictions;
};

// The run's TRF estimate, or nothing when the file does not exist, has no `trfe:` section, or
// TRFE did not run (`state:` other than `done`) or the poses are not in the fused frame
// (`pose_frame:` other than `trf`). Predictions written before their rotations were
// recorded (no `q_srf_trf`) are left out. Throws std::runtime_error naming the file and the key
// when the file is not YAML or a value is malformed (not finite, a rotation that is not a unit
// quaternion, a transform that is not rigid).
std::optional<RunTrf> ReadRunTrf(const std::filesystem::path& run_yaml);

}  // namespace ncslam::io
