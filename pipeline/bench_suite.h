// The benchmark suites of `ncslam bench` (docs/BENCHMARKS.md): which sequences are generated,
// which methods run on each, and the names of their directories. A job is one method on one
// sequence; everything a job needs is in its id, so a job runs alone (`ncslam bench --job ID`),
// on this machine or on another one (--emit-jobs).
//
// Suites:
//   paper  the paper's grid: Hubble-like, Gaofen-like and 3U CubeSat targets x large motion,
//          specular highlights, symmetry and partial views (presets `<target>_<condition>`),
//          seeds 1-3, 300 frames, 640x480; every method; and the timing runs of Fig. 20
//          (gaofen_specular tracking only at 640x480 and at the paper's 1440x1080).
//   quick  one seed of the four conditions (one target each, as in docs/TRACKING.md's table),
//          100 frames; every method; the 640x480 timing run. Under 5 minutes on 2 cores.
// Sequences are cached by preset, seed, frames, size and generator version.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ncslam {

struct BenchSequence {
  std::string preset;
  unsigned seed = 1;
  int frames = 300;
  int width = 640;
  int height = 480;
  // "<preset>_s<seed>_f<frames>_<w>x<h>_g<generator version>": its cache directory's name.
  std::string Id() const;
};

struct BenchMethod {
  std::string name;         // "full", "no-temporal", ..., or a peer's name ("opencv-rgbdicp")
  std::string description;  // for the report
  // `ncslam track` flags of the method (peers: --tracker NAME).
  std::vector<std::string> track_flags;
  bool peer = false;
  bool timing_only = false;  // Fig. 20 runs: --no-recon --no-trfe, timings reported, no table
};

struct BenchJob {
  BenchSequence sequence;
  BenchMethod method;
  // "<sequence id>/<method name>": the run's directory under DIR/runs/ and the --job argument.
  std::string Id() const;
};

struct BenchSuite {
  std::string name;
  std::vector<BenchJob> jobs;
  std::vector<std::string> methods;  // names, in report order (table columns)
};

// "paper" or "quick"; `frames` and `seeds` replace the suite's when given (a tiny suite for a
// test: --frames 8). Throws std::invalid_argument for an unknown suite or bad sizes.
BenchSuite MakeBenchSuite(const std::string& name, std::optional<int> frames = std::nullopt,
                          const std::vector<unsigned>& seeds = {});

// The job of a suite with this id; throws std::invalid_argument listing how ids look.
const BenchJob& FindBenchJob(const BenchSuite& suite, const std::string& id);

// The condition of the paper a preset stands for ("large motion", "specular", "symmetry",
// "partial", or "" for others) and its target ("Hubble", "Gaofen", "CubeSat").
std::string PresetCondition(const std::string& preset);
std::string PresetTarget(const std::string& preset);

}  // namespace ncslam
