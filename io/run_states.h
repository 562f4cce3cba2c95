// The per-frame tracking states of a run, read back from RUN/run.yaml (its `per_frame:` list,
// written by `ncslam track`, docs/DATASET.md): what `eval` uses to say why a frame has no pose
// (lost, skipped, waiting) instead of only that it has none.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace ncslam::io {

// Frame index -> state name ("tracking", "lost", ...). Empty when the file does not exist or has
// no per-frame list (a run written by another tool). Throws std::runtime_error naming the file
// when it exists but cannot be read, or names a frame of its list by a number that is not an int
// (the line too).
std::map<int, std::string> ReadRunFrameStates(const std::filesystem::path& run_yaml);

}  // namespace ncslam::io
