#include "ncslam/pipeline/bench_suite.h"

#include <fmt/format.h>

#include <stdexcept>

#include "ncslam/sim/generate_sequence.h"
#include "ncslam/sim/presets.h"

namespace ncslam {
namespace {

// The paper's Table III rows and ablations, and the peers (frontends/opencv_odometry.h).
std::vector<BenchMethod> TableMethods() {
  return {
      {"full", "ncslam, every module (reconstruction refining keyframe poses, TRFE)", {}},
      {"no-temporal",
       "w/o temporal context: frame to frame, no memory pool",
       {"--no-trfe", "--no-temporal"}},
      {"no-3d-filter", "w/o 3D feature match: RGB-only matches", {"--no-trfe", "--no-3d-filter"}},
      {"no-recon-pose-opt",
       "w/o NeRF optimisation: the model is built, keyframe poses are not refined by it",
       {"--no-trfe", "--no-recon-pose-opt"}},
      {"opencv-rgbdicp",
       "OpenCV contrib RgbdICPOdometry, frame to frame",
       {"--tracker", "opencv-rgbdicp"},
       true},
      {"opencv-rgbd",
       "OpenCV contrib RgbdOdometry, frame to frame",
       {"--tracker", "opencv-rgbd"},
       true},
  };
}

BenchMethod TimingMethod() {
  return {"timing",
          "ncslam tracking only (--no-recon --no-trfe), per-stage times",
          {"--no-recon", "--no-trfe"},
          false,
          true};
}

}  // namespace

std::string BenchSequence::Id() const {
  return fmt::format("{}_s{}_f{}_{}x{}_g{}", preset, seed, frames, width, height,
                     sim::kGeneratorVersion);
}

std::string BenchJob::Id() const { return sequence.Id() + "/" + method.name; }

BenchSuite MakeBenchSuite(const std::string& name, std::optional<int> frames,
                          const std::vector<unsigned>& seeds) {
  if (frames && (*frames < 2 || *frames > 100000)) {
    throw std::invalid_argument("bench: --frames must be in [2, 100000]");
  }
  BenchSuite suite;
  suite.name = name;
  std::vector<std::string> presets;
  std::vector<unsigned> suite_seeds;
  int suite_frames = 300;
  std::vector<std::pair<int, int>> timing_sizes = {{640, 480}};
  if (name == "paper") {
    for (const char* target : {"hubble", "gaofen", "cubesat"}) {
      for (const char* condition : {"large_motion", "specular", "symmetric", "partial"}) {
        presets.push_back(std::string(target) + "_" + condition);
      }
    }
    suite_seeds = {1, 2, 3};
    timing_sizes.push_back({1440, 1080});
  } else if (name == "quick") {
    presets = {"hubble_large_motion", "gaofen_specular", "cubesat_symmetric", "gaofen_partial"};
    suite_seeds = {1};
    suite_frames = 100;
  } else {
    throw std::invalid_argument("bench: unknown suite '" + name + "' (valid: quick, paper)");
  }
  if (frames) suite_frames = *frames;
  if (!seeds.empty()) suite_seeds = seeds;
  for (const std::string& preset : presets) sim::FindPreset(preset);  // throws for a typo
  const std::vector<BenchMethod> methods = TableMethods();
  for (const BenchMethod& m : methods) suite.methods.push_back(m.name);
  for (unsigned seed : suite_seeds) {
    for (const std::string& preset : presets) {
      for (const BenchMethod& m : methods) {
        suite.jobs.push_back({{preset, seed, suite_frames}, m});
      }
    }
  }
  // Fig. 20: the per-stage times of the tracker on one sequence, at each image size.
  for (const auto& [w, h] : timing_sizes) {
    suite.jobs.push_back(
        {{"gaofen_specular", suite_seeds.front(), suite_frames, w, h}, TimingMethod()});
  }
  return suite;
}

const BenchJob& FindBenchJob(const BenchSuite& suite, const std::string& id) {
  for (const BenchJob& job : suite.jobs) {
    if (job.Id() == id) return job;
  }
  throw std::invalid_argument(
      "bench: suite '" + suite.name + "' has no job '" + id + "' (ids look like " +
      (suite.jobs.empty() ? std::string("?") : suite.jobs.front().Id()) +
      "; `ncslam bench --suite " + suite.name + " --emit-jobs FILE` lists them)");
}

std::string PresetCondition(const std::string& preset) {
  for (const auto& [suffix, condition] :
       {std::pair<const char*, const char*>{"_large_motion", "large motion"},
        {"_specular", "specular"},
        {"_symmetric", "symmetry"},
        {"_partial", "partial"}}) {
    const std::string s = suffix;
    if (preset.size() > s.size() && preset.compare(preset.size() - s.size(), s.size(), s) == 0) {
      return condition;
    }
  }
  return "";
}

std::string PresetTarget(const std::string& preset) {
  if (preset.rfind("hubble", 0) == 0) return "Hubble";
  if (preset.rfind("gaofen", 0) == 0) return "Gaofen";
  if (preset.rfind("cubesat", 0) == 0) return "CubeSat";
  return preset;
}

}  // namespace ncslam
