// Pose files and pose directories (docs/DATASET.md): one 4x4 homogeneous
// matrix T_cam_obj per text file, and a directory `ob_in_cam/` of such files named by the
// 6-digit frame index (000012.txt is frame 12). Ground truth and estimates use the same format.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "ncslam/core/se3.h"

namespace ncslam::io {

// Pose files with a longer translation are errors: metres beyond any rendezvous range, so a
// value like 1e200 is a units or writing error, and scoring it would print NaN.
inline constexpr double kMaxPoseTranslation = 1e6;

// Frame index -> pose, ordered by frame.
using PoseMap = std::map<int, SE3>;

// Reads one 4x4 matrix (16 numbers). Throws std::runtime_error naming the file when it is
// missing, not 16 finite numbers, or not a rigid transform.
SE3 ReadPoseFile(const std::filesystem::path& path);

// Writes the 4x4 matrix of T, four lines of four numbers printed exactly (they read back to the
// same doubles).
void WritePoseFile(const std::filesystem::path& path, const SE3& T);

// The name of the pose file of a frame: 000012.txt.
std::string PoseFileName(int frame);

// Reads every *.txt file of the directory; each stem must be a frame index (digits only).
// Other files are ignored. Throws std::runtime_error naming the directory or the offending file
// when the directory is missing, a .txt name is not a frame index, two files give the same frame
// (12.txt and 000012.txt), or a file is malformed.
PoseMap ReadPoseDirectory(const std::filesystem::path& directory);

// Writes one file per frame (creating the directory). Throws on negative frame indices or
// write errors.
void WritePoseDirectory(const std::filesystem::path& directory, const PoseMap& poses);

}  // namespace ncslam::io
