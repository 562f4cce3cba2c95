// Removing earlier outputs from a folder: the files named by frame index (NNNNNN.png images,
// NNNNNN.txt poses) of a sequence's or a run's folders (docs/DATASET.md), or any set of files.
#pragma once

#include <filesystem>
#include <functional>

namespace ncslam::io {

// Removes the frame files (digits-only name, .png or .txt) of a folder and leaves every other
// file; nothing for a folder that does not exist. Throws std::runtime_error naming a file that
// cannot be removed, or the folder when it cannot be listed.
void RemoveFrameFiles(const std::filesystem::path& dir);

// Removes the regular files of a folder whose path `matches` accepts (not recursive); nothing
// for a folder that does not exist. Throws std::runtime_error naming a file that cannot be
// removed, or the folder when it cannot be listed (so that a rerun never leaves stale outputs
// without saying so).
void RemoveFilesIf(const std::filesystem::path& dir,
                   const std::function<bool(const std::filesystem::path&)>& matches);

}  // namespace ncslam::io
