// Scores a run's output directory against a sequence's ground truth, reading only the files of
// docs/DATASET.md: SEQ/ob_in_cam/, RUN/ob_in_cam/, RUN/run.yaml (the states of missing frames,
// when present), SEQ/model/symmetries.txt (trf only, when present) and, for the chamfer distance,
// the two given mesh files. What `ncslam eval` runs.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ncslam/eval/chamfer.h"
#include "ncslam/eval/kpec.h"
#include "ncslam/eval/observed_surface.h"

namespace ncslam::eval {

struct RunEvaluationOptions {
  std::filesystem::path sequence_dir;  // ground truth: ob_in_cam/ (+ model/symmetries.txt)
  std::filesystem::path run_dir;       // estimates: ob_in_cam/
  Alignment alignment = Alignment::kFirstFrame;
  // Chamfer distance when both are set: the true mesh (object frame) and the estimated mesh
  // (the estimate's frame; moved into the object frame with the pose alignment).
  std::optional<std::filesystem::path> gt_mesh;
  std::optional<std::filesystem::path> est_mesh;
  ChamferOptions chamfer;
  // Optional, for the observed part of the chamfer distance (chamfer.h, observed_surface.h):
  // fills the view's K, size, depth and mask of a sequence frame and returns true, or returns
  // false when that frame has no depth. EvaluateRun sets each view's pose to the frame's true
  // pose and asks for every frame with one. eval reads no images itself; the caller (the `eval`
  // and `track` commands) reads them with the sequence reader.
  std::function<bool(int frame_index, DepthView& view)> read_depth;
  ObservedSurfaceOptions observed;
  // Optional: the observed flags of the true mesh's samples, filled by the first evaluation
  // that computes them and reused by the next (they depend only on the true mesh, its sampling
  // and the true poses, so the first-frame and trf scores of one run share them).
  std::shared_ptr<std::vector<std::uint8_t>> observed_cache;
};

// One TRFE prediction of the run (RUN/run.yaml's trfe history, io/run_trf.h) scored as if the
// run's poses were in its frame instead of the fused one: T_cam_srf * (R_srf_trf as the fusion
// took it, the prediction's accepted answer nearest the fused frame; the fused origin), best
// symmetry of the true model per frame as for the fused frame (trf alignment only).
struct TrfPredictionScore {
  int after_frame = -1;
  std::string trigger;
  std::string category;
  double weight = 0.0;
  bool supports = false;  // it supported the fused frame
  double e_r = 0.0;       // mean rotation error, radians
};

struct RunEvaluation {
  RunEvaluationOptions options;
  KpecResult kpec;
  // Why the missing frames have no pose, from RUN/run.yaml when it lists per-frame states:
  // state name ("lost", "skipped", "waiting"; "not in the run" for frames it does not list) ->
  // how many. Empty without run.yaml.
  std::map<std::string, int> missing_by_state;
  std::optional<ChamferResult> chamfer;
  // trf alignment, when RUN/run.yaml records the predictions' rotations: every prediction's
  // score, in the order made.
  std::vector<TrfPredictionScore> trf_predictions;
};

// Sets gt_mesh and est_mesh to SEQ/model/mesh.ply and RUN/model.ply when neither is set and both
// files exist (what `ncslam eval` and `ncslam track` score without extra flags). Returns whether
// it did.
bool UseRunModelIfPresent(RunEvaluationOptions& options);

// Throws std::runtime_error naming the directory or file when an input is missing or
// malformed, when only one of the meshes is given, or when no frame can be scored.
RunEvaluation EvaluateRun(const RunEvaluationOptions& options);

}  // namespace ncslam::eval
