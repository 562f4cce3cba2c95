// Benchmark of the tracker per frame (issue target: >= 30 Hz at 640x480 on the 2-core machine),
// with and without the dense point-to-plane term, in one process so that the ratio is measured
// on the same machine state. The sequence (a preset of the generator as `ncslam generate` makes
// it: 300 frames at 640x480, seed 1) is generated once into a temporary directory and read into
// memory (about 1 GB): image I/O is not timed. One iteration tracks the whole sequence.
//
//   build/bench/ncslam_bench_tracker --benchmark_repetitions=5
//
// BM_Track: arguments preset index (0 gaofen_partial, the slowest preset; 1 hubble_large_motion,
// the largest target) and dense on (1) or off (0). BM_TrackNoiseBands: preset and
// preprocess.denoise.noise_bands (4 or 1). The `Hz` counter is frames per wall-clock
// second of Tracker::Track. BM_TrackWithReconstruction: preset, and the reconstruction on (1)
// or off (0).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ncslam/frontends/sequence_reader.h"
#include "ncslam/frontends/tracker.h"
#include "ncslam/pipeline/heap_tuning.h"
#include "ncslam/pipeline/recon_input.h"
#include "ncslam/recon/reconstructor.h"
#include "ncslam/sim/generate_sequence.h"

namespace ncslam {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPresets{"gaofen_partial", "hubble_large_motion"};

const std::vector<RgbdFrame>& Frames(int preset) {
  static std::map<int, std::vector<RgbdFrame>> cache;
  auto it = cache.find(preset);
  if (it != cache.end()) return it->second;
  const fs::path dir = fs::temp_directory_path() /
                       ("ncslam_bench_tracker_" + std::to_string(std::random_device{}()));
  sim::GenerateOptions options;
  options.preset = kPresets[preset];
  options.out = dir;
  sim::GenerateSequence(options);
  const SequenceReader reader(dir);
  std::vector<RgbdFrame> frames;
  for (int k = 0; k < reader.NumFrames(); ++k) frames.push_back(reader.Read(k));
  fs::remove_all(dir);
  return cache.emplace(preset, std::move(frames)).first->second;
}

// Tracks the whole sequence once per iteration; the `Hz` counter is frames per second.
void TrackEveryFrame(benchmark::State& state, const std::vector<RgbdFrame>& frames,
                     const TrackerConfig& config) {
  for (auto _ : state) {
    Tracker tracker(config);
    for (const RgbdFrame& frame : frames) benchmark::DoNotOptimize(tracker.Track(frame));
  }
  state.counters["Hz"] = benchmark::Counter(static_cast<double>(frames.size()) * state.iterations(),
                                            benchmark::Counter::kIsRate);
}

void BM_Track(benchmark::State& state) {
  TrackerConfig config;
  config.dense.enabled = state.range(1) != 0;
  state.SetLabel(kPresets[state.range(0)] + (config.dense.enabled ? ", dense" : ", features only"));
  TrackEveryFrame(state, Frames(static_cast<int>(state.range(0))), config);
}
BENCHMARK(BM_Track)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The cost of the depth noise per depth band (preprocess.denoise.noise_bands 4, the default)
// against one estimate per frame (1): arguments preset and noise_bands.
void BM_TrackNoiseBands(benchmark::State& state) {
  TrackerConfig config;
  config.preprocess.denoise.noise_bands = static_cast<int>(state.range(1));
  state.SetLabel(kPresets[state.range(0)] + ", noise_bands " + std::to_string(state.range(1)));
  TrackEveryFrame(state, Frames(static_cast<int>(state.range(0))), config);
}
BENCHMARK(BM_TrackNoiseBands)
    ->Args({0, 4})
    ->Args({0, 1})
    ->Args({1, 4})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The tracker with the reconstruction in its background thread (recon on: 1) against the same
// config without it (0), alternating in one process: the target is a rate >= 15 Hz with
// it and >= 80% of the rate without. `Hz` counts frames per wall-clock second of the tracking
// loop (Track and the keyframes' hand-over; the last round, after the loop, is not timed);
// `longest_round_s` and `rounds` come from the reconstruction's summary.
void BM_TrackWithReconstruction(benchmark::State& state) {
  const std::vector<RgbdFrame>& frames = Frames(static_cast<int>(state.range(0)));
  TrackerConfig config;
  const bool recon = state.range(1) != 0;
  state.SetLabel(kPresets[state.range(0)] + (recon ? ", reconstruction" : ", no reconstruction"));
  double longest = 0.0, rounds = 0.0;
  for (auto _ : state) {
    Tracker tracker(config);
    std::unique_ptr<recon::Reconstructor> reconstructor;
    if (recon)
      reconstructor = std::make_unique<recon::Reconstructor>(config.recon, tracker.graph().graph());
    for (const RgbdFrame& frame : frames) {
      const FrameResult result = tracker.Track(frame);
      if (reconstructor && result.keyframe) {
        const cv::Mat& depth = tracker.last_target_depth();
        auto image = MakeKeyframeImage(frame, depth, tracker.last_target_normals(),
                                       ChooseImageStride(depth, frame.K, config.recon));
        if (image->width > 0) reconstructor->AddKeyframe(std::move(image));
      }
    }
    state.PauseTiming();
    if (reconstructor) {
      reconstructor->Finish();
      const recon::ReconSummary summary = reconstructor->Summary();
      rounds = static_cast<double>(summary.rounds.size());
      for (const recon::RoundStats& r : summary.rounds) longest = std::max(longest, r.total_s);
    }
    state.ResumeTiming();
  }
  state.counters["Hz"] = benchmark::Counter(static_cast<double>(frames.size()) * state.iterations(),
                                            benchmark::Counter::kIsRate);
  state.counters["longest_round_s"] = longest;
  state.counters["rounds"] = rounds;
}
BENCHMARK(BM_TrackWithReconstruction)
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace ncslam

// BENCHMARK_MAIN with the allocator tuned as in `ncslam` (frontends/heap_tuning.h).
int main(int argc, char** argv) {
  ncslam::KeepLargeBlocksInHeap();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
