// Files named by frame index (NNNNNN.png images, NNNNNN.txt poses) in a sequence's or a run's
// folders (docs/DATASET.md).
#pragma once

#include <filesystem>

namespace ncslam::io {

// Removes the frame files (digits-only name, .png or .txt) of a folder and leaves every other
// file; nothing for a folder that does not exist. Throws std::runtime_error naming a file that
// cannot be removed, or the folder when it cannot be listed.
void RemoveFrameFiles(const std::filesystem::path& dir);

}  // namespace ncslam::io
