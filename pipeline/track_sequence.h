// Tracks a whole sequence directory and writes a run directory (docs/DATASET.md): ob_in_cam/
// (one T_cam_obj per frame, written as soon as the frame is tracked, so an interrupted run keeps
// what it did), trajectory_tum.txt, run.yaml (the config, timings per stage, frame rate, the
// state of every frame) and, when the sequence has ground truth, report.txt with the
// first-frame scores and euler_angles.png (estimate against ground truth per frame); with
// draw_axes, overlay/ (the estimated axes drawn over each colour image).
//
// The estimate's object frame is the SRF (scene-centric) until TRFE runs (trf_estimation.h):
// from then on poses are T_cam_trf (spacecraft-centric), and the files of the frames already
// written are rewritten in the TRF (the same constant T_srf_trf applied, nothing is lost), so a
// run's ob_in_cam/ is in one frame throughout.
//
// With config.recon.enabled, the keyframes also go to the reconstruction (recon/reconstructor.h),
// which runs in a background thread, refines keyframe poses (the tracker uses them from the
// next frame on) and, at the end, writes model.ply: the coloured mesh of the target in the
// output frame (the TRF once TRFE ran, else the SRF); `ncslam eval` scores it (chamfer) when the
// sequence has model/mesh.ply. report.txt then holds the `trf` scores too, and
// euler_angles_trf.png the body-frame estimate against the truth.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ncslam/eval/run_evaluation.h"
#include "ncslam/frontends/opencv_odometry.h"
#include "ncslam/frontends/tracker.h"
#include "ncslam/pipeline/loss_summary.h"
#include "ncslam/recon/reconstructor.h"

namespace ncslam {

struct TrackOptions {
  std::filesystem::path data;
  std::filesystem::path out;
  TrackerConfig config;
  std::optional<int> max_frames;
  bool plot = true;
  bool draw_axes = false;  // RUN/overlay/NNNNNN.png: the tracked axes over each colour image
  std::filesystem::path trfe_weights;  // empty: trfe::DefaultTrfeWeights()
  // Instead of ncslam's tracker, OpenCV's frame-to-frame RGB-D odometry (the peer a user would
  // pick otherwise; frontends/opencv_odometry.h), for comparisons on the same data with the
  // same outputs and scores. No reconstruction, no TRFE: its poses stay in the SRF.
  std::optional<PeerMethod> peer;
  std::function<void(int done, int total, const FrameResult& frame)> progress;
};

struct TrackSummary {
  std::string tracker = "ncslam";  // or the peer's name (PeerMethodName)
  int frames = 0;
  double tracking_seconds = 0.0;  // inside Tracker::Track only (not image reading or writing)
  double reading_seconds = 0.0;
  double frame_rate_hz = 0.0;  // frames / tracking_seconds
  std::map<std::string, int> states;
  LossSummary losses;  // loss episodes and how the track came back (loss_summary.h)
  // What the sequence reader assumed or passed over (SequenceReader::notes()).
  std::vector<std::string> notes;
  // Frames whose files could not be read (frame index, the error naming the file): skipped,
  // the rest of the run goes on.
  std::vector<std::pair<int, std::string>> skipped;
  int keyframes = 0;
  double peak_rss_mb = 0.0;  // peak resident memory of the process (getrusage), at the end
  int graph_variables = 0;   // in the keyframe graph at the end: keyframes, T_srf_trf, ...
  int graph_factors = 0;
  StageTimings median_ms;                             // per stage, median over frames
  std::optional<eval::RunEvaluation> evaluation;      // when the sequence has ground truth
  std::optional<eval::RunEvaluation> evaluation_trf;  // ... and TRFE ran: the trf scores
  std::optional<TrfEstimate> trf;                     // when TRFE ran
  std::string evaluation_error;  // why the scores are missing though ground truth exists
  std::string trfe_note;         // why it did not (disabled, no weights, ...)
  std::string trfe_network;      // the weights file and network it ran (TrfePredictor::Describe)
  // The reconstruction (config.recon.enabled): rounds, sizes, and the model written.
  std::optional<recon::ReconSummary> recon;
  int model_vertices = 0;  // in model.ply (0: none written)
  int model_triangles = 0;
  std::string recon_note;  // why there is no model.ply
};

// Throws std::runtime_error naming the file for an unreadable sequence (cam_K.txt, meta.yaml,
// rgb/), a run directory inside the sequence, or unwritable outputs. A frame whose images cannot
// be read is skipped (state `skipped`, listed in TrackSummary::skipped) and the run goes on.
// The run directory holds this run's files only: an earlier run's outputs are removed first,
// run.yaml says `state: running` until the run completes, every file is written whole (a
// temporary renamed over it), so a run killed at any moment leaves complete files.
TrackSummary TrackSequence(const TrackOptions& options);

}  // namespace ncslam
