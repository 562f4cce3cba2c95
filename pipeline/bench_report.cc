#include "ncslam/pipeline/bench_report.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ncslam/io/matrix_text.h"
#include "ncslam/pipeline/bench_runner.h"
#include "ncslam/pipeline/bench_suite.h"
#include "ncslam/pipeline/png_file.h"

namespace ncslam {
namespace fs = std::filesystem;
namespace {

// The paper's Table III averages (the per-target values are not reproduced here).
struct PaperRow {
  const char* method;
  std::optional<double> e_p, e_r_deg, e_m_cm;
};
const PaperRow kPaper[] = {{"full", 0.0883, 3.34, 0.603},
                           {"no-recon-pose-opt", 0.1048, std::nullopt, std::nullopt}};

std::optional<BenchScores> ReadScores(const YAML::Node& n) {
  if (!n) return std::nullopt;
  BenchScores s;
  s.e_t = n["E_T"].as<double>();
  s.e_r_deg = n["E_R_deg"].as<double>();
  s.e_p = n["E_P"].as<double>();
  s.frames_missing = n["frames_missing"].as<int>(0);
  if (n["chamfer_cm"]) s.chamfer_cm = n["chamfer_cm"].as<double>();
  if (n["chamfer_rel"]) s.chamfer_rel = n["chamfer_rel"].as<double>();
  return s;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? std::nan("") : sum / v.size();
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Num(double x, const char* format = "{:.4f}") {
  return std::isfinite(x) ? fmt::format(fmt::runtime(format), x) : std::string("—");
}

struct Cell {
  std::vector<double> e_p, e_r, e_m;
};

const std::vector<std::string> kTargets = {"Hubble", "Gaofen", "CubeSat"};
const std::vector<std::string> kConditions = {"large motion", "specular", "symmetry", "partial"};

// Horizontal bars: one group per label, one bar per series, log10 of the value.
void WriteBarChart(const fs::path& path, const std::string& title,
                   const std::vector<std::string>& groups, const std::vector<std::string>& series,
                   const std::map<std::pair<std::string, std::string>, double>& values,
                   const std::string& unit) {
  const int bar = 14, gap = 18, left = 170, width = 1100, legend = 190;
  const int height =
      60 + static_cast<int>(groups.size()) * (static_cast<int>(series.size()) * bar + gap);
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double lo = 1e300, hi = -1e300;
  for (const auto& [key, v] : values) {
    if (v > 0 && std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (lo > hi) return;
  const double l0 = std::floor(std::log10(lo)), l1 = std::ceil(std::log10(hi) + 1e-9);
  const auto x_of = [&](double v) {
    return left + static_cast<int>((std::log10(v) - l0) / std::max(1.0, l1 - l0) *
                                   (width - left - legend - 60));
  };
  const cv::Scalar colours[] = {{180, 90, 20},  {60, 160, 60},  {40, 40, 200},
                                {160, 60, 160}, {20, 140, 200}, {120, 120, 120}};
  cv::putText(image, title + " (" + unit + ", log scale)", {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
              {0, 0, 0}, 1, cv::LINE_AA);
  for (double e = l0; e <= l1; e += 1) {
    const int x = x_of(std::pow(10.0, e));
    cv::line(image, {x, 35}, {x, height - 10}, {220, 220, 220});
    cv::putText(image, fmt::format("1e{:.0f}", e), {x - 12, height - 2}, cv::FONT_HERSHEY_SIMPLEX,
                0.35, {90, 90, 90}, 1, cv::LINE_AA);
  }
  int y = 45;
  for (const std::string& g : groups) {
    cv::putText(image, g, {8, y + bar * static_cast<int>(series.size()) / 2 + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
    for (size_t s = 0; s < series.size(); ++s) {
      const auto it = values.find({g, series[s]});
      if (it != values.end() && it->second > 0 && std::isfinite(it->second)) {
        cv::rectangle(image, {left, y}, {x_of(it->second), y + bar - 3}, colours[s % 6],
                      cv::FILLED);
        cv::putText(image, fmt::format("{:.3g}", it->second), {x_of(it->second) + 4, y + bar - 4},
                    cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1, cv::LINE_AA);
      }
      y += bar;
    }
    y += gap;
  }
  for (size_t s = 0; s < series.size(); ++s) {
    const int x = width - legend + 10, yy = 50 + 16 * static_cast<int>(s);
    cv::rectangle(image, {x, yy - 9}, {x + 12, yy + 1}, colours[s % 6], cv::FILLED);
    cv::putText(image, series[s], {x + 16, yy}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  WritePngAtomically(path, image, "the benchmark plot");
}

}  // namespace

std::vector<BenchResult> ReadBenchResults(const fs::path& out) {
  std::vector<BenchResult> results;
  std::error_code ec;
  const fs::path runs = out / "runs";
  if (!fs::is_directory(runs, ec)) return results;
  std::vector<fs::path> files;
  for (const auto& seq : fs::directory_iterator(runs, ec)) {
    for (const auto& method : fs::directory_iterator(seq.path(), ec)) {
      const fs::path f = method.path() / kBenchResultFile;
      if (fs::is_regular_file(f, ec)) files.push_back(f);
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    try {
      const YAML::Node n = YAML::LoadFile(f.string());
      BenchResult r;
      r.job = n["job"].as<std::string>();
      r.preset = n["preset"].as<std::string>();
      r.method = n["method"].as<std::string>();
      r.tracker = n["tracker"].as<std::string>("ncslam");
      r.seed = n["seed"].as<unsigned>();
      r.frames = n["frames"].as<int>();
      r.width = n["width"].as<int>();
      r.height = n["height"].as<int>();
      r.frame_rate_hz = n["frame_rate_hz"].as<double>();
      r.wall_seconds = n["wall_seconds"].as<double>(0.0);
      r.peak_rss_mb = n["peak_rss_mb"].as<double>(0.0);
      r.lost_frames = n["lost_frames"].as<int>(0);
      r.longest_lost_run = n["longest_lost_run"].as<int>(0);
      for (const auto& kv : n["median_ms"]) {
        r.median_ms[kv.first.as<std::string>()] = kv.second.as<double>();
      }
      if (n["trfe_ms"]) r.trfe_ms = n["trfe_ms"].as<double>();
      if (n["recon_round_s"]) r.recon_round_s = n["recon_round_s"].as<std::vector<double>>();
      r.first_frame = ReadScores(n["first_frame"]);
      r.trf = ReadScores(n["trf"]);
      results.push_back(std::move(r));
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(f.string() + ": not a bench result: " + e.what());
    }
  }
  return results;
}

std::string WriteBenchReport(const fs::path& out, const std::vector<std::string>& expected_jobs) {
  // The suite's results only (a directory may hold runs of other seeds or frame counts).
  std::vector<BenchResult> results;
  {
    const std::set<std::string> expected(expected_jobs.begin(), expected_jobs.end());
    for (BenchResult& r : ReadBenchResults(out)) {
      if (expected.empty() || expected.count(r.job)) results.push_back(std::move(r));
    }
  }
  std::set<std::string> done;
  for (const BenchResult& r : results) done.insert(r.job);
  std::vector<std::string> missing;
  for (const std::string& id : expected_jobs) {
    if (!done.count(id)) missing.push_back(id);
  }
  // Methods in the order of the suite's table, then any other found.
  std::vector<std::string> methods = {
      "full", "no-temporal", "no-3d-filter", "no-recon-pose-opt", "opencv-rgbdicp", "opencv-rgbd"};
  for (const BenchResult& r : results) {
    if (r.method != "timing" &&
        std::find(methods.begin(), methods.end(), r.method) == methods.end()) {
      methods.push_back(r.method);
    }
  }
  std::map<std::pair<std::string, std::string>, Cell> by_target, by_condition;  // (x, method)
  std::map<std::string, Cell> average;
  std::map<std::string, std::vector<double>> rates;
  std::map<std::string, int> lost;
  for (const BenchResult& r : results) {
    if (r.method == "timing" || !r.first_frame) continue;
    const std::string target = PresetTarget(r.preset), condition = PresetCondition(r.preset);
    for (Cell* c : {&by_target[{target, r.method}], &by_condition[{condition, r.method}],
                    &average[r.method]}) {
      c->e_p.push_back(r.first_frame->e_p);
      c->e_r.push_back(r.first_frame->e_r_deg);
      if (r.first_frame->chamfer_cm) c->e_m.push_back(*r.first_frame->chamfer_cm);
    }
    rates[r.method].push_back(r.frame_rate_hz);
    lost[r.method] += r.lost_frames;
  }

  std::ostringstream md;
  md << "# ncslam bench report\n\n";
  {
    std::ifstream suite(out / "suite.yaml");
    std::stringstream text;
    text << suite.rdbuf();
    md << "What ran (`suite.yaml`: suite, seeds, frames, revision, machine, command):\n\n```yaml\n"
       << text.str() << "```\n\n";
  }
  md << fmt::format("{} runs finished", results.size());
  if (!missing.empty()) {
    md << fmt::format(
        ", **{} missing** (not run, failed or killed; their logs: "
        "`runs/<id>/log.txt`): ",
        missing.size());
    for (size_t i = 0; i < missing.size() && i < 20; ++i)
      md << (i ? ", " : "") << "`" << missing[i] << "`";
    if (missing.size() > 20) md << ", ...";
  }
  md << ".\nScores: `ncslam eval`'s (docs/METRICS.md), first-frame alignment unless said "
        "otherwise; E_M is the chamfer distance (cm) of `model.ply` to the true mesh. Means over "
        "every sequence and seed of the group.\n\n";

  // Table III.
  md << "## Table III: pose and model accuracy per target and on average\n\n| method |";
  for (const std::string& t : kTargets) md << " " << t << " E_P | " << t << " E_R ° |";
  md << " **average E_P** | **E_R °** | **E_M cm** | paper's average E_P / E_R ° / E_M cm |\n|---|";
  for (size_t i = 0; i < kTargets.size(); ++i) md << "---|---|";
  md << "---|---|---|---|\n";
  for (const std::string& m : methods) {
    if (!average.count(m)) continue;
    md << "| " << m << " |";
    for (const std::string& t : kTargets) {
      const auto it = by_target.find({t, m});
      md << " " << (it == by_target.end() ? "—" : Num(Mean(it->second.e_p))) << " | "
         << (it == by_target.end() ? "—" : Num(Mean(it->second.e_r), "{:.3f}")) << " |";
    }
    const Cell& a = average[m];
    std::string paper = "—";
    for (const PaperRow& p : kPaper) {
      if (m == p.method) {
        paper = (p.e_p ? Num(*p.e_p) : "—") + " / " +
                (p.e_r_deg ? Num(*p.e_r_deg, "{:.2f}") : "—") + " / " +
                (p.e_m_cm ? Num(*p.e_m_cm, "{:.3f}") : "—");
      }
    }
    md << " **" << Num(Mean(a.e_p)) << "** | **" << Num(Mean(a.e_r), "{:.3f}") << "** | "
       << (a.e_m.empty() ? "—" : Num(Mean(a.e_m), "{:.2f}")) << " | " << paper << " |\n";
  }
  md << "\nMethods: `full` = `ncslam track` (TRFE on); `no-temporal`, `no-3d-filter`, "
        "`no-recon-pose-opt` = the paper's ablations (`ncslam track --no-temporal` ...); "
        "`opencv-*` = the peers (`ncslam track --tracker opencv-rgbdicp` ...: OpenCV contrib's "
        "frame-to-frame odometry, frontends/opencv_odometry.h). The paper gives per-target "
        "values too; only its averages are printed here.\n\n";

  // Per condition, full method and the peer.
  md << "## Per condition (E_P / E_R °)\n\n| method |";
  for (const std::string& c : kConditions) md << " " << c << " |";
  md << "\n|---|";
  for (size_t i = 0; i < kConditions.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& m : methods) {
    if (!average.count(m)) continue;
    md << "| " << m << " |";
    for (const std::string& c : kConditions) {
      const auto it = by_condition.find({c, m});
      md << " "
         << (it == by_condition.end()
                 ? "—"
                 : Num(Mean(it->second.e_p)) + " / " + Num(Mean(it->second.e_r), "{:.3f}"))
         << " |";
    }
    md << "\n";
  }

  // The peer.
  md << "\n## ncslam against the peer (same sequences, same bench run)\n\n"
        "| method | mean E_P | E_P / ncslam's | mean E_R ° | median frame rate Hz | rate / "
        "ncslam's | lost frames |\n|---|---|---|---|---|---|---|\n";
  const double ncslam_ep = average.count("full") ? Mean(average["full"].e_p) : std::nan("");
  const double ncslam_hz = rates.count("full") ? Median(rates["full"]) : std::nan("");
  for (const std::string& m : methods) {
    if (!average.count(m)) continue;
    const double ep = Mean(average[m].e_p), hz = Median(rates[m]);
    md << "| " << m << " | " << Num(ep) << " | " << Num(ep / ncslam_ep, "{:.2f}") << " | "
       << Num(Mean(average[m].e_r), "{:.3f}") << " | " << Num(hz, "{:.1f}") << " | "
       << Num(hz / ncslam_hz, "{:.2f}") << " | " << lost[m] << " |\n";
  }
  md << "\nFrame rates are tracking only (image reading excluded), in processes that ran "
        "beside each other (`--jobs`): compare them within this report only.\n\n";

  // Targets.
  if (average.count("full")) {
    const double ep = Mean(average["full"].e_p), er = Mean(average["full"].e_r);
    md << "Targets: average E_P ≤ 0.04: " << Num(ep) << (ep <= 0.04 ? " (met)" : " (**not met**)")
       << "; E_R ≤ 1.5°: " << Num(er, "{:.3f}") << (er <= 1.5 ? " (met)" : " (**not met**)");
    for (const char* peer : {"opencv-rgbdicp", "opencv-rgbd"}) {
      if (!average.count(peer)) continue;
      const double ratio = Mean(average[peer].e_p) / ep;
      const double rate = Median(rates[peer]);
      md << "; " << peer << " E_P " << Num(ratio, "{:.1f}") << "x ncslam's"
         << (ratio >= 3 ? " (≥ 3x: met)" : " (**< 3x: not met**)") << ", rate "
         << Num(rate, "{:.1f}") << " Hz against " << Num(ncslam_hz, "{:.1f}")
         << (ncslam_hz > rate ? " (ncslam faster: met)" : " (**ncslam slower: not met**)");
    }
    md << ".\n\n";
  }

  // TRF.
  md << "## TRF-aligned scores beside the first-frame ones (full method)\n\n"
        "| sequence | first-frame E_R ° | TRF E_R ° | TRF E_T |\n|---|---|---|---|\n";
  for (const BenchResult& r : results) {
    if (r.method != "full" || !r.first_frame) continue;
    md << "| " << r.preset << " s" << r.seed << " | " << Num(r.first_frame->e_r_deg, "{:.3f}")
       << " | " << (r.trf ? Num(r.trf->e_r_deg, "{:.2f}") : "— (TRFE did not run)") << " | "
       << (r.trf ? Num(r.trf->e_t) : "—") << " |\n";
  }

  // Fig. 20.
  md << "\n## Fig. 20: median time per stage (ms) and rates\n\n";
  std::vector<const BenchResult*> timing;
  for (const BenchResult& r : results) {
    if (r.method == "timing") timing.push_back(&r);
  }
  std::sort(timing.begin(), timing.end(),
            [](const BenchResult* a, const BenchResult* b) { return a->width < b->width; });
  if (timing.empty()) {
    md << "No timing run finished.\n";
  } else {
    md << "`ncslam track --no-recon --no-trfe` on " << timing.front()->preset << " s"
       << timing.front()->seed << " (tracking only).\n\n| stage |";
    for (const BenchResult* r : timing) md << " " << r->width << "x" << r->height << " |";
    md << "\n|---|";
    for (size_t i = 0; i < timing.size(); ++i) md << "---|";
    md << "\n";
    for (const char* stage :
         {"preprocess", "features", "matching", "filter_3d", "ransac", "graph", "total"}) {
      md << "| " << stage << " |";
      for (const BenchResult* r : timing) {
        const auto it = r->median_ms.find(stage);
        md << " " << (it == r->median_ms.end() ? "—" : Num(it->second, "{:.2f}")) << " |";
      }
      md << "\n";
    }
    md << "| frame rate (Hz) |";
    for (const BenchResult* r : timing) md << " " << Num(r->frame_rate_hz, "{:.1f}") << " |";
    md << "\n";
  }
  std::vector<double> rounds, trfe;
  for (const BenchResult& r : results) {
    if (r.method != "full") continue;
    rounds.insert(rounds.end(), r.recon_round_s.begin(), r.recon_round_s.end());
    if (r.trfe_ms) trfe.push_back(*r.trfe_ms);
  }
  md << "\nFull method (640x480; the bench runs the reconstruction rounds in the tracking thread, "
        "outside the tracker's time, docs/BENCHMARKS.md): median tracking rate "
     << Num(ncslam_hz, "{:.1f}") << " Hz; reconstruction round median "
     << Num(Median(rounds), "{:.2f}") << " s over " << rounds.size()
     << " rounds; TRFE (inference and fusion) median " << Num(Median(trfe), "{:.0f}") << " ms over "
     << trfe.size()
     << " runs. The matching, 3D-filter and RANSAC stages are summed over the references, "
        "which are matched in parallel.\n\n";

  // Plots: E_R per target and method; the worst sequence.
  std::error_code ec;
  fs::create_directories(out / "plots", ec);
  std::map<std::pair<std::string, std::string>, double> e_r;
  std::vector<std::string> series;
  for (const std::string& m : methods) {
    if (!average.count(m)) continue;
    series.push_back(m);
    for (const std::string& t : kTargets) {
      const auto it = by_target.find({t, m});
      if (it != by_target.end()) e_r[{t, m}] = Mean(it->second.e_r);
    }
    e_r[{"average", m}] = Mean(average[m].e_r);
  }
  std::vector<std::string> groups = kTargets;
  groups.push_back("average");
  if (!e_r.empty()) {
    WriteBarChart(out / "plots" / "e_r_per_target.png", "Mean rotation error E_R per target",
                  groups, series, e_r, "degrees");
    md << "![E_R per target](plots/e_r_per_target.png)\n\n";
  }
  const BenchResult* worst = nullptr;
  for (const BenchResult& r : results) {
    if (r.method == "full" && r.first_frame &&
        (!worst || r.first_frame->e_p > worst->first_frame->e_p)) {
      worst = &r;
    }
  }
  if (worst) {
    const std::string seq = worst->job.substr(0, worst->job.find('/'));
    md << "## The worst sequence: " << worst->preset << " s" << worst->seed << " (full E_P "
       << Num(worst->first_frame->e_p) << ")\n\nPer-frame yaw, pitch, roll against the truth "
       << "and the rotation error:\n\n";
    for (const std::string& m : methods) {
      const fs::path png = out / "runs" / seq / m / "euler_angles.png";
      if (!fs::is_regular_file(png, ec)) continue;
      const fs::path copy = out / "plots" / ("worst_" + m + ".png");
      fs::copy_file(png, copy, fs::copy_options::overwrite_existing, ec);
      if (!ec) md << "- " << m << ": ![" << m << "](plots/worst_" << m << ".png)\n";
    }
    md << "\n";
  }

  // Every run.
  md << "## Every run\n\n| sequence | seed | method | E_P | E_R ° | E_T | E_M cm | Hz | lost | "
        "wall s |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BenchResult& r : results) {
    const std::optional<BenchScores>& s = r.first_frame;
    md << "| " << r.preset << (r.width != 640 ? fmt::format(" {}x{}", r.width, r.height) : "")
       << " | " << r.seed << " | " << r.method << " | " << (s ? Num(s->e_p) : "—") << " | "
       << (s ? Num(s->e_r_deg, "{:.3f}") : "—") << " | " << (s ? Num(s->e_t) : "—") << " | "
       << (s && s->chamfer_cm ? Num(*s->chamfer_cm, "{:.2f}") : "—") << " | "
       << Num(r.frame_rate_hz, "{:.1f}") << " | " << r.lost_frames << " | "
       << Num(r.wall_seconds, "{:.0f}") << " |\n";
  }
  io::WriteTextFile(out / "report.md", md.str());
  return md.str();
}

}  // namespace ncslam
