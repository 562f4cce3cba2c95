// `ncslam track` and `ncslam demo`: track a sequence and write a run directory; the demo
// generates its own short sequence first and scores the run.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>

#include "apps/commands.h"
#include "apps/progress_bar.h"
#include "ncslam/eval/evaluation_report.h"
#include "ncslam/pipeline/track_sequence.h"
#include "ncslam/sim/generate_sequence.h"

namespace ncslam::apps {
namespace {

struct TrackArgs {
  std::string data;
  std::string out;
  std::string config;
  int max_frames = 0;
  bool no_temporal = false;
  bool no_3d_filter = false;
  bool no_dense = false;
  bool print_config = false;
  bool no_plot = false;
  bool draw_axes = false;
  bool no_trfe = false;
  bool no_recon = false;
  bool no_recon_pose_opt = false;
  std::string trfe_weights;
  std::string tracker = "ncslam";
};

TrackerConfig ConfigFrom(const TrackArgs& args) {
  TrackerConfig config = args.config.empty() ? TrackerConfig{} : LoadTrackerConfig(args.config);
  if (args.no_temporal) config.tracking.temporal = false;
  if (args.no_3d_filter) config.tracking.use_3d_filter = false;
  if (args.no_dense) config.dense.enabled = false;
  if (args.no_trfe) config.trfe.enabled = false;
  if (args.no_recon) config.recon.enabled = false;
  if (args.no_recon_pose_opt) config.recon.pose_optimisation = false;
  return config;
}

// Frames that got a pose: initialised, tracking or relocalised.
int TrackedFrames(const TrackSummary& s) {
  int tracked = 0;
  for (const char* state : {"initialised", "tracking", "relocalised"}) {
    const auto it = s.states.find(state);
    if (it != s.states.end()) tracked += it->second;
  }
  return tracked;
}

void PrintSummary(const TrackSummary& s, const std::string& out, bool plot) {
  // What the sequence reader assumed (no meta.yaml) or passed over.
  for (const std::string& note : s.notes) std::cerr << "ncslam track: note: " << note << "\n";
  std::string states;
  for (const auto& [name, count] : s.states) states += fmt::format(" {} {},", name, count);
  if (!states.empty()) states.pop_back();
  const StageTimings& m = s.median_ms;
  std::cout << fmt::format(
      "Tracked {} of {} frames at {:.1f} Hz (tracking only; reading images took {:.1f} s more), "
      "{} keyframes{};{}\n  median ms per frame: preprocess {:.1f}, features {:.1f}, matching "
      "{:.1f}, 3D filter {:.1f}, RANSAC {:.1f}, graph {:.1f}, total {:.1f}\n",
      TrackedFrames(s), s.frames, s.frame_rate_hz, s.reading_seconds, s.keyframes,
      s.tracker == "ncslam" ? "" : " (tracker " + s.tracker + ": total time only)", states,
      m.preprocess_ms, m.features_ms, m.matching_ms, m.filter_ms, m.ransac_ms, m.graph_ms,
      m.total_ms);
  if (s.losses.episodes > 0) {
    const LossSummary& l = s.losses;
    std::cout << fmt::format(
        "Lost the target {} time(s), {} frames in all (longest run {} frames); came back {} "
        "time(s) ({:.0f}%), after {:.1f} frames on average\n",
        l.episodes, l.lost_frames, l.longest_lost_run, l.recovered, 100 * l.success_rate(),
        l.mean_frames_to_recover);
  }
  if (s.trf) {
    const TrfEstimate& e = *s.trf;
    const TrfPrediction& latest = e.latest();
    std::cout << fmt::format(
        "TRFE: body frame fused from {} prediction(s), the last after frame {} ({}: view "
        "coverage {:.0f}%, {} keyframes, {} points): {} (confidence {:.2f}), {:.0f} ms; {} of "
        "them agree (support {:.2f} of {:.2f}): {}; poses are T_cam_trf\n",
        e.predictions.size(), latest.frame_index, latest.trigger, 100 * latest.coverage,
        latest.keyframes, latest.cloud_points, latest.prediction.category_name,
        latest.prediction.confidence, latest.prediction.milliseconds, e.supporting, e.support,
        e.total_weight, e.confident ? "confident" : "NOT confident (a guess)");
  } else {
    std::cout << "TRFE: not run (" << s.trfe_note << "); poses are T_cam_srf\n";
  }
  if (s.recon) {
    double longest = 0.0;
    for (const recon::RoundStats& r : s.recon->rounds) longest = std::max(longest, r.total_s);
    std::cout << fmt::format(
        "Reconstruction: {} rounds (longest {:.1f} s), voxel {:.1f} mm, {} keyframes refined; "
        "model.ply: {} triangles{}\n",
        s.recon->rounds.size(), longest, 1e3 * s.recon->voxel_size, s.recon->refined_keyframes,
        s.model_triangles, s.model_triangles > 0 ? "" : " (not written: " + s.recon_note + ")");
  }
  if (s.evaluation) std::cout << "\n" << eval::FormatEvaluationTable(*s.evaluation) << "\n";
  if (!s.evaluation_error.empty()) {
    std::cerr << "ncslam track: warning: no scores, the ground truth could not be read: "
              << s.evaluation_error << "\n";
  }
  if (s.evaluation_trf) std::cout << eval::FormatEvaluationTable(*s.evaluation_trf) << "\n";
  const bool has_poses = s.frames > static_cast<int>(s.skipped.size());
  std::cout << "Outputs in " << out << ": ob_in_cam/, trajectory_tum.txt, run.yaml"
            << (s.model_triangles > 0 ? ", model.ply" : "") << (s.evaluation ? ", report.txt" : "")
            << (plot && s.evaluation && s.evaluation->chamfer ? ", model.png" : "")
            << (plot && has_poses ? ", euler_angles.png" : "")
            << (plot && s.evaluation && s.trf ? ", euler_angles_trf.png" : "") << "\n";
}

TrackSummary RunTracking(const std::string& data, const std::string& out,
                         const TrackerConfig& config, int max_frames, bool plot, bool draw_axes,
                         const std::string& trfe_weights = "",
                         std::optional<PeerMethod> peer = std::nullopt) {
  TrackOptions options;
  options.peer = peer;
  options.trfe_weights = trfe_weights;
  options.data = data;
  options.out = out;
  options.config = config;
  if (max_frames > 0) options.max_frames = max_frames;
  options.plot = plot;
  options.draw_axes = draw_axes;
  ProgressBar bar("track");
  options.progress = [&bar](int done, int total, const FrameResult&) { bar.Update(done, total); };
  TrackSummary summary = TrackSequence(options);
  bar.Finish();
  return summary;
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  auto* cmd = app.add_subcommand(
      "track",
      "Track the target's 6-DoF pose through an RGB-D sequence (docs/DATASET.md) and write the "
      "run directory: ob_in_cam/, trajectory_tum.txt, run.yaml, model.ply (the reconstructed "
      "target), and with ground truth report.txt and euler_angles.png.");
  cmd->add_option("--data", args->data, "Sequence directory (rgb/, depth/, cam_K.txt, ...)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out,
                  "Run directory to write (created if missing; the pose files of an earlier run "
                  "there are replaced)");
  cmd->add_option("--config", args->config,
                  "YAML file overriding parameters (see --print-config and docs/CONFIG.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--max-frames", args->max_frames, "Track only the first N frames")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-temporal", args->no_temporal,
                "Frame-to-frame only, no memory pool (the paper's 'w/o temporal context')");
  cmd->add_flag("--no-3d-filter", args->no_3d_filter,
                "Keep RGB-only matches (the paper's 'w/o 3D feature match')");
  cmd->add_flag("--no-dense", args->no_dense,
                "Features only: no point-to-plane refinement against the keyframes (the paper's "
                "graph; docs/TRACKING.md)");
  cmd->add_flag("--no-plot", args->no_plot, "Do not write euler_angles.png");
  cmd->add_flag("--draw-axes", args->draw_axes,
                "Write overlay/NNNNNN.png: the tracked axes drawn over each colour image");
  cmd->add_flag("--no-trfe", args->no_trfe,
                "Do not estimate the body frame (TRF): poses stay scene-centric (T_cam_srf)");
  cmd->add_flag("--no-recon", args->no_recon,
                "Do not reconstruct the target (no model.ply, no pose refinement by the model)");
  cmd->add_flag("--no-recon-pose-opt", args->no_recon_pose_opt,
                "Build the model but do not refine keyframe poses with it (the paper's 'w/o NeRF "
                "optimisation')");
  cmd->add_option("--trfe-weights", args->trfe_weights,
                  "TRFE-Net weights (default models/trfe_net.pt of the source tree)");
  cmd->add_option("--tracker", args->tracker,
                  "ncslam (default), or a peer to compare with on the same data: opencv-rgbdicp "
                  "(OpenCV contrib's RgbdICPOdometry, frame to frame), opencv-rgbd "
                  "(RgbdOdometry) or opencv-icp (ICPOdometry); peers write the same outputs, "
                  "without model.ply or TRFE (docs/BENCHMARKS.md)")
      ->check(CLI::IsMember({"ncslam", "opencv-rgbdicp", "opencv-rgbd", "opencv-icp"}));
  cmd->add_flag("--print-config", args->print_config,
                "Print every parameter with its value and exit");
  cmd->callback([args] {
    const TrackerConfig config = ConfigFrom(*args);
    if (args->print_config) {
      std::cout << TrackerConfigYaml(config, true);
      return;
    }
    if (args->data.empty() || args->out.empty()) {
      throw std::invalid_argument("--data SEQ_DIR and --out RUN_DIR are required");
    }
    const TrackSummary summary =
        RunTracking(args->data, args->out, config, args->max_frames, !args->no_plot,
                    args->draw_axes, args->trfe_weights, ParsePeerMethod(args->tracker));
    PrintSummary(summary, args->out, !args->no_plot);
    if (TrackedFrames(summary) == 0) {
      // The run's files say what happened to each frame; the status says nothing was tracked.
      std::cerr << "ncslam track: error: no frame could be tracked (run.yaml gives each frame's "
                   "state and why)\n";
      throw CLI::RuntimeError(3);
    }
    if (!summary.skipped.empty()) {
      // Everything else is written; the exit status tells scripts that frames are missing.
      std::cerr << fmt::format(
          "ncslam track: warning: {} frame(s) could not be read and were "
          "skipped (run.yaml lists them); the first: frame {}: {}\n",
          summary.skipped.size(), summary.skipped.front().first, summary.skipped.front().second);
      throw CLI::RuntimeError(2);
    }
  });
}

void AddDemoCommand(CLI::App& app) {
  auto out = std::make_shared<std::string>("runs/demo");
  auto* cmd = app.add_subcommand(
      "demo",
      "The main job on a built-in default: generate the short `demo` sequence (a tumbling "
      "Gaofen-like satellite), track it and score it against its ground truth.");
  cmd->add_option("--out", *out, "Directory for the sequence (sequence/) and the run (run/)")
      ->capture_default_str();
  cmd->callback([out] {
    const std::string sequence = *out + "/sequence", run = *out + "/run";
    sim::GenerateOptions generate;
    generate.preset = "demo";
    generate.out = sequence;
    ProgressBar bar("generate demo");
    generate.progress = [&bar](int done, int total) { bar.Update(done, total); };
    const sim::GenerateSummary g = sim::GenerateSequence(generate);
    bar.Finish();
    std::cout << fmt::format("Generated {} frames of the demo sequence in {:.1f} s: {}\n", g.frames,
                             g.seconds, sequence);
    PrintSummary(RunTracking(sequence, run, TrackerConfig{}, 0, true, false), run, true);
  });
}

}  // namespace ncslam::apps
