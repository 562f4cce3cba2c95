#include "ncslam/pipeline/track_sequence.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ncslam/eval/evaluation_report.h"
#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/frame_files.h"
#include "ncslam/io/matrix_text.h"
#include "ncslam/io/mesh.h"
#include "ncslam/io/mesh_io.h"
#include "ncslam/io/ply_writer.h"
#include "ncslam/io/pose_io.h"
#include "ncslam/io/symmetry_io.h"
#include "ncslam/io/tum_trajectory.h"
#include "ncslam/pipeline/axes_overlay.h"
#include "ncslam/pipeline/heap_tuning.h"
#include "ncslam/pipeline/mesh_trf_prediction.h"
#include "ncslam/pipeline/model_render.h"
#include "ncslam/pipeline/pose_plot.h"
#include "ncslam/pipeline/recon_input.h"
#include "ncslam/pipeline/recon_report.h"
#include "ncslam/pipeline/sequence_depth_views.h"

namespace ncslam {
namespace fs = std::filesystem;
namespace {

constexpr const char* kTrfeCloudDir = "trfe_clouds";  // trfe.save_clouds

// Removes the pose files (NNNNNN.txt, io::PoseFileName) in `dir`; nothing else.
void RemoveFile(const fs::path& path) {
  std::error_code ec;
  fs::remove(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot remove: " + ec.message());
}

// The outputs an earlier run may have left in RUN (docs/RELIABILITY.md): a run directory holds
// one run's files, never a mix of two.
void RemoveEarlierRunOutputs(const fs::path& out) {
  for (const char* name : {io::kRunYamlFile, io::kTumTrajectoryFile, io::kReportFile,
                           "euler_angles.png", "euler_angles_trf.png", "model.ply", "model.png"}) {
    RemoveFile(out / name);
  }
  io::RemoveFrameFiles(out / "overlay");
  io::RemoveFilesIf(out / kTrfeCloudDir, [](const fs::path& path) {
    return path.filename().string().rfind("prediction_", 0) == 0 && path.extension() == ".ply";
  });
}

// trfe.save_clouds: the file of prediction `number` (1-based, the order of run.yaml's trfe
// history), relative to the run directory.
std::string TrfeCloudFile(size_t number) {
  return fmt::format("{}/prediction_{:02d}.ply", kTrfeCloudDir, number);
}

// trfe.save_clouds: prediction `number`'s input cloud as a PLY point cloud with normals, in the
// SRF.
void SaveTrfeCloud(const fs::path& out, size_t number, const trfe::CloudMatrix6f& cloud) {
  const fs::path dir = out / kTrfeCloudDir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create: " + ec.message());
  io::Mesh points;
  points.vertices = cloud.leftCols<3>().cast<double>();
  points.normals = cloud.rightCols<3>().cast<double>();
  io::WritePly(out / TrfeCloudFile(number), points);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

StageTimings MedianTimings(const std::vector<FrameResult>& results) {
  auto median = [&](double StageTimings::*field) {
    std::vector<double> v;
    for (const FrameResult& r : results) v.push_back(r.timings.*field);
    return Median(v);
  };
  StageTimings m;
  m.preprocess_ms = median(&StageTimings::preprocess_ms);
  m.features_ms = median(&StageTimings::features_ms);
  m.matching_ms = median(&StageTimings::matching_ms);
  m.filter_ms = median(&StageTimings::filter_ms);
  m.ransac_ms = median(&StageTimings::ransac_ms);
  m.graph_ms = median(&StageTimings::graph_ms);
  m.total_ms = median(&StageTimings::total_ms);
  return m;
}

std::string YamlQuoted(const std::string& text);

// `saved_clouds`: trfe.save_clouds was on, so each history entry names its cloud's file.
void WriteTrfeYaml(std::ostream& out, const TrackSummary& s, bool saved_clouds) {
  out << "trfe:\n";
  if (!s.trf) {
    out << "  state: not run  # " << s.trfe_note << "\n";
    return;
  }
  const TrfEstimate& e = *s.trf;
  const TrfPrediction& latest = e.latest();
  const trfe::TrfePrediction& p = latest.prediction;
  out << "  state: done\n  network: " << YamlQuoted(s.trfe_network)
      << "\n  after_frame: " << latest.frame_index << "\n  trigger: " << latest.trigger
      << "\n  coverage: " << latest.coverage << "\n  keyframes: " << latest.keyframes
      << "\n  cloud_points: " << latest.cloud_points << "\n  category: " << p.category_name
      << "\n  confidence: " << p.confidence
      << "\n  direction_confidence: " << p.direction_confidence << "\n  probabilities: [";
  for (size_t c = 0; c < p.probabilities.size(); ++c) {
    out << (c ? ", " : "") << p.probabilities[c];
  }
  const Eigen::Matrix3d R = e.T_srf_trf.rotation().toRotationMatrix();
  const Eigen::Vector3d t = e.T_srf_trf.translation();
  out << "]\n  inference_ms: " << p.milliseconds << "\n  solve_ms: " << e.solve_ms
      << "\n  alignment_factors: " << e.alignment_factors
      << "\n  T_srf_trf:  # rows of the 4x4 transform\n";
  for (int i = 0; i < 3; ++i) {
    out << "    - [" << R(i, 0) << ", " << R(i, 1) << ", " << R(i, 2) << ", " << t(i) << "]\n";
  }
  out << "    - [0, 0, 0, 1]\n";
  out << "  origin: " << YamlQuoted(e.origin_source) << "\n  predictions: " << e.predictions.size()
      << "\n  confident: " << (e.confident ? "true" : "false")
      << "  # >= 2 predictions within trfe.agree_deg of the fused frame, their weights >= "
         "trfe.min_support and >= half of all\n  support: "
      << e.support << "\n  total_weight: " << e.total_weight
      << "\n  supporting_predictions: " << e.supporting << "\n  history:\n";
  for (size_t k = 0; k < e.predictions.size(); ++k) {
    const TrfPrediction& r = e.predictions[k];
    out << "    - {after_frame: " << r.frame_index << ", trigger: " << YamlQuoted(r.trigger)
        << ", coverage: " << r.coverage << ", keyframes: " << r.keyframes
        << ", category: " << r.prediction.category_name
        << ", confidence: " << r.prediction.confidence
        << ", direction_confidence: " << r.prediction.direction_confidence
        << ", weight: " << r.weight << ", angle_to_fused_deg: " << r.angle_deg
        << ", supports: " << (r.supports ? "true" : "false");
    // The rotation the fusion took from the prediction (its accepted answer nearest the fused
    // frame, R_srf_trf, stored x y z w as everywhere), so that `ncslam eval` can score every
    // prediction.
    const Eigen::Quaterniond& q = r.answer_srf_trf;
    out << ", q_srf_trf: [" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]";
    if (saved_clouds) out << ", cloud: " << YamlQuoted(TrfeCloudFile(k + 1));
    out << "}\n";
  }
}

// A double-quoted YAML scalar (notes hold file names and error messages).
std::string YamlQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

// Written at the start of a run, replaced by the full run.yaml at its end: a directory whose
// run.yaml says `state: running` holds a run that did not finish (killed, or failed).
void WriteRunningYaml(const fs::path& path, const TrackOptions& options) {
  io::WriteTextFile(path,
                    "# ncslam track: this run has not finished (killed, or failed)\nstate: "
                    "running\nsequence: " +
                        fs::absolute(options.data).string() + "\n");
}

void WriteRunYaml(const fs::path& path, const TrackOptions& options, const TrackSummary& s,
                  const std::vector<FrameResult>& results) {
  std::ostringstream out;
  out << "# ncslam track: the run's settings, timings and per-frame states\n";
  out << "state: complete\n";
  out << "sequence: " << fs::absolute(options.data).string() << "\n";
  if (!s.notes.empty()) {
    out << "notes:  # what the sequence reader assumed or passed over\n";
    for (const std::string& note : s.notes) out << "  - " << YamlQuoted(note) << "\n";
  }
  out << "tracker: " << s.tracker;
  if (options.peer) {
    const PeerOdometryConfig c = DefaultPeerOdometryConfig(*options.peer);
    out << "  # OpenCV contrib cv::rgbd odometry, frame to frame (frontends/opencv_odometry.h): "
           "depth "
        << c.min_depth_m << "-" << c.max_depth_m << " m, max depth difference "
        << c.max_depth_diff_ratio << " z, max motion " << c.max_translation_ratio << " z and "
        << c.max_rotation_deg << " deg per frame, " << c.iterations.size() << " pyramid levels";
  }
  out << "\nframes: " << s.frames << "\n";
  if (s.trf) {
    out << "pose_frame: trf  # poses are T_cam_trf = T_cam_srf * T_srf_trf (spacecraft-centric)\n";
  } else {
    out << "pose_frame: srf  # poses are T_cam_srf (scene-centric, SRF fixed by frame 0)\n";
  }
  out << "frame_rate_hz: " << s.frame_rate_hz << "  # tracking only, excluding image I/O\n";
  out << "tracking_seconds: " << s.tracking_seconds << "\n";
  out << "reading_seconds: " << s.reading_seconds << "\n";
  out << "keyframes: " << s.keyframes << "\n";
  out << "peak_rss_mb: " << s.peak_rss_mb << "  # of the process, up to the end of the run\n";
  out << "keyframe_graph:  # at the end of the run (docs/ARCHITECTURE.md section 3)\n"
      << "  variables: " << s.graph_variables << "\n  factors: " << s.graph_factors << "\n";
  out << "median_ms:\n";
  const StageTimings& m = s.median_ms;
  out << "  preprocess: " << m.preprocess_ms << "\n  features: " << m.features_ms
      << "\n  matching: " << m.matching_ms << "\n  filter_3d: " << m.filter_ms
      << "\n  ransac: " << m.ransac_ms << "\n  graph: " << m.graph_ms << "\n  total: " << m.total_ms
      << "\n";
  WriteTrfeYaml(out, s, options.config.trfe.save_clouds);
  WriteReconYaml(out, s.recon, s.model_vertices, s.model_triangles, s.recon_note);
  out << "states:\n";
  for (const auto& [name, count] : s.states) out << "  " << name << ": " << count << "\n";
  const LossSummary& l = s.losses;
  out << "losses:  # episodes = runs of consecutive lost frames; recovered = a posed frame "
         "followed\n"
      << "  episodes: " << l.episodes << "\n  recovered: " << l.recovered
      << "\n  relocalisation_success_rate: " << l.success_rate()
      << "\n  longest_lost_run: " << l.longest_lost_run
      << "\n  mean_frames_to_recover: " << l.mean_frames_to_recover
      << "\n  relocalised_by_features: " << l.relocalised_by_features
      << "\n  relocalised_by_dense_term: " << l.relocalised_by_dense << "\n";
  out << "per_frame:  # frame, state, inliers, references, graph vertices/edges, "
         "dense (point-to-plane) associations, keyframe, ms\n";
  for (const FrameResult& r : results) {
    out << "  - {frame: " << r.frame_index << ", state: " << TrackingStateName(r.state)
        << ", inliers: " << r.inliers << ", references: " << r.references
        << ", vertices: " << r.graph_vertices << ", edges: " << r.graph_edges
        << ", dense: " << r.dense_matches << ", keyframe: " << (r.keyframe ? "true" : "false")
        << ", ms: " << r.timings.total_ms;
    if (!r.note.empty()) out << ", note: " << YamlQuoted(r.note);
    out << "}\n";
  }
  out << "config:\n";
  std::istringstream config(TrackerConfigYaml(options.config, false));
  for (std::string line; std::getline(config, line);) out << "  " << line << "\n";
  io::WriteTextFile(path, out.str());
}

// TRFE-Net when enabled and weights exist; the reason otherwise.
std::unique_ptr<trfe::TrfePredictor> LoadPredictor(const TrackOptions& options, std::string* note) {
  if (options.peer) {
    *note = "not with the peer tracker " + PeerMethodName(*options.peer);
    return nullptr;
  }
  if (!options.config.trfe.enabled) {
    *note = "disabled (trfe.enabled: false)";
    return nullptr;
  }
  const fs::path weights =
      options.trfe_weights.empty() ? trfe::DefaultTrfeWeights() : options.trfe_weights;
  if (weights.empty()) {
    *note = "no weights (models/trfe_net.pt missing; give --trfe-weights)";
    return nullptr;
  }
  try {
    return std::make_unique<trfe::TrfePredictor>(weights, options.config.trfe.views);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) +
                                " (trfe.views: " + std::to_string(options.config.trfe.views) +
                                " in the configuration)");
  }
}

// The TRF estimate moved by the one symmetry candidate of the true model that brings it closest
// to the truth over the run (a symmetric target's TRF is only defined up to them), for the plot.
std::map<int, SE3> InTrueSymmetry(const io::PoseMap& T_cam_trf, const io::PoseMap& truth,
                                  const std::vector<SE3>& symmetries) {
  double best_error = std::numeric_limits<double>::max();
  SE3 best;
  for (const SE3& S : symmetries) {
    double error = 0.0;
    for (const auto& [frame, T] : T_cam_trf) {
      const auto it = truth.find(frame);
      if (it == truth.end()) continue;
      error += RotationGeodesicDistance((T * S.Inverse()).rotation(), it->second.rotation());
    }
    if (error < best_error) best_error = error, best = S;
  }
  std::map<int, SE3> out;
  for (const auto& [frame, T] : T_cam_trf) out[frame] = T * best.Inverse();
  return out;
}

// Rewrites every written pose in the TRF: T_cam_trf = T_cam_srf * T_srf_trf.
void RewritePoses(const fs::path& pose_dir, const io::PoseMap& estimates, const SE3& T_srf_trf) {
  for (const auto& [frame, T_cam_srf] : estimates) {
    io::WritePoseFile(pose_dir / io::PoseFileName(frame), T_cam_srf * T_srf_trf);
  }
}

// The run directory may not be the sequence, nor inside its folders: the run's ob_in_cam/ would
// overwrite the ground truth (and every later eval would score the estimate against itself).
void CheckRunDirectory(const fs::path& data, const fs::path& out) {
  std::error_code ec;
  const fs::path seq = fs::weakly_canonical(data, ec);
  const fs::path run = fs::weakly_canonical(out, ec);
  const auto inside = [](const fs::path& dir, const fs::path& root) {
    auto r = root.begin(), d = dir.begin();
    for (; r != root.end() && d != dir.end(); ++r, ++d) {
      if (*r != *d) return false;
    }
    return r == root.end();
  };
  if (!seq.empty() && !run.empty() && inside(run, seq)) {
    throw std::runtime_error(
        out.string() + ": the run directory is the sequence directory " + data.string() +
        (run == seq ? "" : " or inside it") +
        "; the run's ob_in_cam/ would overwrite the ground truth. Choose another --out "
        "(e.g. runs/NAME).");
  }
}

// The scores against the sequence's ground truth: report.txt and, with plots, the Euler-angle
// plots against the truth. A ground-truth file that cannot be read costs the scores, not the
// run (whose outputs are written already): returns false with summary.evaluation_error set.
bool ScoreRun(const TrackOptions& options, const io::PoseMap& estimates, TrackSummary& summary) {
  eval::RunEvaluationOptions eval_options;
  eval_options.sequence_dir = options.data;
  eval_options.run_dir = options.out;
  if (summary.model_triangles > 0) eval::UseRunModelIfPresent(eval_options);
  io::PoseMap truth;
  try {
    if (eval_options.gt_mesh) {
      eval_options.read_depth = SequenceDepthViews(options.data);
      eval_options.observed_cache = std::make_shared<std::vector<std::uint8_t>>();
    }
    summary.evaluation = eval::EvaluateRun(eval_options);
    if (summary.trf) {
      eval_options.alignment = eval::Alignment::kTrf;
      summary.evaluation_trf = eval::EvaluateRun(eval_options);
    }
    truth = io::ReadPoseDirectory(options.data / io::kPoseDir);
  } catch (const std::runtime_error& e) {
    summary.evaluation.reset();
    summary.evaluation_trf.reset();
    summary.evaluation_error = e.what();
    return false;
  }
  std::string report = eval::FormatEvaluationTable(*summary.evaluation);
  if (summary.evaluation_trf) {
    report += "\n" + eval::FormatEvaluationTable(*summary.evaluation_trf);
  }
  io::WriteTextFile(options.out / io::kReportFile, report);
  if (options.plot && summary.evaluation->chamfer) {
    // The model beside the truth, in the true object frame, seen from the first camera's side.
    const io::Mesh model = io::ReadMesh(*eval_options.est_mesh);
    const io::Mesh true_mesh = io::ReadMesh(*eval_options.gt_mesh);
    const SE3& T_est_obj = summary.evaluation->kpec.T_est_obj;
    const auto first = truth.begin();
    const Eigen::Vector3d towards_camera =
        first == truth.end() ? Eigen::Vector3d(0, 0, -1)
                             : Eigen::Vector3d(first->second.Inverse().translation());
    WriteModelComparison(options.out / "model.png", io::TransformMesh(T_est_obj.Inverse(), model),
                         true_mesh, towards_camera.normalized(),
                         "ncslam track: " + options.data.filename().string());
  }
  if (options.plot) {
    // The estimate in the true object frame: T_cam_srf * T_srf_obj (first-frame alignment).
    std::map<int, SE3> aligned;
    for (const auto& [f, T] : estimates) aligned[f] = T * summary.evaluation->kpec.T_est_obj;
    WriteEulerPlot(options.out / "euler_angles.png", aligned, truth,
                   "ncslam track: " + options.data.filename().string() + " (first-frame aligned)");
    if (summary.trf) {
      WriteEulerPlot(options.out / "euler_angles_trf.png",
                     InTrueSymmetry(estimates, truth, io::ReadSequenceSymmetries(options.data)),
                     truth, "ncslam track: " + options.data.filename().string() + " (TRF)");
    }
  }
  return true;
}

// The peer's frame in the tracker's terms: states, pose and the time as the total stage time.
// `initialised`: the frames before had no pose (this one defines the SRF when it has one).
FrameResult PeerFrameResult(const PeerResult& p, bool initialised) {
  FrameResult r;
  r.frame_index = p.frame_index;
  r.has_pose = p.has_pose;
  r.T_cam_srf = p.T_cam_srf;
  r.state = !p.has_pose   ? TrackingState::kWaiting
            : !p.ok       ? TrackingState::kLost
            : initialised ? TrackingState::kTracking
                          : TrackingState::kInitialised;
  r.timings.total_ms = 1e3 * p.seconds;
  r.note = p.note;
  return r;
}

}  // namespace

