// The report of `ncslam bench` (docs/BENCHMARKS.md): reads every finished job's result.yaml
// under DIR/runs/ (bench_runner.h) and DIR/suite.yaml (what was asked for, the revision and the
// machine), and writes DIR/report.md with the paper's Table III per target and on average (E_P,
// E_R, E_M for the full method and each ablation, the paper's averages beside them), the peer
// comparison (accuracy and frame rate in the same run), the TRF-aligned scores beside the
// first-frame ones, the Fig. 20 time per stage at each image size, and every run; and PNG plots
// in DIR/plots/ (E_R per target and method; the worst sequence's per-frame plots).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ncslam {

struct BenchScores {
  double e_t = 0.0, e_r_deg = 0.0, e_p = 0.0;
  int frames_missing = 0;
  std::optional<double> chamfer_cm, chamfer_rel;
};

struct BenchResult {
  std::string job, preset, method, tracker;
  unsigned seed = 0;
  int frames = 0, width = 0, height = 0;
  double frame_rate_hz = 0.0, wall_seconds = 0.0, peak_rss_mb = 0.0;
  int lost_frames = 0, longest_lost_run = 0;
  std::map<std::string, double> median_ms;  // stage -> ms
  std::optional<double> trfe_ms;
  std::vector<double> recon_round_s;
  std::optional<BenchScores> first_frame, trf;
};

// Every DIR/runs/*/*/result.yaml. Throws std::runtime_error naming the file for one that cannot
// be parsed (a job that did not finish has none: it is listed as missing in the report).
std::vector<BenchResult> ReadBenchResults(const std::filesystem::path& out);

// Writes DIR/report.md and DIR/plots/ from the results of `expected_jobs`, the suite's job ids
// (those without a result are listed as missing; results of other jobs in DIR, e.g. other
// seeds, are left out; an empty list takes every result). Returns the report's text.
std::string WriteBenchReport(const std::filesystem::path& out,
                             const std::vector<std::string>& expected_jobs);

}  // namespace ncslam
