// model/symmetries.txt: the symmetry candidates of a ground-truth model, a list of 4x4 rigid
// transforms T_obj_objsym (16 numbers each, any layout, '#' comments) under which the model
// looks the same: a pose T_cam_obj and T_cam_obj * T_obj_objsym show the same image. The
// identity is always a candidate, whether listed or not (docs/DATASET.md).
#pragma once

#include <filesystem>
#include <vector>

#include "ncslam/core/se3.h"

namespace ncslam::io {

// The candidates of the file, identity first (added when absent, not duplicated when listed).
// Throws std::runtime_error naming the file when it is missing, its number count is not a
// multiple of 16, or a matrix is not rigid (the message says which one, counting from 1).
std::vector<SE3> ReadSymmetries(const std::filesystem::path& path);

// The candidates of a sequence: SEQ/model/symmetries.txt when it exists, else only identity.
std::vector<SE3> ReadSequenceSymmetries(const std::filesystem::path& sequence_dir);

// Writes the candidates (identity included only if it is in the list), with a header comment.
void WriteSymmetries(const std::filesystem::path& path, const std::vector<SE3>& T_obj_objsym);

}  // namespace ncslam::io