TrackSummary TrackSequence(const TrackOptions& options) {
  CheckRunDirectory(options.data, options.out);
  const SequenceReader reader(options.data);
  Tracker tracker(options.config);
  TrackSummary summary;
  summary.notes = reader.notes();
  const std::unique_ptr<trfe::TrfePredictor> predictor = LoadPredictor(options, &summary.trfe_note);
  if (predictor) summary.trfe_network = predictor->Describe();
  const TrfeConfig& trfe_config = options.config.trfe;
  const fs::path pose_dir = options.out / io::kPoseDir;
  io::PoseMap estimates;  // T_cam_srf of every frame with a pose
  // TRFE, fused over the run (frontends/trf_estimation.h). The poses are written in the SRF
  // until the fused estimate is confident, then in the TRF; whenever the estimate moves, the
  // files already written are rewritten in it, so that the run is in one frame throughout.
  TrfFusion fusion(trfe_config, tracker.graph().graph());
  SE3 T_srf_out;  // the frame the pose files are in
  bool in_trf = false;
  auto use_frame = [&](const SE3& T_srf_trf) {
    if (in_trf && (T_srf_trf.Matrix() - T_srf_out.Matrix()).cwiseAbs().maxCoeff() < 1e-12) return;
    T_srf_out = T_srf_trf;
    in_trf = true;
    RewritePoses(pose_dir, estimates, T_srf_out);
  };
  // trfe.save_clouds: the latest prediction's cloud, written when it is made (a file that
  // cannot be written stops the run).
  auto save_latest_cloud = [&] {
    if (!trfe_config.save_clouds) return;
    SaveTrfeCloud(options.out, fusion.estimate().predictions.size(),
                  fusion.estimate().latest().cloud);
  };
  auto run_trfe = [&](int frame_index, const std::string& trigger) {
    try {
      fusion.Predict(tracker.pool(), *predictor, frame_index, trigger);
    } catch (const std::exception& e) {
      summary.trfe_note = std::string("failed: ") + e.what();
      return;
    }
    save_latest_cloud();
    if (fusion.estimate().confident) use_frame(fusion.estimate().T_srf_trf);
  };
  const fs::path overlay_dir = options.out / "overlay";
  for (const fs::path& dir : {pose_dir, overlay_dir}) {
    if (dir == overlay_dir && !options.draw_axes) continue;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error(dir.string() + ": cannot create: " + ec.message());
  }
  // Pose files of an earlier run into the same directory would be scored as this run's for
  // frames it does not write (lost frames keep no file): the run replaces them.
  io::RemoveFrameFiles(pose_dir);
  RemoveEarlierRunOutputs(options.out);
  WriteRunningYaml(options.out / io::kRunYamlFile, options);

  int total = reader.NumFrames();
  if (options.max_frames) total = std::min(total, *options.max_frames);
  std::vector<FrameResult> results;
  std::unique_ptr<recon::Reconstructor> reconstructor;
  io::Mesh mesh_srf;  // the model, in the SRF
  std::unique_ptr<PeerOdometry> peer;
  if (options.peer) {
    peer = std::make_unique<PeerOdometry>(DefaultPeerOdometryConfig(*options.peer));
    summary.tracker = PeerMethodName(*options.peer);
    summary.recon_note = "not with the peer tracker " + summary.tracker;
  } else if (options.config.recon.enabled) {
    reconstructor = std::make_unique<recon::Reconstructor>(
        options.config.recon, tracker.graph().graph(), [] { ReleaseFreeHeapMemory(); });
  } else {
    summary.recon_note = "disabled (recon.enabled: false)";
  }
  for (int k = 0; k < total; ++k) {
    auto start = std::chrono::steady_clock::now();
    RgbdFrame frame;
    try {
      frame = reader.Read(k);
    } catch (const std::runtime_error& e) {
      // One unreadable frame does not cost the run: it is skipped, said so, and the others
      // are tracked and written as usual (docs/RELIABILITY.md).
      FrameResult skipped;
      skipped.frame_index = reader.FrameIndex(k);
      skipped.state = TrackingState::kSkipped;
      skipped.note = e.what();
      summary.skipped.emplace_back(skipped.frame_index, e.what());
      ++summary.states[TrackingStateName(skipped.state)];
      results.push_back(skipped);
      if (options.progress) options.progress(k + 1, total, skipped);
      continue;
    }
    summary.reading_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    start = std::chrono::steady_clock::now();
    const FrameResult result =
        peer ? PeerFrameResult(peer->Track(frame), !estimates.empty()) : tracker.Track(frame);
    summary.tracking_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Lost frames get no pose file (docs/DATASET.md): their pose is only the prediction.
    const bool tracked = result.has_pose && result.state != TrackingState::kLost;
    if (tracked) estimates[result.frame_index] = result.T_cam_srf;
    if (reconstructor && result.keyframe) {
      const cv::Mat& depth = tracker.last_target_depth();
      auto image = MakeKeyframeImage(frame, depth, tracker.last_target_normals(),
                                     ChooseImageStride(depth, frame.K, options.config.recon));
      if (image->width > 0) reconstructor->AddKeyframe(std::move(image));
    }
    if (predictor && summary.trfe_note.empty() && result.keyframe && fusion.Due(tracker.pool())) {
      run_trfe(result.frame_index, fusion.has_estimate() ? "new keyframes" : "coverage");
    }
    if (tracked) {
      io::WritePoseFile(pose_dir / io::PoseFileName(result.frame_index),
                        result.T_cam_srf * T_srf_out);
    }
    if (options.draw_axes) {
      const std::string name = io::PoseFileName(result.frame_index);
      const std::string label =
          "frame " + std::to_string(result.frame_index) + ": " + TrackingStateName(result.state);
      WriteAxesOverlay(overlay_dir / (name.substr(0, name.find('.')) + ".png"), frame,
                       result.has_pose ? result.T_cam_srf * T_srf_out : SE3(), label);
    }
    ++summary.states[TrackingStateName(result.state)];
    results.push_back(result);
    if (options.progress) options.progress(k + 1, total, result);
  }
  if (predictor && summary.trfe_note.empty()) {
    if (trfe_config.run_at_end && fusion.HasNewKeyframes(tracker.pool())) {
      run_trfe(total - 1, "end of sequence");
    } else if (!fusion.has_estimate()) {
      summary.trfe_note = trfe_config.run_at_end
                              ? "no keyframe: the target was never initialised"
                              : "the pool never reached the coverage (trfe.run_at_end: false)";
    }
  }
  if (reconstructor) {
    if (options.progress) options.progress(total, total, FrameResult());
    reconstructor->Finish();
    summary.recon = reconstructor->Summary();
    mesh_srf = reconstructor->Mesh();
    if (trfe_config.predict_on_model && predictor && fusion.has_estimate() &&
        mesh_srf.NumTriangles() > 0) {
      bool added = false;
      try {
        TrfPrediction record =
            PredictOnMesh(mesh_srf, *predictor, fusion.estimate().latest(), total - 1);
        record.input_weight = trfe_config.model_weight;
        if (!trfe_config.save_clouds) record.cloud.resize(0, 6);
        fusion.Add(std::move(record));
        added = true;
      } catch (const std::exception& e) {
        summary.trfe_note = std::string("the prediction on the model failed: ") + e.what();
      }
      if (added) save_latest_cloud();
    }
    // The TRF origin from the model's surface centroid (area-weighted), when asked.
    if (trfe_config.origin_from_model && fusion.has_estimate() && mesh_srf.NumTriangles() > 0) {
      try {
        fusion.SetOrigin(io::SurfaceCentroid(mesh_srf),
                         0.01 * fusion.estimate().latest().prediction.scale,
                         "surface centroid of the model mesh");
      } catch (const std::exception& e) {
        summary.trfe_note = std::string("the origin from the model failed: ") + e.what();
      }
    }
  }
  // After the last frame the run is put in the fused estimate's frame whatever its confidence
  // (run.yaml says how confident it is): a body frame with a stated confidence serves a user
  // better than the scene frame. --no-trfe keeps the SRF.
  if (fusion.has_estimate()) {
    summary.trf = fusion.estimate();
    use_frame(summary.trf->T_srf_trf);
  }
  if (reconstructor) {
    if (mesh_srf.NumTriangles() > 0) {
      // In the output frame: p_trf = T_srf_trf^-1 p_srf once TRFE ran.
      const SE3 T_out_srf = summary.trf ? summary.trf->T_srf_trf.Inverse() : SE3();
      io::WritePly(options.out / io::kModelPlyFile, io::TransformMesh(T_out_srf, mesh_srf));
      summary.model_vertices = mesh_srf.NumVertices();
      summary.model_triangles = mesh_srf.NumTriangles();
    } else {
      summary.recon_note =
          summary.recon->note.empty() ? "the field has no observed surface" : summary.recon->note;
    }
  }
  // From here on the estimates are in the output frame.
  if (summary.trf) {
    for (auto& [frame, T] : estimates) T = T * summary.trf->T_srf_trf;
  }
  summary.frames = total;
  summary.frame_rate_hz = summary.tracking_seconds > 0 ? total / summary.tracking_seconds : 0.0;
  summary.keyframes = peer ? 0 : tracker.pool().size();
  summary.graph_variables = static_cast<int>(tracker.graph().graph().NumVariables());
  summary.graph_factors = static_cast<int>(tracker.graph().graph().NumFactors());
  summary.median_ms = MedianTimings(results);
  summary.losses = SummariseLosses(results);
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) summary.peak_rss_mb = usage.ru_maxrss / 1024.0;

  io::WriteTumTrajectory(options.out / io::kTumTrajectoryFile, estimates, reader.meta().fps);
  WriteRunYaml(options.out / io::kRunYamlFile, options, summary, results);

  const bool scored = fs::exists(options.data / io::kPoseDir) && !estimates.empty() &&
                      ScoreRun(options, estimates, summary);
  if (options.plot && !scored && !estimates.empty()) {
    WriteEulerPlot(options.out / "euler_angles.png", estimates, {},
                   "ncslam track: " + options.data.filename().string() + " (T_cam_srf)");
  }
  return summary;
}

}  // namespace ncslam
