// One job of `ncslam bench` (bench_suite.h): its sequence generated once into the cache, the
// method run on it with `ncslam track`'s code, and its scores written beside the run, in
//   DIR/sequences/<sequence id>/      the generated sequence (shared by every method)
//   DIR/runs/<sequence id>/<method>/  the run directory (docs/DATASET.md) and result.yaml
// result.yaml holds what the report needs (scores, rate, stage times, reconstruction rounds);
// it is written last and whole, so a job is done when its result.yaml exists.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "ncslam/pipeline/bench_suite.h"

namespace ncslam {

std::filesystem::path BenchSequenceDir(const std::filesystem::path& out, const BenchSequence& s);
std::filesystem::path BenchRunDir(const std::filesystem::path& out, const BenchJob& job);
inline constexpr char kBenchResultFile[] = "result.yaml";

// Generates the sequence unless the cache holds it complete; into a temporary sibling that is
// renamed into place, so that jobs running at once, or a kill, never leave half a sequence (two
// jobs that generate the same sequence at once both succeed; one copy is kept). Returns its
// directory. Throws std::runtime_error naming the directory when it cannot be written.
std::filesystem::path EnsureBenchSequence(const std::filesystem::path& out,
                                          const BenchSequence& sequence);

// Runs the job (EnsureBenchSequence first) and writes its run directory and result.yaml.
// `progress` gets (frames done, total). Throws what `ncslam track` throws.
void RunBenchJob(const std::filesystem::path& out, const BenchJob& job,
                 const std::function<void(int, int)>& progress = {});

}  // namespace ncslam
