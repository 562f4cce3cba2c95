#include "ncslam/pipeline/bench_runner.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ncslam/io/dataset_layout.h"
#include "ncslam/io/matrix_text.h"
#include "ncslam/pipeline/track_sequence.h"
#include "ncslam/sim/generate_sequence.h"

namespace ncslam {
namespace fs = std::filesystem;
namespace {

// A sequence directory is complete when its meta.yaml (written last by the generator) and
// every frame's ground truth are there.
bool SequenceComplete(const fs::path& dir, int frames) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / io::kMetaFile, ec)) return false;
  int poses = 0;
  for (const auto& entry : fs::directory_iterator(dir / io::kPoseDir, ec)) {
    poses += entry.path().extension() == ".txt";
  }
  return poses == frames;
}

// The method's `ncslam track` flags as options (the in-process equivalent of the command line
// the report prints for it).
TrackOptions OptionsFor(const BenchJob& job) {
  TrackOptions options;
  for (size_t i = 0; i < job.method.track_flags.size(); ++i) {
    const std::string& flag = job.method.track_flags[i];
    if (flag == "--no-trfe") {
      options.config.trfe.enabled = false;
    } else if (flag == "--no-temporal") {
      options.config.tracking.temporal = false;
    } else if (flag == "--no-3d-filter") {
      options.config.tracking.use_3d_filter = false;
    } else if (flag == "--no-recon") {
      options.config.recon.enabled = false;
    } else if (flag == "--no-recon-pose-opt") {
      options.config.recon.pose_optimisation = false;
    } else if (flag == "--tracker" && i + 1 < job.method.track_flags.size()) {
      options.peer = ParsePeerMethod(job.method.track_flags[++i]);
      if (!options.peer) throw std::invalid_argument("bench: unknown tracker in " + job.Id());
    } else {
      throw std::invalid_argument("bench: flag " + flag + " of method " + job.method.name +
                                  " has no in-process equivalent");
    }
  }
  // The rounds run in the tracking thread (as docs/TRACKING.md's table does): with several jobs
  // on few cores the background thread, at the lowest priority, gets too little time for its
  // refinements to reach the tracker, and the ablation would measure the machine's load. The
  // frame rate stays the tracker's own (rounds run outside Tracker::Track).
  options.config.recon.background = false;
  return options;
}

void WriteScores(std::ostream& out, const char* name, const eval::RunEvaluation& e) {
  const eval::KpecResult& k = e.kpec;
  out << name << ":\n  E_T: " << k.e_t << "\n  E_R_deg: " << k.e_r * 180.0 / M_PI
      << "\n  E_P: " << k.e_p << "\n  frames_scored: " << k.frames.size()
      << "\n  frames_missing: " << k.missing_frames.size() << "\n";
  if (e.chamfer) {
    out << "  chamfer_cm: " << 100.0 * e.chamfer->chamfer
        << "\n  chamfer_rel: " << e.chamfer->relative
        << "\n  accuracy_cm: " << 100.0 * e.chamfer->mean_estimate_to_reference
        << "\n  completeness_cm: " << 100.0 * e.chamfer->mean_reference_to_estimate << "\n";
  }
}

}  // namespace

fs::path BenchSequenceDir(const fs::path& out, const BenchSequence& s) {
  return out / "sequences" / s.Id();
}

fs::path BenchRunDir(const fs::path& out, const BenchJob& job) {
  return out / "runs" / job.sequence.Id() / job.method.name;
}

fs::path EnsureBenchSequence(const fs::path& out, const BenchSequence& sequence) {
  const fs::path dir = BenchSequenceDir(out, sequence);
  if (SequenceComplete(dir, sequence.frames)) return dir;
  const fs::path tmp = dir.string() + ".tmp" + std::to_string(getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp.parent_path(), ec);
  sim::GenerateOptions g;
  g.preset = sequence.preset;
  g.seed = sequence.seed;
  g.frames = sequence.frames;
  g.width = sequence.width;
  g.height = sequence.height;
  g.out = tmp;
  sim::GenerateSequence(g);
  if (SequenceComplete(dir, sequence.frames)) {  // another job was quicker
    fs::remove_all(tmp, ec);
    return dir;
  }
  fs::remove_all(dir, ec);  // an incomplete copy (a killed job before renames were atomic)
  fs::rename(tmp, dir, ec);
  if (ec && !SequenceComplete(dir, sequence.frames)) {
    throw std::runtime_error(dir.string() +
                             ": cannot move the generated sequence into place: " + ec.message());
  }
  fs::remove_all(tmp, ec);
  return dir;
}

void RunBenchJob(const fs::path& out, const BenchJob& job,
                 const std::function<void(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  TrackOptions options = OptionsFor(job);
  options.data = EnsureBenchSequence(out, job.sequence);
  options.out = BenchRunDir(out, job);
  std::error_code ec;
  fs::remove(options.out / kBenchResultFile, ec);
  fs::create_directories(options.out, ec);
  if (ec) throw std::runtime_error(options.out.string() + ": cannot create: " + ec.message());
  if (progress) {
    options.progress = [&](int done, int total, const FrameResult&) { progress(done, total); };
  }
  const TrackSummary s = TrackSequence(options);

  std::ostringstream y;
  y << "# ncslam bench: one job's result (pipeline/bench_runner.h)\njob: " << job.Id()
    << "\npreset: " << job.sequence.preset << "\nseed: " << job.sequence.seed
    << "\nframes: " << job.sequence.frames << "\nwidth: " << job.sequence.width
    << "\nheight: " << job.sequence.height << "\nmethod: " << job.method.name
    << "\ntracker: " << s.tracker << "\nframe_rate_hz: " << s.frame_rate_hz
    << "\ntracking_seconds: " << s.tracking_seconds << "\nwall_seconds: "
    << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
    << "\npeak_rss_mb: " << s.peak_rss_mb << "\nkeyframes: " << s.keyframes
    << "\nlost_frames: " << s.losses.lost_frames
    << "\nlongest_lost_run: " << s.losses.longest_lost_run << "\n";
  const StageTimings& m = s.median_ms;
  y << "median_ms:\n  preprocess: " << m.preprocess_ms << "\n  features: " << m.features_ms
    << "\n  matching: " << m.matching_ms << "\n  filter_3d: " << m.filter_ms
    << "\n  ransac: " << m.ransac_ms << "\n  graph: " << m.graph_ms << "\n  total: " << m.total_ms
    << "\n";
  if (s.trf) y << "trfe_ms: " << s.trf->latest().prediction.milliseconds + s.trf->solve_ms << "\n";
  if (s.recon && !s.recon->rounds.empty()) {
    y << "recon_round_s: [";
    for (size_t i = 0; i < s.recon->rounds.size(); ++i) {
      y << (i ? ", " : "") << s.recon->rounds[i].total_s;
    }
    y << "]\n";
  }
  if (s.evaluation) WriteScores(y, "first_frame", *s.evaluation);
  if (s.evaluation_trf) WriteScores(y, "trf", *s.evaluation_trf);
  if (!s.evaluation_error.empty()) y << "evaluation_error: \"" << s.evaluation_error << "\"\n";
  io::WriteTextFile(options.out / kBenchResultFile, y.str());
}

}  // namespace ncslam
